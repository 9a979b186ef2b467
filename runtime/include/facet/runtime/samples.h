// Sample sets: the inputs a model is evaluated on when variants are compared.
//
// A sample is one record of floats: N.xyz L.xyz V.xyz T.xyz, then each parameter's lanes in
// declared order (an rgb parameter has three). Samples come either from generateSamples
// (deterministic: stratified directions over the hemisphere and parameter ranges, plus the edge
// regions where methods fail) or from a user's CSV file (parseSamplesCsv / readSamplesCsv).
// formatResultsCsv writes samples with their results; parseResultsCsv reads the results back.
//
// CSV files: a header row of column names, then one row per sample, cells separated by ','
// (spaces and tabs around a cell are ignored; no quoting). Line ends "\n" or "\r\n"; blank lines
// at the end are ignored. Columns: n.x n.y n.z l.x l.y l.z v.x v.y v.z (required), t.x t.y t.z
// (all three or none; required when the model needs a tangent), then parameters by name (a
// float or bool parameter as `name`, an rgb one as name.r name.g name.b: all three or none), in
// any order. Result columns f.r f.g f.b are ignored by parseSamplesCsv, so a results file can be
// read back as samples. Errors read "PATH:LINE:COL: error: expected ..., found ...".
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/ir.h"
#include "facet/layout.h"

namespace facet::rt {

// One model parameter: the generator's one description of it (facet/ir.h: name, type, range,
// default, doc); its place in the record is facet/layout.h's.
using ParamSpec = IrParam;

struct SampleSet {
    uint32_t stride = 12;  // floats per record: N.xyz L.xyz V.xyz T.xyz, then parameter lanes
    std::vector<std::string> columns;  // CSV column names of the record, in record order
    std::vector<float> data;           // count() * stride
    std::vector<uint8_t> region;       // per sample: the Region that produced it (for reports)
    size_t count() const { return stride == 0 ? 0 : data.size() / stride; }
    const float* record(size_t i) const { return data.data() + i * stride; }
};

enum class Region : uint8_t {
    Stratified,        // stratified directions and parameters
    GrazingL,          // NoL in {0, 1e-7, 1e-4, 1e-2, -1e-7, -1e-4}
    GrazingV,          // NoV likewise
    GrazingBoth,       // NoL = NoV from that list
    MirrorLV,          // L = V exactly (also L = V = N)
    Opposite,          // L = -V exactly, or within 1e-4
    TangentParallelL,  // L in the plane of N and T (L = T and L = -T included)
    TangentParallelV,  // V likewise
    ParamLow,          // parameters exactly at their low endpoints
    ParamHigh,         // parameters exactly at their high endpoints
    User,              // from a CSV file
};
inline constexpr int kRegionCount = 11;

// "stratified", "grazing_l", "grazing_v", "grazing_both", "mirror_lv", "opposite",
// "tangent_parallel_l", "tangent_parallel_v", "param_low", "param_high", "user"; "?" otherwise.
const char* regionName(Region r);

// Exactly `count` samples, the same on every machine and compiler for the same arguments (the
// generator uses integer hashing and IEEE double arithmetic only: no libm transcendentals).
// About 85% are stratified: a random orthonormal frame (N, T) per sample (one in eight
// axis-aligned), L and V uniform over the upper hemisphere around N by Latin hypercube
// stratification in (cos theta, phi) with cos theta in [1e-5, 1] so NoL, NoV > 0 also after
// rounding; each parameter lane stratified likewise over its range (float uniform in [lo, hi],
// log-uniform where lo > 0 and hi / lo > 100; a parameter without a range: its default times
// [0.5, 1.5], or [0, 1] if the default is 0; bools alternate, the k-th bool with period 2^k).
// The other 15% cycle through the edge regions (see Region), half of each region's samples in
// axis-aligned frames where the edge values are exact, half in random frames. ParamLow and
// ParamHigh set all parameters to an endpoint, or one parameter with the others random.
// Every direction is normalized in double, then rounded to float.
SampleSet generateSamples(const std::vector<ParamSpec>& params, size_t count, uint64_t seed);
// Samples [first, first + n) of generateSamples(params, count, seed), the same records and
// regions, generated without the others (clipped to count): a stream of chunks in constant
// memory. The Latin hypercube strata are a permutation over the whole count, computed per index.
SampleSet generateSampleRange(const std::vector<ParamSpec>& params, size_t count, uint64_t seed,
                              size_t first, size_t n);

// The record's column names (RecordLayout::columns): n.x ... t.z, then the parameters (rgb as
// name.r, name.g, name.b).
inline std::vector<std::string> sampleColumns(const std::vector<ParamSpec>& params) {
    return RecordLayout::columns(params);
}

// A non-bool parameter lane at u in [0, 1]: uniform over its range, log-uniform where lo > 0 and
// hi / lo > 100; without a range, its default times [0.5, 1.5] (or [0, 1] for a 0 default).
// The one parameter sampler: the sample generator and the lab's sweeps both use it.
double sampleParamLane(const ParamSpec& p, int lane, double u);

// A user's samples (see the CSV format above). Directions are used as given (not renormalized);
// without t.* columns, T is a unit vector perpendicular to N chosen deterministically. Missing
// parameters take their defaults. Numbers are parsed exactly to double (inf, -inf, nan
// accepted), then rounded to float. Bool cells must be 0 or 1. Every region is User.
// False with *error on a malformed file; *out is unchanged then.
bool parseSamplesCsv(const std::string& path_for_messages, const std::string& text,
                     const std::vector<ParamSpec>& params, bool needs_tangent, SampleSet* out,
                     std::string* error);
// parseSamplesCsv on the file's contents; "PATH: error: cannot read ..." when it cannot be read.
bool readSamplesCsv(const std::string& path, const std::vector<ParamSpec>& params,
                    bool needs_tangent, SampleSet* out, std::string* error);

// `in`'s columns plus f.r, f.g, f.b from f (count() * 3 values). Inputs with 9 significant
// digits (round-trips a float); results with `digits` (9 for float results, 17 for double).
// NaN is written "nan", infinities "inf" and "-inf".
std::string formatResultsCsv(const SampleSet& in, const double* f, int digits);

// The f.r, f.g, f.b columns of such a file (count * 3 doubles, parsed exactly). Other cells are
// not interpreted, but every row must have as many cells as the header.
bool parseResultsCsv(const std::string& path_for_messages, const std::string& text,
                     std::vector<double>* f, std::string* error);

}  // namespace facet::rt
