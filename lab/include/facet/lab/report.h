// `facet report` as a library: one folder with an index.html that links everything facet
// measures about a file (or the standard library): the agreement table and chart of
// `facet check`, the lab (stability matrix and heat maps, accuracy, energy, lobes), `facet
// chart`'s speed against accuracy when given, and the rendered gallery on each backend with its
// difference images. docs/PICTURES.md describes it.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "facet/lab/render.h"

namespace facet::lab {

struct ReportOptions {
    std::vector<std::string> files;  // checked and studied; none: the standard library
    /// Rendered: these files' scenes' materials (none: `files`'s, or every function of it).
    std::vector<std::string> render_files;
    std::string model;              // check and lab: only this model ("" = all)
    std::string out_dir;            // DIR/index.html, DIR/check/, DIR/lab/, DIR/gallery/
    size_t count = 100000;          // samples per model of the agreement check
    size_t samples_per_region = 0;  // the lab's (0: its default)
    std::vector<std::vector<std::string>> overlays;  // the lab's lobe overlays
    /// A folder `facet chart` wrote (speed against accuracy): its SVG charts and chart.json are
    /// copied into DIR/speed-accuracy and shown ("" = none; the report does not time anything).
    std::string speed_accuracy_dir;
    /// A folder `facet lab` wrote for the same files and the report's lab options (its lab.json
    /// says so: lab.h, readLabJson): copied into DIR/lab instead of running the lab again ("" =
    /// run it).
    std::string lab_dir;
    RenderView view;
    bool use_vulkan = true;
    std::string device;
    std::function<void(const std::string&)> progress;
};

struct ReportSummary {
    size_t models_checked = 0, models_disagreeing = 0;
    size_t pictures = 0;  // images the index links
    bool lab_pass = true, render_pass = true;
    double seconds = 0;
    bool pass() const { return models_disagreeing == 0 && lab_pass && render_pass; }
};

/// Runs check, the lab and render into a staging folder, writes index.html, and moves the whole
/// folder into place as one set (files.h writeFileSetAtomic). False with *error when a backend
/// or an output fails; throws CompileError on an error in the files.
bool runReport(const ReportOptions& options, ReportSummary* summary, std::string* error);

}  // namespace facet::lab
