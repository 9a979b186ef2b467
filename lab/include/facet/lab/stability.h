// The stability matrix (issue 4, items 2 and 3): every function of a unit (terms, their
// visibility forms, the unguarded variants, models) evaluated on every backend over the regions
// where shading formulas fail, counting NaN, Inf and negative values and measuring the error
// of the float backends against the double reference; and a heat map per term of its float
// relative error over the two angles that matter for it.
//
// Regions (each `samples_per_region` deterministic float records; directions random in the
// upper hemisphere around a random N unless the region constrains them; parameters stratified
// over their ranges unless the region sets them):
//   random                  no constraint (the baseline)
//   nol_0 nol_1e-7 nol_1e-4 nol_neg   NoL exactly 0, 1e-7, 1e-4, -1e-7 (half the samples in
//   nov_0 ... nov_neg                 an axis-aligned frame, where these are exact in float)
//   both_0                  NoL = NoV = 0
//   alpha_0 alpha_1e-10 alpha_1e-4 alpha_1   every parameter named alpha, alpha_t, alpha_b at
//                           that value; a model's `roughness` at sqrt of it (alpha = r^2); half
//                           the samples a tilted mirror (V = reflect(L), NoH = 1 in double)
//   alpha_lo                a model's roughness at the low end of its range (models only)
//   n_1 n_10 n_100 n_1000 n_10000   a float parameter `n` (an exponent) at that value; half
//                           the samples near the lobe's peak (V close to the mirror of L)
//   mirror                  L = V = N (half with the alpha parameters at 0)
//   opposite                L = -V exactly (half), and 1e-6 apart (half)
//   tangent_l tangent_v     T parallel to L (V): L = T exactly, L = -T, or L in the plane of N
//                           and T (only for functions that read T)
//   f0_0 f0_1               a parameter named f0 at 0 and 1 (all channels)
//   ior_1                   a parameter named ior at 1 (half the samples with LoH near 0)
//   colour_0                every rgb parameter whose range starts at 0 set to 0: one channel
//                           (r, g or b in turn) or all three
// Which regions a function gets follows its parameters (stabilityRegions).
//
// Errors, per (function, region, backend), over the function's output lanes: NaN, Inf and
// negative counts (a value is one lane of one sample), and where both the backend and the
// reference are finite the max absolute error |a - r| and the max relative error
// |a - r| / |r| (|a| > 0 = r counts as relative error 1; 0 = 0 counts as 0).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/ir.h"
#include "facet/runtime/check.h"
#include "facet/runtime/samples.h"

namespace facet::rt {

/// The regions of the matrix, in table order.
const std::vector<std::string>& stabilityRegionNames();
/// What a region is, in words (for the report's legend).
std::string stabilityRegionDescription(const std::string& region);
/// The regions that apply to `fn` (its parameters decide: alpha regions only for alpha-like
/// parameters or a model's roughness, exponents for a float `n`, ...).
std::vector<std::string> stabilityRegions(const Function& fn);
/// The samples of one region for `fn`: exactly `count` records in fn's layout, the same on
/// every machine for the same arguments. Empty if the region does not apply.
SampleSet stabilitySamples(const Function& fn, const std::string& region, size_t count,
                           uint64_t seed);

struct StabilityOptions {
    size_t samples_per_region = 256;
    uint64_t seed = 1;
    /// Any of "vulkan", "cpu", "reference"; "vulkan" is skipped when the checker has no Vulkan.
    std::vector<std::string> backends = {"vulkan", "cpu", "reference"};
    /// Function names to run (empty: every function of the unit: terms, visibility forms,
    /// models and materials).
    std::vector<std::string> only;
};

/// One cell of the matrix.
struct StabilityCell {
    std::string function;
    std::string kind;  // D, G, G-vis, F, diffuse, specular, model, material
    std::string region;
    std::string backend;  // vulkan, cpu, reference
    size_t samples = 0;
    size_t values = 0;  // samples x output lanes
    size_t nan = 0, inf = 0, negative = 0;
    size_t compared = 0;  // values where backend and reference are both finite
    double max_abs = 0, max_rel = 0;
    /// The first failing sample (NaN, Inf or negative), as a record in the function's
    /// layout, with its value; empty when the cell is clean.
    std::vector<float> first_failure;
    double first_failure_value = 0;
    /// The region puts a parameter outside its declared range (`in [lo, hi]`): what happens
    /// there is reported apart, not as a failure of the function.
    bool outside_domain = false;
    bool unguarded = false;  // the function is an `@unguarded` form (not expected to be clean)
    bool clean() const { return nan == 0 && inf == 0 && negative == 0; }
};

struct StabilityMatrix {
    std::vector<std::string> backends;  // those that ran
    size_t samples_per_region = 0;
    uint64_t seed = 0;
    std::string device;                // the Vulkan device's name ("" without Vulkan)
    std::vector<StabilityCell> cells;  // function order, then region, then backend
    double seconds = 0;
    /// Cells with any NaN, Inf or negative value.
    /// The cells with NaN, Inf or negative values inside the declared domains.
    std::vector<const StabilityCell*> failures() const;
    /// The cells with NaN, Inf or negative values where the region leaves a declared domain.
    std::vector<const StabilityCell*> outsideDomain() const;
    const StabilityCell* find(const std::string& function, const std::string& region,
                              const std::string& backend) const;
};

/// The term kind of a function of `code` ("D", "G", "G-vis", "F", "diffuse", "specular",
/// "model", "material").
std::string stabilityKind(const UnitCode& code, const Function& fn);

/// Runs the matrix. `checker` needs Vulkan only when "vulkan" is among the backends.
bool runStability(Checker& checker, const UnitCode& code, const StabilityOptions& opts,
                  StabilityMatrix* out, std::string* error);

/// The Markdown report: a legend, the failures (cell by cell), and per function the worst
/// errors over its regions.
std::string stabilityMarkdown(const StabilityMatrix& m);
/// The JSON report: options, legend, every cell.
std::string stabilityJson(const StabilityMatrix& m);

/// A heat map of one term: the float (CPU) relative error against the double reference over
/// two axes (see stabilityHeatMap), 128 x 128 pixels.
struct HeatMap {
    std::string function;
    std::string kind;
    std::string x_axis, y_axis;  // what each axis is, with its range
    int width = 128, height = 128;
    std::vector<uint8_t> rgb;  // width * height * 3, row 0 at the top (y axis maximum)
    /// Per pixel: 0 finite and non-negative, 2 negative, 3 Inf, 4 NaN (1: only the reference
    /// is not finite).
    std::vector<uint8_t> severity;
    /// The axes' numeric ranges (x left to right, y bottom to top); y_lo == y_hi: no y sweep.
    double x_lo = 0, x_hi = 90, y_lo = 0, y_hi = 90;
    size_t nan = 0, inf = 0, negative = 0;
    double max_rel = 0;  // over the finite pixels
};

/// The heat map's axes by term kind (x left to right, y bottom to top):
///   D         x = theta_h in [0, 90] degrees, y = alpha in [0, 1] (blinn_phong_ndf: log10 n in
///             [0, 4]); L and V 20 degrees either side of H, across the plane of N and H
///   G, G-vis  x = theta_l, y = theta_v in [0, 90], L and V on opposite sides in one plane
///   F         x = theta_d (LoH = cos theta_d) in [0, 90], y = the first parameter over its
///             range (all channels), H = N
///   specular  x = theta_l, y = theta_v in [0, 90] in the plane of incidence (V on the mirror
///             side; T in that plane)
///   diffuse   x = theta_l, y = theta_v in [0, 90], V on the same side as L
/// Other parameters at the middle of their ranges (alpha 0.3, n 32). Colour: log10 of the
/// relative error from -9 (dark blue) to 0 (red), white at >= 1, black where exact; NaN
/// magenta, Inf yellow, negative cyan, grey where only the reference is not finite.
bool stabilityHeatMap(const UnitCode& code, size_t index, HeatMap* out, std::string* error);
/// The legend of the heat maps' colours, in words.
std::string heatMapLegend();
/// The heat map as a picture a person reads: an SVG with the map (its PNG embedded, scaled 3×,
/// pixels kept square), a title, both axes with ticks and labels, a colour bar of the relative
/// error, swatches for NaN, Inf, negative, exact and >= 1, and a marker beside every row and
/// under every column that holds a NaN, Inf or negative pixel (so a single failing row shows).
std::string heatMapSvg(const HeatMap& h);

/// Writes stability.md, stability.json and heatmaps/<function>.png under `dir` (each file
/// atomically; the folder is created).
bool writeStabilityReport(const std::string& dir, const StabilityMatrix& m,
                          const std::vector<HeatMap>& maps, std::string* error);

/// A PNG file (8-bit RGB, no interlace, compressed; libpng) of `rgb` (width * height * 3
/// bytes, rows top to bottom). Throws std::invalid_argument if the sizes do not match.
std::string encodePng(int width, int height, const std::vector<uint8_t>& rgb);

}  // namespace facet::rt
