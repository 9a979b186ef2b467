// facet running error analysis: the one definition of each IR operation's first-order error
// bound. The runtime's IR interpreter (runtime/src/judge/bounds.cpp, the oracle) and the code
// the cpp-bounds target emits (a compiled copy of the same analysis, batched over records) both
// call these functions, so a rule is written once and both evaluate it bit for bit alike
// (tests/check/compiled_bounds_test.cpp). Needs facet_prelude.h (lib::pow) and
// -ffp-contract=off. Written without branches where a vectorized loop needs none: every
// function returns what its straightforward branching form returns, bit for bit.
#ifndef FACET_BOUNDS_H_
#define FACET_BOUNDS_H_

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#ifndef FACET_PRELUDE_H_  // (a generated file carries the prelude's text before this one's)
#include "facet_prelude.h"
#endif

namespace facet {
namespace errb {

/// A float implementation's transcendental errors (facet/runtime/judge.h's UlpTable, without
/// its name): ulps of the result, log and log2 absolute errors, and whether subnormal results of
/// exp, exp2 and pow are flushed to zero.
struct Table {
    double exp, exp2, log, log2, pow;
    double log_abs, log2_abs;
    int ftz;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One ulp of `v`: the gap to the next float away from zero (2^-149 at zero; +Inf for an
/// infinite or NaN `v`, and for the largest float).
inline double ulpOf(float v) {
    const float a = std::fabs(v);
    uint32_t bits;
    std::memcpy(&bits, &a, sizeof bits);
    const uint32_t up = bits + 1;  // nextafter(a, +Inf) for a finite a >= 0
    float next;
    std::memcpy(&next, &up, sizeof next);
    const double gap = static_cast<double>(next) - a;
    return bits >= 0x7f800000u ? kInf : gap;
}

/// |d| · err, and 0 where err is 0 (also for an infinite d).
inline double times(double d, double err) {
    const double p = std::fabs(d) * err;
    return err == 0 ? 0.0 : p;
}

// The operation's own error, with result v.

/// A constant's float representation error.
inline double errConst(double value) {
    return std::fabs(static_cast<double>(static_cast<float>(value)) - value);
}
/// + - * / sqrt: correctly rounded, half an ulp of the float result.
inline double errRounded(double v) {
    return 0.5 * ulpOf(static_cast<float>(v));
}
/// A transcendental: `ulps` ulps of the result, plus an absolute `extra`, plus 2^-126 where it
/// flushes subnormal results (`flushes`) and the table says the implementation does (`ftz`).
inline double errLib(double v, double ulps, double extra, bool flushes, int ftz) {
    return ulps * ulpOf(static_cast<float>(v)) + extra + (flushes && ftz ? 0x1p-126 : 0.0);
}
/// pow's absolute extra error: the relative ln 2 · |y| · log2_abs of an exp2(y · log2 x).
inline double powExtra(double v, double y, double log2_abs) {
    return std::fabs(v) * M_LN2 * std::fabs(y) * log2_abs;
}

// Propagation: the bound on the result's error inherited from operand errors ea, eb (values x,
// y; r the exact result).

inline double propSum(double ea, double eb) {
    return ea + eb;
}
inline double propMul(double x, double y, double ea, double eb) {
    return times(y, ea) + times(x, eb) + ea * eb;
}
inline double propDiv(double x, double y, double ea, double eb) {
    const double q = (times(1, ea) + times(x / y, eb)) / (std::fabs(y) - eb);
    const double blown = ea + eb > 0 ? kInf : 0.0;
    return eb >= std::fabs(y) ? blown : q;
}
/// A monotone one-argument function `f`: the worst case over [x - ea, x + ea] (exact where a
/// first-order bound fails: sqrt near 0, log near 0).
template <typename F>
inline double spread1(F f, double x, double ea, double r) {
    if (ea == 0) return 0.0;
    const double lo = f(x - ea), hi = f(x + ea);
    const double w = std::max(std::fabs(lo - r), std::fabs(hi - r));
    return std::isnan(w) ? kInf : w;
}
inline double sqrtClamped(double a) {
    return std::sqrt(std::max(a, 0.0));
}
/// spread1 of sqrtClamped, without a branch (sqrt does not trap).
inline double spreadSqrt(double x, double ea, double r) {
    const double lo = sqrtClamped(x - ea), hi = sqrtClamped(x + ea);
    const double w = std::max(std::fabs(lo - r), std::fabs(hi - r));
    const double s = std::isnan(w) ? kInf : w;
    return ea == 0 ? 0.0 : s;
}
inline double expD(double a) {
    return std::exp(a);
}
inline double exp2D(double a) {
    return std::exp2(a);
}
inline double logD(double a) {
    return std::log(a);
}
inline double log2D(double a) {
    return std::log2(a);
}
inline double erfD(double a) {
    return std::erf(a);
}
// Closed forms of the spreads of exp, exp2, log, log2 and pow (an exact exponent), in place of
// their corners: one library call per operation (the value's) instead of three, and no
// cancellation between two nearly equal library values (the corners' difference of two values
// each within an ulp loses the bound's low digits where ea is a few float ulps of x). Each is an
// upper bound of the exact spread, derived in its comment, and is multiplied by kSpreadSlack:
// its four or five roundings (each at most 2^-53 relative) stay inside it. Outside its
// conditions (a large ea; an operand, value or bound that is 0, subnormal or not finite, where
// the roundings are no longer relative) each falls back to the corners.
constexpr double kSpreadSlack = 1 + 0x1p-40;
constexpr double kNormal = std::numeric_limits<double>::min();
constexpr double kLargest = std::numeric_limits<double>::max();
inline bool normalPositive(double v) {
    return v >= kNormal && v <= kLargest;
}
/// exp over [x - ea, x + ea], r = e^x: the farthest value is e^(x + ea), and
/// e^(x + ea) - r = r (e^ea - 1) <= r ea / (1 - ea) for ea < 1 (e^t - 1 = sum t^k / k! against
/// t / (1 - t) = sum t^k); r - e^(x - ea) = r (1 - e^-ea) <= r ea is smaller.
inline double spreadExp(double x, double ea, double r) {
    if (ea == 0) return 0.0;
    const double w = r * ea / (1 - ea) * kSpreadSlack;
    return ea <= 0.5 && normalPositive(r) && normalPositive(w) ? w : spread1(expD, x, ea, r);
}
/// exp2, r = 2^x: 2^(x + ea) - r = r (e^t - 1) with t = ea ln 2, <= r t / (1 - t) (as exp).
inline double spreadExp2(double x, double ea, double r) {
    if (ea == 0) return 0.0;
    const double t = ea * M_LN2;
    const double w = r * t / (1 - t) * kSpreadSlack;
    return t <= 0.5 && normalPositive(r) && normalPositive(w) ? w : spread1(exp2D, x, ea, r);
}
/// log over [x - ea, x + ea], x > 0, t = ea / x < 1: the farthest value is log(x - ea), and
/// log x - log(x - ea) = -log(1 - t) = sum t^k / k <= sum t^k = t / (1 - t) = ea / (x - ea);
/// log(x + ea) - log x = log(1 + t) <= t is smaller.
inline double spreadLog(double x, double ea, double r) {
    if (ea == 0) return 0.0;
    const double w = ea / (x - ea) * kSpreadSlack;
    return ea <= 0.5 * x && normalPositive(x) && normalPositive(w) ? w : spread1(logD, x, ea, r);
}
/// log2: log's spread over ln 2.
inline double spreadLog2(double x, double ea, double r) {
    if (ea == 0) return 0.0;
    const double w = ea / ((x - ea) * M_LN2) * kSpreadSlack;
    return ea <= 0.5 * x && normalPositive(x) && normalPositive(w) ? w : spread1(log2D, x, ea, r);
}
/// pow with an exact exponent y over [x - ea, x + ea], x > 0, r = x^y: by the mean value
/// theorem |(x ± ea)^y - r| <= |y| ea max ξ^(y - 1) over ξ in the interval. With k = y - 1 and
/// t = ea / x that maximum is x^k (1 + t)^k <= x^k e^(k t) for k >= 0, or x^k (1 - t)^k =
/// x^k e^(-|k| log(1 - t)) <= x^k e^(|k| t / (1 - t)) for k < 0; both at most x^k e^s with
/// s = |k| t / (1 - t) = |y - 1| ea / (x - ea), and e^s <= 1 / (1 - s) for s < 1. So the
/// spread is at most |y| ea (r / x) / (1 - s), used for s <= 1/2.
inline double spreadPowExactY(double x, double y, double ea, double r) {
    if (!(ea <= 0.5 * x && normalPositive(x) && normalPositive(r) && std::fabs(y) <= kLargest))
        return -1;
    const double s = std::fabs(y - 1) * ea / (x - ea);
    const double w = std::fabs(y) * ea * (r / x) / (1 - s) * kSpreadSlack;
    return s <= 0.5 && normalPositive(w) ? w : -1;
}
/// lib::pow, opaque to the optimizer: a compiler that sees a constant exponent may replace
/// pow(x, 2.0) by x * x, which differs from the library's pow in the last bit for some x.
// clang-format off
#if defined(__clang__)
__attribute__((noinline))
#elif defined(__GNUC__)
__attribute__((noipa))
#endif
inline double powCall(double x, double y) {
    // clang-format on
    return lib::pow(x, y);
}
/// pow: spreadPowExactY where the exponent is exact and it holds; else over the corners of
/// [x ± ea] × [y ± eb] (x clamped at 0): four, or two where an operand is exact (its two corners
/// are then one point: x - 0 and x + 0 differ at most in the sign of a zero, which lib::pow does
/// not see), so an exact exponent costs two calls, not four.
inline double propPow(double x, double y, double ea, double eb, double r) {
    if (ea == 0 && eb == 0) return 0.0;
    if (eb == 0) {  // an exact exponent: the closed form where it holds
        const double w = spreadPowExactY(x, y, ea, r);
        if (w >= 0) return w;
    }
    const double xs[2] = {x - ea, x + ea}, ys[2] = {y - eb, y + eb};
    const int nx = ea == 0 ? 1 : 2, ny = eb == 0 ? 1 : 2;
    double w = 0;
    for (int i = 0; i < nx; ++i)
        for (int k = 0; k < ny; ++k)
            w = std::max(w, std::fabs(powCall(std::max(xs[i], 0.0), ys[k]) - r));
    return std::isnan(w) ? kInf : w;
}
/// min and max (r the result): the operand taken, unless the two are within their errors.
inline double propMinMax(double x, double y, double ea, double eb, double r) {
    const double taken = r == x ? ea : eb;
    return std::fabs(x - y) > ea + eb ? taken : std::max(ea, eb);
}
/// A comparison is unstable where its operands are closer than their errors.
inline bool unstableCompare(double x, double y, double ea, double eb) {
    return std::fabs(x - y) <= ea + eb && (ea + eb) > 0;
}
/// a ? b : c, values x y z, errors eb ec, `ua` whether the condition is unstable: then either
/// value may come out.
inline double propSelect(double x, double y, double z, double eb, double ec, bool ua) {
    const double either = std::max(eb, ec) + std::fabs(y - z);
    const double taken = x != 0 ? eb : ec;
    return ua ? either : taken;
}
inline bool unstableSelect(double x, bool ua, bool ub, bool uc) {
    return ua || (x != 0 ? ub : uc);
}

/// An output lane: with `flip` (the horizon rule's guard unstable) the result may be f or 0;
/// unlit, 0 exactly; NaN becomes +Inf.
inline double laneBound(double value, double e, bool lit, bool flip) {
    const double b = flip ? std::fabs(value) + e : (lit ? e : 0.0);
    return std::isnan(b) ? kInf : b;
}

}  // namespace errb
}  // namespace facet

extern "C" {
/// A compiled analysis of one model over `count` records of `stride` floats for `nt` (1 or 2)
/// error tables at once: value[i * 3 + c] per output lane, and per table t bound[t][i * 3 + c]
/// and unstable[t][i] per record. The values are computed once; a second table's bounds reuse
/// the first's library calls (pow's corners) wherever the operands' bounds agree.
typedef void (*FacetBoundsFn)(std::size_t count, const float* records, unsigned stride,
                              const facet::errb::Table* tables, unsigned nt, double* value,
                              double* const* bound, unsigned char* const* unstable);
struct FacetBoundsEntry {
    const char* name;
    unsigned nodes;  // of the lowering it was emitted from (a check that it is the same)
    FacetBoundsFn fn;
};
}

#endif  // FACET_BOUNDS_H_
