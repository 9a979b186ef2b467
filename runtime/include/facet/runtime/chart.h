// `facet chart` as a library: speed against accuracy. Every term (and every model) is a point:
// x its cost (ns per evaluation on each backend, SPIR-V instructions after spirv-opt), y its
// error against the physical reference (the exact value of the term it approximates, or of
// itself, in multiple precision). Families are the term kinds (D, G, F, specular, diffuse) and
// the models; the Pareto front of each family is marked per backend (docs/CHART.md).
//
// What a point compares with comes from the terms' own declarations, never from a list of
// names: `@approximates(R [, p = v])` makes R the reference (followed to the end of the chain;
// one point per setting), `@unrewritten(R)` likewise; a term declaring neither is its own
// reference, so its error is its rounding alone. The approximation is evaluated on the
// reference's samples with its parameters mapped by role: the same role in the same order, an
// index of refraction becoming a reflectance f0 = ((ior - 1) / (ior + 1))^2, a setting its
// value, anything else its default.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "facet/runtime/backend.h"
#include "facet/runtime/cpu.h"

namespace facet::rt {

struct ChartOptions {
    std::vector<std::string> files;  // empty: the standard library
    size_t count = 1 << 16;          // generated samples per reference (errors and timing)
    unsigned repetitions = 3;        // timed runs per cost (after one untimed)
    uint64_t seed = 1;
    CpuArch cpu_arch = defaultCpuArch();
    unsigned threads = 0;     // CPU threads (0: every core)
    std::string device;       // Vulkan device ("" = lavapipe)
    bool use_vulkan = true;   // false: the CPU backends only (lavapipe's figures are null)
    std::string only_family;  // "" = every family; otherwise one id (fresnel, models, ...)
    /// Called with a line of progress before each function is measured (may be empty).
    std::function<void(const std::string&)> progress;
};

/// A relative error |a - r| / max(|r|, kChartFloor) per output lane, the largest lane per sample;
/// r is the exact value at the float inputs as given (ExactMode::AsGiven): the error a formula
/// or its evaluation adds, not what the inputs' own rounding forces (docs/ACCURACY.md). Samples
/// whose reference is not finite are left out.
inline constexpr double kChartFloor = 1e-6;

struct ChartError {
    double max = 0, p99 = 0;            // over the domain: the stratified samples
    double edge_max = 0, edge_p99 = 0;  // over the failure regions (every other region:
                                        // grazing, mirror, opposite, parameter endpoints, ...)
    size_t nonfinite = 0;               // samples where the variant gave NaN or Inf (not in max)
};

struct ChartCost {
    bool measured = false;  // false: the backend was not available
    double ns_per_eval = 0;
    // Vulkan only: ns per evaluation in a device sweep of as many samples (the sweep stream
    // generated and reduced in the shader: the evaluation's own cost, no transfers); 0 else.
    double sweep_ns_per_eval = 0;
    ChartError error;
    bool pareto = false;  // on the family's front for this backend (cost, error.max)
};

struct ChartPoint {
    std::string label;              // "schlick", "blinn_phong_normalized_approx (k = 2)"
    std::string function;           // the term or model evaluated
    std::string reference;          // what it is compared with
    std::string mapping;            // how its parameters come from the reference's, in words
    size_t spirv_instructions = 0;  // of its compute shader after spirv-opt (harness included)
    bool spirv_pareto = false;      // on the front of (instructions, lavapipe's error.max)
    ChartCost cost[3];              // indexed by Backend (cpu, vulkan, reference)
};

struct ChartFamily {
    std::string id;  // file name stem: distribution, geometry, fresnel, specular, diffuse, models
    std::string title;  // "Fresnel (F)"
    std::vector<ChartPoint> points;
};

struct ChartReport {
    size_t count = 0;
    unsigned repetitions = 0, threads = 0;
    std::string cpu_flags, vulkan_device;
    size_t harness_instructions = 0;  // SPIR-V instructions of a shader returning a constant
    std::vector<ChartFamily> families;
};

/// Measures every family. False with *error for a file error, a family that does not exist, or a
/// failed compile; Vulkan is left out (null figures) when no device can be created.
bool runChart(const ChartOptions& options, ChartReport* report, std::string* error);

/// The JSON data: every family, point, backend and figure (no NaN: what cannot be had is null).
std::string chartJson(const ChartReport& report);
/// One family's chart: four panels (ns/eval on the CPU float, lavapipe and double backends;
/// SPIR-V instructions), each error against cost, log-log, the Pareto front joined.
std::string chartSvg(const ChartReport& report, const ChartFamily& family);
/// Families' ids and titles in the order they are written.
std::string formatChartTable(const ChartReport& report);

}  // namespace facet::rt
