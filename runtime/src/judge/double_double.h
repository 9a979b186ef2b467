// Double-double numbers for the exact reference's fast path (exact.h): a value is the unevaluated
// sum hi + lo of two doubles with |lo| <= ulp(hi) / 2, about 106 significant bits. The
// algorithms are the classical error-free transformations: TwoSum (Knuth, TAOCP vol. 2,
// 4.2.2), Dekker's splitting and TwoProduct (Dekker 1971, "A floating-point technique for
// extending the available precision", Numer. Math. 18), and the double-double add, multiply,
// divide and square root of Hida, Li and Bailey's QD library ("Algorithms for quad-double
// precision floating point arithmetic", ARITH 15, 2001; the "IEEE" add, which keeps its error
// bound when the operands cancel). No fused multiply-add: the file is compiled with
// -ffp-contract=off, and TwoProduct splits instead. Non-finite results are returned with lo = 0
// (the error terms of an infinite or NaN sum are NaN). exp and log are QD's (below); exact.cpp
// builds exp2, log2 and pow on them and evaluates erf in MPFR on the exact value hi + lo.
#pragma once

#include <cmath>
#include <limits>

namespace facet::rt::dd {

class Dd {
  public:
    Dd() = default;
    Dd(double d) : hi_(d) {}  // NOLINT: implicit, as a double converts to it exactly
    static Dd raw(double hi, double lo) {
        Dd r;
        r.hi_ = hi, r.lo_ = lo;
        return r;
    }
    double hi() const { return hi_; }
    double lo() const { return lo_; }
    /// hi + lo rounded to double: hi itself (|lo| <= ulp(hi) / 2), but for a tie.
    double toDouble() const { return hi_ + lo_; }
    bool isNan() const { return hi_ != hi_; }

    friend Dd operator-(const Dd& a) { return raw(-a.hi_, -a.lo_); }
    friend Dd operator+(const Dd& a, const Dd& b) {
        double e = 0;
        const double s = twoSum(a.hi_, b.hi_, &e);
        if (!std::isfinite(s)) return s;
        double f = 0;
        const double t = twoSum(a.lo_, b.lo_, &f);
        e += t;
        double h = quickTwoSum(s, e, &e);
        e += f;
        h = quickTwoSum(h, e, &e);
        return raw(h, e);
    }
    friend Dd operator-(const Dd& a, const Dd& b) { return a + (-b); }
    friend Dd operator*(const Dd& a, const Dd& b) {
        double e = 0;
        const double p = twoProd(a.hi_, b.hi_, &e);
        if (!std::isfinite(p) || !std::isfinite(e)) return p;  // e: the split overflowed
        e += a.hi_ * b.lo_ + a.lo_ * b.hi_;
        const double h = quickTwoSum(p, e, &e);
        return raw(h, e);
    }
    friend Dd operator/(const Dd& a, const Dd& b) {
        const double q1 = a.hi_ / b.hi_;
        if (!std::isfinite(q1) || q1 == 0) return q1;
        Dd r = a - b * q1;
        const double q2 = r.hi_ / b.hi_;
        r = r - b * q2;
        const double q3 = r.hi_ / b.hi_;
        double e = 0;
        const double h = quickTwoSum(q1, q2, &e);
        return raw(h, e) + q3;
    }
    friend Dd sqrt(const Dd& a) {
        if (!(a.hi_ > 0) || !std::isfinite(a.hi_)) return std::sqrt(a.hi_);
        // One Newton step from the double root x: x + (a - x²) / (2x).
        const double x = std::sqrt(a.hi_);
        double e = 0;
        const double xx = twoProd(x, x, &e);
        const Dd d = a - raw(xx, e);
        const double c = d.hi_ / (2 * x);
        double lo = 0;
        const double h = quickTwoSum(x, c, &lo);
        return raw(h, lo);
    }
    friend Dd fabs(const Dd& a) { return a.hi_ < 0 || (a.hi_ == 0 && a.lo_ < 0) ? -a : a; }
    /// a · 2^e, exact (both halves scaled) while the result's halves stay normal.
    friend Dd ldexp(const Dd& a, int e) { return raw(std::ldexp(a.hi_, e), std::ldexp(a.lo_, e)); }

    // IEEE comparisons (false when either is NaN, except !=), on the pair in order.
    friend bool operator<(const Dd& a, const Dd& b) {
        return a.hi_ < b.hi_ || (a.hi_ == b.hi_ && a.lo_ < b.lo_);
    }
    friend bool operator<=(const Dd& a, const Dd& b) {
        return a.hi_ < b.hi_ || (a.hi_ == b.hi_ && a.lo_ <= b.lo_);
    }
    friend bool operator>(const Dd& a, const Dd& b) { return b < a; }
    friend bool operator>=(const Dd& a, const Dd& b) { return b <= a; }
    friend bool operator==(const Dd& a, const Dd& b) { return a.hi_ == b.hi_ && a.lo_ == b.lo_; }
    friend bool operator!=(const Dd& a, const Dd& b) { return !(a == b); }

  private:
    /// s = fl(a + b) and *e the exact a + b - s.
    static double twoSum(double a, double b, double* e) {
        const double s = a + b;
        const double bb = s - a;
        *e = (a - (s - bb)) + (b - bb);
        return s;
    }
    /// The same where |a| >= |b| (or a = 0).
    static double quickTwoSum(double a, double b, double* e) {
        const double s = a + b;
        *e = b - (s - a);
        return s;
    }
    /// Dekker's split of a into two halves of 26 bits (|a| < 2^995).
    static void split(double a, double* hi, double* lo) {
        const double t = 134217729.0 * a;  // 2^27 + 1
        *hi = t - (t - a);
        *lo = a - *hi;
    }
    /// p = fl(a · b) and *e the exact a · b - p.
    static double twoProd(double a, double b, double* e) {
        const double p = a * b;
        double ah = 0, al = 0, bh = 0, bl = 0;
        split(a, &ah, &al);
        split(b, &bh, &bl);
        *e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
        return p;
    }

    double hi_ = 0, lo_ = 0;
};

/// ln 2 as a pair (its first 106 bits).
inline const Dd kLn2 = Dd::raw(6.931471805599452862e-01, 2.319046813846299558e-17);

/// e^a, as QD computes it: a = m ln 2 + r, |r| <= ln 2 / 2; s = e^(r / 2^10) − 1 by its Taylor
/// series (|r / 2^10| < 3.4e-4: eleven terms reach 1e-40); then s ← 2s + s² ten times gives
/// e^r − 1 without the cancellation of squaring e^(r / 2^10) itself; e^a = (1 + s) 2^m. Relative
/// error about 1e-31 (Exact.DoubleDoubleAgreesWithMpfrOnEveryStandardModel checks it against
/// MPFR on the models with exp and pow).
inline Dd expDd(const Dd& a) {
    if (a.isNan()) return a;
    if (a.hi() > 709.78) return std::numeric_limits<double>::infinity();
    if (a.hi() < -745.2) return 0.0;
    const double m = std::floor(a.hi() / kLn2.hi() + 0.5);
    const Dd r = ldexp(a - kLn2 * m, -10);
    Dd term = r, s = r;
    for (int n = 2; n <= 11; ++n) {
        term = term * r / static_cast<double>(n);
        s = s + term;
    }
    for (int k = 0; k < 10; ++k) s = s * 2.0 + s * s;
    return ldexp(s + 1.0, static_cast<int>(m));
}
/// ln a by one Newton step from the double logarithm x0: x0 + a e^(−x0) − 1 (the step doubles
/// the 53 correct bits). ln 0 = −Inf, ln of a negative number or NaN is NaN, ln +Inf = +Inf.
inline Dd logDd(const Dd& a) {
    if (!(a.hi() > 0) || std::isinf(a.hi())) return std::log(a.hi());
    const double x0 = std::log(a.hi());
    return Dd(x0) + (a * expDd(-x0) - 1.0);
}

}  // namespace facet::rt::dd
