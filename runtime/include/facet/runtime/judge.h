// Judging agreement: a double evaluation of the IR with first-order error bounds, and the
// per-sample comparison of two backends.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "facet/ir.h"
#include "facet/layout.h"
#include "facet/runtime/backend.h"
#include "facet_bounds.h"

namespace facet::rt {

/// How far a float implementation of each transcendental may be from the correctly rounded
/// result: `ulps` of the result, plus for log and log2 an absolute error (an implementation
/// that computes log2 as exponent + polynomial has an absolute, not relative, error near
/// x = 1). pow(x, y) is bounded as pow_ulps of the result plus the relative error
/// ln 2 · |y| · log2_abs that an exp2(y · log2(x)) implementation inherits from log2. `ftz`
/// adds an absolute error of 2^-126 for an implementation that flushes subnormal results.
struct UlpTable {
    const char* name;
    double exp, exp2, log, log2, pow;
    double log_abs, log2_abs;
    bool ftz;
};
/// glibc 2.36's expf, exp2f, logf, log2f, powf: at most 1 ulp (the glibc manual's table of
/// known maximum errors lists 1 ulp or less for each on x86_64).
const UlpTable& glibcUlps();
/// lavapipe (Mesa 22.3, LLVM 15) as measured by tests/runtime/transcendental_test.cpp, which
/// fails if a run exceeds these.
const UlpTable& lavapipeUlps();

/// True if the function calls exp, exp2, log, log2, pow or erf: only these may differ between
/// two correct float targets. Everything else is + - * / sqrt, select, min, max (exact or
/// correctly rounded), on which lavapipe and the CPU must agree bit for bit.
bool usesTranscendentals(const Function& fn);

/// For one record: the double value of each output lane and first-order bounds on how far a
/// float evaluation under each error table can be from it (running error analysis: the sum
/// over operations of |d output / d operation| times the operation's own error: half an ulp
/// for correctly rounded operations, the table's ulps for transcendentals, and for constants
/// their representation error in float).
struct LaneBounds {
    double value[3] = {0, 0, 0};
    std::vector<std::array<double, 3>> bound;  // [table][lane]; +Inf where unbounded
    std::vector<uint8_t>
        unstable;  // [table]: a branch (the horizon rule, a select) may go either way
};
/// `fn` is an F64 lowering; `record` is a sample record in the function's layout; one bound per
/// table in `tables`. A caller evaluating many records passes `layout` (RecordLayout::of(fn),
/// computed once); without it each call derives it, a walk over every node.
void evaluateWithBounds(const Function& fn, const float* record,
                        const std::vector<const UlpTable*>& tables, LaneBounds* out,
                        const RecordLayout* layout = nullptr);

/// The double value of each output lane of `fn` (an F64 lowering) on one record, by the IR
/// interpreter (the same operations as the emitted double reference); lanes beyond the
/// function's outputs repeat its last lane.
/// `layout` as for evaluateWithBounds.
void evaluateF64(const Function& fn, const double* record, double out[3],
                 const RecordLayout* layout = nullptr);

/// The table as the compiled analysis takes it (facet_bounds.h).
errb::Table boundTable(const UlpTable& t);

/// A unit's compiled running error analysis (the cpp-bounds target): the same rules as
/// evaluateWithBounds (both call templates/cpp/facet_bounds.h), bit for bit, batched.
class CompiledBounds {
  public:
    CompiledBounds() = default;
    CompiledBounds(const FacetBoundsEntry* table, size_t count) : table_(table), count_(count) {}
    /// The standard library's, compiled at build time and linked in.
    static const CompiledBounds& builtin();
    /// The function compiled for `fn` (an F64 lowering), or null where there is none or it was
    /// emitted from a different lowering (another node count).
    FacetBoundsFn find(const Function& fn) const;
    size_t size() const { return count_; }

  private:
    const FacetBoundsEntry* table_ = nullptr;
    size_t count_ = 0;
};

/// evaluateWithBounds over records [0, n) of `stride` floats, in columns: value[i * 3 + c],
/// bound[t][i * 3 + c], unstable[t][i] (lanes beyond the function's outputs: 0).
struct BoundsBatch {
    std::vector<double> value;
    std::vector<std::vector<double>> bound;
    std::vector<std::vector<uint8_t>> unstable;
};
/// Runs a compiled analysis over the records on `threads` threads (0: every core); the result
/// does not depend on the thread count. `reads_tables`: false for a function without
/// transcendentals (usesTranscendentals), whose bounds are then the same for every table and
/// computed once; tables with equal entries are computed once either way.
void evaluateBoundsBatch(FacetBoundsFn fn, const float* records, uint32_t stride, size_t n,
                         const std::vector<const UlpTable*>& tables, BoundsBatch* out,
                         unsigned threads = 0, bool reads_tables = true);
/// The same by the interpreter, record by record (the oracle; and for functions with no
/// compiled analysis).
void interpretBoundsBatch(const Function& fn, const float* records, uint32_t stride, size_t n,
                          const std::vector<const UlpTable*>& tables, BoundsBatch* out,
                          const RecordLayout* layout = nullptr);

/// Distance in ulps between two floats (0 for two NaNs; UINT64_MAX when exactly one is NaN).
/// Inline: the comparison calls it for every value.
inline uint64_t ulpDistance(float a, float b) {
    const bool na = a != a, nb = b != b;
    if (na || nb) return na && nb ? 0 : UINT64_MAX;
    auto key = [](float f) {
        int32_t i;
        std::memcpy(&i, &f, sizeof i);
        return i < 0 ? -static_cast<int64_t>(i & 0x7fffffff) : static_cast<int64_t>(i);
    };
    const int64_t d = key(a) - key(b);
    return static_cast<uint64_t>(d < 0 ? -d : d);
}
/// One ulp of `v` (the gap to the next float away from zero; 2^-149 at zero).
double ulpOf(float v);

/// The outcome of comparing two backends over a sample set.
struct PairReport {
    Backend a = Backend::Cpu, b = Backend::Reference;
    std::string tolerance;          // how the tolerance was derived, in words
    size_t values = 0;              // samples × 3 channels compared
    size_t nonfinite_mismatch = 0;  // NaN/Inf in one but not the other (always a failure)
    size_t over_tolerance = 0;
    size_t unstable = 0;  // values at an unstable branch: checked, but left out of the statistics
    uint64_t max_ulp = 0, p99_ulp = 0;
    // p99_ulp is exact below PairAccumulator::kExactUlps; above, it is the upper edge of its
    // power-of-two bucket (or max_ulp, if smaller) and p99_exact is false.
    bool p99_exact = true;
    double max_rel = 0;  // |a − b| / max(|b|, floor), floor = 1e-6 × the largest |b|
    /// The error against its bound: the largest |a − b| / allowed over the values with a nonzero
    /// allowance, unstable ones included (they are checked too); 1 is the tolerance, above it
    /// the pair fails. `bounded` is false when every value had to be identical (0 ulp).
    double max_over_bound = 0;
    bool bounded = false;
    struct Worst {
        size_t sample = 0;
        int channel = 0;
        double a = 0, b = 0, allowed = 0;
        uint64_t ulp = 0;
        uint8_t region = 0;         // the sample's Region
        std::vector<float> inputs;  // the sample's record (empty where none was given)
    };
    std::vector<Worst> worst;  // failures first, then the largest ulp distances (at most 5)
    bool pass() const { return nonfinite_mismatch == 0 && over_tolerance == 0; }
    /// "vulkan_cpu": the pair's key in the JSON report.
    std::string key() const { return std::string(backendName(a)) + "_" + backendName(b); }
};

/// Compares a with b over a stream of values in chunks, in memory independent of the stream's
/// length: counts, max ulp and max relative error as running values, the p99 ulp from a
/// histogram (exact counts for distances below kExactUlps, one bucket per power of two above),
/// and the worst values with their samples' inputs. The result is the same as comparing the
/// whole stream at once, the relative error's floor included (1e-6 of the largest finite |b|
/// over the whole stream, known only at the end: compare.cpp, noteRelative, keeps what it takes).
class PairAccumulator {
  public:
    static constexpr size_t kWorst = 5;
    static constexpr uint64_t kExactUlps = uint64_t{1} << 16;

    PairAccumulator(Backend a, Backend b, std::string tolerance_words);
    /// The next `n` values of the stream (3 per sample: r, g, b), starting at sample
    /// `first_sample`. `allowed_abs[i]` is the absolute tolerance of value i (0 = the two must be
    /// identical floats; a null `allowed_abs`: 0 for every value). Values whose `unstable` flag is
    /// set (may be null) are checked but not counted in the ulp and relative-error statistics.
    /// `records` (may be null) holds the chunk's samples, `stride` floats each, `regions` (may be
    /// null) their regions. A long run is split over `threads` threads (0: every core) at sample
    /// boundaries, each part into an accumulator of its own, merged in stream order: the report is
    /// the same for any split.
    void add(size_t first_sample, size_t n, const double* a, const double* b,
             const double* allowed_abs, const uint8_t* unstable, const float* records,
             uint32_t stride, const uint8_t* regions, unsigned threads = 0);
    PairReport finish() const;
    /// Takes `other`'s figures, its backends and tolerance words kept: what it would hold had
    /// every value `other` saw been given to it.
    void takeFiguresOf(const PairAccumulator& other);
    /// For the tests: false records every value by the general case alone, the definition that
    /// addSerial's blocks of plain values must reproduce field for field (default true).
    void useBlocks(bool on) { blocks_ = on; }
    /// For the tests: the ulp histogram behind the p99, kExactUlps exact counts, then 64 counts
    /// by floor(log2(ulp)) for the distances at or past kExactUlps.
    std::vector<uint64_t> ulpHistogram() const;

  private:
    void addSerial(size_t first_sample, size_t n, const double* a, const double* b,
                   const double* allowed_abs, const uint8_t* unstable, const float* records,
                   uint32_t stride, const uint8_t* regions);
    /// Value i of a chunk by the general case (every kind of value, in stream order).
    void addValue(size_t first_sample, size_t i, const double* a, const double* b,
                  const double* allowed_abs, const uint8_t* unstable, const float* records,
                  uint32_t stride, const uint8_t* regions);
    /// Takes in the values `later` saw, all of them after this one's in the stream.
    void merge(const PairAccumulator& later);
    void keep(std::vector<PairReport::Worst>* list, bool failure, PairReport::Worst w,
              const float* records, uint32_t stride, size_t chunk_sample, const uint8_t* regions);
    void noteRelative(double diff, double abs_b);
    /// Makes exact_ hold `dist` (< kExactUlps).
    void growExact(uint64_t dist);
    /// exact_'s first size. It grows by doubling to kExactUlps as larger distances come: most
    /// pairs stay within a few ulps, and an accumulator per part of every comparison does not
    /// then zero (and fault in) 512 KiB it never reads.
    static constexpr size_t kFirstExact = 64;
    struct RelPoint {
        double diff, abs_b, r;
    };
    PairReport r_;
    double largest_b_ = 0, small_diff_ = 0;
    std::vector<RelPoint> rel_front_;  // diff ascending, r descending
    std::vector<uint64_t> exact_;      // [ulp] for ulp < exact_.size() <= kExactUlps; above: 0
    std::array<uint64_t, 64> log2_{};  // [floor(log2(ulp))] for ulp >= kExactUlps
    std::vector<PairReport::Worst> fails_, largest_;  // each sorted, at most kWorst
    bool blocks_ = true;
};

/// Compares a with b value by value (one chunk of a PairAccumulator): see there.
PairReport comparePair(Backend a_backend, Backend b_backend, const std::vector<double>& a,
                       const std::vector<double>& b, const std::vector<double>& allowed_abs,
                       const std::string& tolerance_words,
                       const std::vector<uint8_t>* unstable = nullptr);

}  // namespace facet::rt
