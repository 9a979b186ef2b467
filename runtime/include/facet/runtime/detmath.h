// Deterministic arithmetic for the sample generator: a SplitMix64 generator, and sin, cos, log2
// and exp2 from IEEE double +, -, *, / only (libm's are not the same on every machine). Needs
// -ffp-contract=off (no fused multiply-add) to give the same bits everywhere.
#pragma once

#include <cmath>
#include <cstdint>

namespace facet::rt::detail {

inline uint64_t mix64(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// SplitMix64 (Steele, Lea and Flood 2014).
class Rng {
  public:
    explicit Rng(uint64_t seed) : state_(seed) {}
    Rng(uint64_t seed, uint64_t stream, uint64_t index)
        : state_(mix64(seed ^ mix64(stream * 0xD1B54A32D192ED03ull ^ mix64(index + 1)))) {}
    uint64_t next() {
        state_ += 0x9E3779B97F4A7C15ull;
        return mix64(state_);
    }
    // As n calls of next() whose results are not used.
    void skip(uint64_t n) { state_ += n * 0x9E3779B97F4A7C15ull; }
    // Uniform in (0, 1): an odd multiple of 2^-54, exact.
    double open01() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1p-53; }
    // Uniform in [0, n) (n > 0); the modulo bias is below 2^-32 for n < 2^32.
    uint64_t below(uint64_t n) { return next() % n; }

  private:
    uint64_t state_;
};

inline constexpr double kPi = 3.141592653589793238462643383279502884;
inline constexpr double kLn2 = 0.693147180559945309417232121458176568;

// The reduction and polynomials of sinCos2Pi: q the nearest quarter turn to u (a small
// integer), *sx and *cx the sine and cosine of what is left, in [-pi/4, pi/4], to about 1 ulp.
inline double sinCosQuarterTurns(double u, double* sx, double* cx) {
    const double t = u * 4;  // quarter turns
    const double q = std::floor(t + 0.5);
    const double x = (t - q) * (kPi / 2);  // [-pi/4, pi/4]
    const double x2 = x * x;
    // Taylor series; the first omitted terms are below 1e-17 on [-pi/4, pi/4].
    double sp = 1.0 / 1307674368000;  // 1/15!
    sp = 1.0 / 6227020800 - x2 * sp;  // 1/13!
    sp = 1.0 / 39916800 - x2 * sp;
    sp = 1.0 / 362880 - x2 * sp;
    sp = 1.0 / 5040 - x2 * sp;
    sp = 1.0 / 120 - x2 * sp;
    sp = 1.0 / 6 - x2 * sp;
    *sx = x - x * x2 * sp;
    double cp = 1.0 / 20922789888000;  // 1/16!
    cp = 1.0 / 87178291200 - x2 * cp;  // 1/14!
    cp = 1.0 / 479001600 - x2 * cp;
    cp = 1.0 / 3628800 - x2 * cp;
    cp = 1.0 / 40320 - x2 * cp;
    cp = 1.0 / 720 - x2 * cp;
    cp = 1.0 / 24 - x2 * cp;
    cp = 0.5 - x2 * cp;
    *cx = 1 - x2 * cp;
    return q;
}

// sin and cos of 2 pi u, to about 1 ulp.
inline void sinCos2Pi(double u, double* s, double* c) {
    double sx = 0, cx = 0;
    const double q = sinCosQuarterTurns(u, &sx, &cx);
    const int quadrant = static_cast<int>(static_cast<int64_t>(q) & 3);
    switch (quadrant) {
        case 0:
            *s = sx, *c = cx;
            break;
        case 1:
            *s = cx, *c = -sx;
            break;
        case 2:
            *s = -sx, *c = -cx;
            break;
        default:
            *s = -cx, *c = sx;
            break;
    }
}

// log2 of a positive finite x, to a few ulp.
inline double log2Det(double x) {
    int e = 0;
    double m = std::frexp(x, &e);  // exact: m in [0.5, 1)
    if (m < 0.70710678118654752) m *= 2, e -= 1;
    const double z = (m - 1) / (m + 1);  // |z| < 0.172
    const double z2 = z * z;
    double p = 1.0 / 23;  // ln m = 2 atanh z = 2 (z + z^3/3 + ...)
    for (int k = 21; k >= 1; k -= 2) p = 1.0 / k + z2 * p;
    return e + 2 * z * p / kLn2;
}

// 2^y for finite y of moderate size, to a few ulp.
inline double exp2Det(double y) {
    const double n = std::floor(y + 0.5);
    const double x = (y - n) * kLn2;  // |x| <= ln2 / 2
    double p = 1;
    for (int k = 18; k >= 1; --k) p = 1 + x * p / k;
    return std::ldexp(p, static_cast<int>(n));
}

/// A double vector for building sample directions (not the generated code's types).
struct V3 {
    double x = 0, y = 0, z = 0;
};
inline V3 operator+(V3 a, V3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator*(double s, V3 a) {
    return {s * a.x, s * a.y, s * a.z};
}
inline V3 neg(V3 a) {
    return {-a.x, -a.y, -a.z};
}
inline double dot(V3 a, V3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3 cross(V3 a, V3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3 normalize(V3 a) {
    const double len = std::sqrt(dot(a, a));
    return {a.x / len, a.y / len, a.z / len};
}

}  // namespace facet::rt::detail
