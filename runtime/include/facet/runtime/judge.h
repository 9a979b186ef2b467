// Judging agreement: a double evaluation of the IR with first-order error bounds, and the
// per-sample comparison of two backends.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "facet/ir.h"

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
    double bound[2][3] = {{0, 0, 0}, {0, 0, 0}};  // [table][lane]; +Inf where unbounded
    bool unstable[2] = {false, false};  // a branch (the horizon rule, a select) may go either way
};
/// `fn` is an F64 lowering; `record` is a sample record in the function's layout.
void evaluateWithBounds(const Function& fn, const float* record, const UlpTable* tables[2],
                        LaneBounds* out);

/// The double value of each output lane of `fn` (an F64 lowering) on one record, by the IR
/// interpreter (the same operations as the emitted double reference); lanes beyond the
/// function's outputs repeat its last lane.
void evaluateF64(const Function& fn, const double* record, double out[3]);

/// Distance in ulps between two floats (0 for two NaNs; UINT64_MAX when exactly one is NaN).
uint64_t ulpDistance(float a, float b);
/// One ulp of `v` (the gap to the next float away from zero; 2^-149 at zero).
double ulpOf(float v);

/// The outcome of comparing two backends over a sample set.
struct PairReport {
    std::string a, b;               // backend names
    std::string tolerance;          // how the tolerance was derived, in words
    size_t values = 0;              // samples × 3 channels compared
    size_t nonfinite_mismatch = 0;  // NaN/Inf in one but not the other (always a failure)
    size_t over_tolerance = 0;
    size_t unstable = 0;  // values at an unstable branch: checked, but left out of the statistics
    uint64_t max_ulp = 0, p99_ulp = 0;
    double max_rel = 0;  // |a − b| / max(|b|, floor), floor = 1e-6 × the largest |b|
    struct Worst {
        size_t sample = 0;
        int channel = 0;
        double a = 0, b = 0, allowed = 0;
        uint64_t ulp = 0;
    };
    std::vector<Worst> worst;  // failures first, then the largest ulp distances (at most 5)
    bool pass() const { return nonfinite_mismatch == 0 && over_tolerance == 0; }
};

/// Compares a with b value by value. `allowed_abs[i]` is the absolute tolerance of value i
/// (0 = the two must be identical floats). Values whose `unstable` flag is set (may be null)
/// are checked but not counted in the ulp and relative-error statistics.
PairReport comparePair(const std::string& name_a, const std::string& name_b,
                       const std::vector<double>& a, const std::vector<double>& b,
                       const std::vector<double>& allowed_abs, const std::string& tolerance_words,
                       const std::vector<uint8_t>* unstable = nullptr);

}  // namespace facet::rt
