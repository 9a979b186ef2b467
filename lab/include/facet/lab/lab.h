// `facet lab` as a library: the stability matrix and heat maps of every term and model, then
// energy, reciprocity and the approximations against their references, and the BRDF lobe
// plots, written under one folder. The command line parses arguments and calls runLab.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace facet {
struct Program;
}

namespace facet::lab {

struct LabOptions {
    std::vector<std::string> files;  // none: the standard library
    std::string model;               // only this function ("" = all)
    std::string out_dir;             // DIR/stability[/<unit>], DIR/energy, DIR/accuracy
    bool use_vulkan = true;
    std::string device;             // Vulkan device name or index ("" = lavapipe)
    size_t samples_per_region = 0;  // 0: StabilityOptions' default
    /// Samples per function of the accuracy table's agreement pass (its exact-reference subset
    /// is AccuracyOptions' fixed size on top).
    size_t accuracy_count = 4096;
    /// Samples per function of the device sweeps on lavapipe (DIR/sweep, lab/sweep.h); 0: none.
    size_t sweep_count = size_t{1} << 20;
    /// Lobe plots (DIR/lobes, lobes.h): these overlays besides every model's own plots.
    std::vector<std::vector<std::string>> overlays;
    /// Called with each line of progress and findings as the lab goes (may be empty).
    std::function<void(const std::string&)> progress;
};

struct LabReport {
    size_t cells = 0;    // stability cells
    size_t failing = 0;  // cells with NaN, Inf or negative values in guarded functions
    /// Functions (terms and models) with an avoidable error above the accuracy limit against
    /// the exact reference (runtime accuracy.h), @unrewritten and @unguarded forms excepted.
    size_t accuracy_failing = 0;
    size_t energy_cases = 0, approximations = 0;
    /// Functions swept on the device, and the guarded ones among them with NaN, Inf or
    /// negative values in the sweep (they count as failing too).
    size_t swept = 0, sweep_unstable = 0;
    size_t lobe_plots = 0;  // SVG files under DIR/lobes
    double seconds = 0;
    bool pass() const { return failing == 0 && accuracy_failing == 0 && sweep_unstable == 0; }
};

/// Loads the files (throws CompileError on an error in them), runs the lab and writes its
/// reports, and last DIR/lab.json (labJson). False with *error when a backend or an output fails.
bool runLab(const LabOptions& options, LabReport* report, std::string* error);

/// A file a lab read: its path and the FNV-1a digest of its text (16 hex digits).
struct LabSource {
    std::string path, digest;
};
/// Every file of the program, the standard library's first, in load order.
std::vector<LabSource> labSources(const Program& prog);

/// DIR/lab.json: the facet that wrote it, every file it read (labSources), the options that
/// decide what it writes, and its figures.
std::string labJson(const LabOptions& options, const std::vector<LabSource>& sources,
                    const LabReport& report);

/// Whether `dir` holds what runLab(`want`) would write for a program of `sources`: a lab.json
/// written by this facet version for the same files (by their digests, in order) and the same
/// options. Else false with *error naming the first difference; true with the lab's figures in
/// *report. (`facet report --lab DIR` copies such a folder instead of running the lab again.)
bool readLabJson(const std::string& dir, const LabOptions& want,
                 const std::vector<LabSource>& sources, LabReport* report, std::string* error);

}  // namespace facet::lab
