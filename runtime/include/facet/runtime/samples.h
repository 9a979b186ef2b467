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
//
// Two versions of the stream (SampleStream). v1 (the default) is the above, in double. v2 has
// the same regions in the same places, its edge cases made the same ways; it is made in float,
// about three times as fast: each stratified dimension (L's and V's cos theta and azimuth, each
// non-bool parameter lane) is a randomly shifted Kronecker lattice, the R-sequence (Roberts
// 2018: alpha_d = phi^-(d+1), phi the root of x^(D+1) = x + 1, D the dimensions), in place of
// the Latin hypercube: every one-dimensional projection is equidistributed with at most three
// gap lengths (the three-distance theorem) and the joint distribution is low-discrepancy, where
// the Latin hypercube pairs its strata at random; every random draw is a 32-bit hash of the
// index and seed; each direction is normalized by one reciprocal in float (unit to 4.5 float
// ulps where v1's are to one). Parameters use the same rules (sampleParamLane) from the lattice
// coordinate or draw. Directions resolve 2^23 steps per dimension (float), so beyond about 8M
// samples v2 stratifies directions no finer. Like v1 it is the same on every machine and
// compiler, and it never changes: another stream would be another version.
enum class SampleStream : uint8_t { V1 = 1, V2 = 2 };
// The stream `facet check` and the library's callers generate unless told otherwise (`facet
// check --sample-stream v1` for v1, every report before stop 28). v2 since stop 28: on its
// samples the lab found an avoidable error of the exact conductor Fresnel (4e-4 relative, a
// nearly index-matched channel) that v1's never drew; the term was fixed first.
inline constexpr SampleStream kDefaultSampleStream = SampleStream::V2;
// "v1", "v2".
const char* sampleStreamName(SampleStream s);
// "1" or "v1", "2" or "v2": false otherwise.
bool parseSampleStream(const std::string& text, SampleStream* out);

SampleSet generateSamples(const std::vector<ParamSpec>& params, size_t count, uint64_t seed,
                          SampleStream stream = kDefaultSampleStream);
// Samples [first, first + n) of generateSamples(params, count, seed), the same records and
// regions, generated without the others (clipped to count): a stream of chunks in constant
// memory. v1's Latin hypercube strata are a permutation over the whole count, computed per
// index; v2's lattice points are a function of the index.
SampleSet generateSampleRange(const std::vector<ParamSpec>& params, size_t count, uint64_t seed,
                              size_t first, size_t n, SampleStream stream = kDefaultSampleStream);
// The same into *out, reusing its storage (a stream of chunks touches no new memory). On every
// core: each sample depends on its index alone, so the result is the same on any number.
void generateSampleRange(const std::vector<ParamSpec>& params, size_t count, uint64_t seed,
                         size_t first, size_t n, SampleSet* out,
                         SampleStream stream = kDefaultSampleStream);

// The record's column names (RecordLayout::columns): n.x ... t.z, then the parameters (rgb as
// name.r, name.g, name.b).
inline std::vector<std::string> sampleColumns(const std::vector<ParamSpec>& params) {
    return RecordLayout::columns(params);
}

// A non-bool parameter lane at u in [0, 1]: uniform over its range, log-uniform where lo > 0 and
// hi / lo > 100; without a range, its default times [0.5, 1.5] (or [0, 1] for a 0 default).
// The one parameter sampler: the sample generator and the lab's sweeps both use it.
double sampleParamLane(const ParamSpec& p, int lane, double u);

// How strictly a user's samples are checked.
struct CsvOptions {
    // Accept NaN, inf and numbers that become inf or 0 in float (stability experiments). Such
    // values skip the range and unit-length checks.
    bool allow_nonfinite = false;
    // Renormalize direction vectors whose length differs from 1 by more than kUnitTolerance
    // (one warning per file) instead of rejecting them. A zero vector is always an error.
    bool renormalize = false;
};

// |length - 1| of a direction (n, l, v, and t when given), computed in double from the float
// components, may be at most this (float rounding of a unit vector's components gives ~1e-7).
inline constexpr double kUnitTolerance = 1e-5;
// The largest samples file read (a million samples with ten parameters is ~150 MB).
inline constexpr unsigned long long kMaxCsvBytes = 1ull << 30;

// A user's samples (see the CSV format above). A UTF-8 byte order mark is skipped. At least one
// sample row is required. Numbers are parsed exactly to double, then rounded to float; unless
// options.allow_nonfinite, a cell is an error when it is nan, inf or -inf, or would become
// +-inf (|x| > 3.40282347e38) or 0 (a nonzero |x| below float's smallest subnormal) in float.
// A parameter with a declared range must lie in it (compared in float: [float(lo), float(hi)]);
// bool cells must be 0 or 1. Directions must be unit vectors (see kUnitTolerance) unless
// options.renormalize; zero vectors are errors. Without t.* columns, T is a unit vector
// perpendicular to N chosen deterministically. Missing parameters take their defaults. Every
// region is User. Errors are "PATH:LINE:COL: error: expected ..., found ..." at the offending
// cell (a vector's at its x cell). False with *error on a malformed file; *out is unchanged
// then. Warnings ("PATH:LINE:COL: warning: ...") are appended to *warnings when given.
bool parseSamplesCsv(const std::string& path_for_messages, const std::string& text,
                     const std::vector<ParamSpec>& params, bool needs_tangent, SampleSet* out,
                     std::string* error, const CsvOptions& options = {},
                     std::vector<std::string>* warnings = nullptr);
// parseSamplesCsv on the file's contents, warnings printed to stderr; "PATH: error: cannot read
// ..." when it cannot be read (also for a folder, device or FIFO), and an error for a file over
// kMaxCsvBytes.
bool readSamplesCsv(const std::string& path, const std::vector<ParamSpec>& params,
                    bool needs_tangent, SampleSet* out, std::string* error,
                    const CsvOptions& options = {});

// How many of the generated stream's samples `facet check` keeps from model to model (every
// chunk's records, so that the next model with the same parameters takes them): up to this
// count all of them, above it the last chunk only. 2^20 records of the library's widest model
// are 80 MB.
inline constexpr size_t kKeptStreamSamples = size_t(1) << 20;
// Bytes `facet check` needs for `count` generated samples of records of `stride` floats checked
// in chunks of `chunk` samples (an estimate of the peak: the kept records (kKeptStreamSamples),
// one chunk's results, tolerances and buffers, and each pair's fixed statistics). Independent
// of `count` above kKeptStreamSamples. SIZE_MAX when the product overflows.
size_t estimateCheckMemory(size_t count, uint32_t stride, size_t chunk);
// The most samples per model `facet check` runs (2^34, about two days at 100 M samples/s): a
// larger --count is refused as a usage error before anything runs.
inline constexpr size_t kMaxCheckCount = size_t(1) << 34;
// Memory this process can still use, in bytes: MemAvailable of /proc/meminfo, else
// sysconf(_SC_AVPHYS_PAGES) * page size; at most RLIMIT_AS when one is set.
size_t availableMemory();

// `in`'s columns plus f.r, f.g, f.b from f (count() * 3 values). Inputs with 9 significant
// digits (round-trips a float); results with `digits` (9 for float results, 17 for double).
// NaN is written "nan", infinities "inf" and "-inf".
std::string formatResultsCsv(const SampleSet& in, const double* f, int digits);

// The f.r, f.g, f.b columns of such a file (count * 3 doubles, parsed exactly). Other cells are
// not interpreted, but every row must have as many cells as the header.
bool parseResultsCsv(const std::string& path_for_messages, const std::string& text,
                     std::vector<double>* f, std::string* error);

}  // namespace facet::rt
