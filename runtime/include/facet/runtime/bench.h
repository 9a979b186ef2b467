// `facet bench` as a library: models (or terms) evaluated repeatedly on each backend asked, the
// median of the runs as M evaluations/s and ns/eval, and, where a hand-written baseline exists
// (bench/hand/: the `standard` model as a C++ SoA loop, float for the CPU backend and double for
// the reference), the baseline on the same samples in the same run and the ratio.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "facet/runtime/backend.h"
#include "facet/runtime/check.h"
#include "facet/runtime/cpu.h"

namespace facet::rt {

struct BenchOptions {
    std::vector<std::string> files;  // empty: the standard library
    std::string model;               // only this model or material ("" = every one)
    std::string term;                // instead: only this term (and its visibility form)
    std::vector<Backend> backends;   // empty: every backend that is available
    size_t count = 1 << 20;          // generated samples per run
    unsigned repetitions = 5;        // timed runs per figure (after one untimed)
    uint64_t seed = 1;
    CpuArch cpu_arch = defaultCpuArch();
    unsigned threads = 0;  // CPU threads (0: every core)
    std::string device;    // Vulkan device ("" = lavapipe)
    /// Called with a line of progress before each function is measured (may be empty).
    std::function<void(const std::string&)> progress;
};

struct BenchRow {
    std::string name, kind;  // kind: model, material or term
    Backend backend = Backend::Cpu;
    double median_s = 0, min_s = 0, max_s = 0;  // per run of `count` evaluations
    double meval_per_s = 0, ns_per_eval = 0;    // from the median
    std::string baseline;                       // the hand-written baseline's name, or ""
    double baseline_median_s = 0;
    double ratio = 0;  // facet's throughput over the baseline's (> 1: facet is faster)
    // Vulkan only: the device sweep (VulkanContext::sweep: `count` samples of the sweep stream
    // generated, evaluated and reduced in the shader, nothing uploaded), its median run and
    // throughput, and that over the row's (the buffer path from generated records); 0 if not
    // measured.
    double sweep_median_s = 0, sweep_meval_per_s = 0, sweep_ratio = 0;
};

struct BenchReport {
    size_t count = 0;
    unsigned repetitions = 0, threads = 0;
    std::string cpu_flags;  // the CPU code's compile command or built-in flags
    std::string vulkan_device;
    std::vector<Backend> backends;  // those measured
    std::vector<BenchRow> rows;     // per function, per backend, in that order
};

/// Runs the benchmark. False with *error for a file error, an unknown --model / --term, or a
/// backend asked for that cannot run (Vulkan without a device); a backend not asked for that
/// cannot run is left out.
bool runBench(const BenchOptions& options, BenchReport* report, std::string* error);

/// runBench over functions prepared elsewhere (a scene's variants: runtime/scene.h): the
/// functions `wanted` (indices into code.f32) of `code`, no hand-written baseline.
bool runBenchOn(const BenchOptions& options, const UnitCode& code,
                const std::vector<size_t>& wanted, BenchReport* report, std::string* error);
/// The table `facet bench` prints.
std::string formatBenchTable(const BenchReport& report);
/// The JSON report: every row with its figures (no NaN: a figure that cannot be had is null).
std::string benchJson(const BenchReport& report);
/// A bar chart of ns/eval per function and backend (SVG).
std::string benchChartSvg(const BenchReport& report);

}  // namespace facet::rt
