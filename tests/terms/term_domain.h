// term_domain.h — deterministic sample sets inside each term's domain, for term_test.cpp.
//
// No std::random distributions (their output differs between standard libraries): the
// numbers come from SplitMix64, an explicit integer mix, mapped to [0, 1) with 53 bits.
// The same seed gives the same points on every platform and compiler.
//
// Geometry: a random orthonormal frame (N on the whole sphere, T perpendicular to N at a
// random angle, B = cross(N, T)), then L and V built in that frame, in long double. Five
// direction modes take turns, so that each term is met where it is large, not only in its
// tails:
//   uniform   NoL, NoV uniform in (cos_min, cos_max], azimuths uniform;
//   specular  H near N (theta_h = (PI/2) u^3, a quarter of the points within 0.02 rad), V
//             uniform, L = reflect(-V, H): the peak of the D terms and of the lobes;
//   retro     L within a small angle of V (LoV -> 1);
//   grazing   NoL or NoV in (cos_min, cos_min + 0.08];
//   tangent   L nearly along +T or -T (|LoT| up to tangent_cos_max), for the T terms.
// Every point satisfies cos_min < NoL, NoV <= cos_max and |LoT|, |VoT| <= tangent_cos_max;
// a candidate that does not is drawn again.
//
// Parameters: each scalar (each channel of an rgb) uniform or log-uniform in [lo, hi], and
// with probability 1/16 each exactly lo or hi, so that the ends (f0 = 0, k = 0, ior = 1)
// are sampled too.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "term_reference.h"

namespace facet_domain {

using facet_ref::Real;
using facet_ref::RefGeometry;

/// SplitMix64 (Steele, Lea & Flood 2014): a counter through an integer finalizer.
class Rng {
  public:
    explicit Rng(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next_u64() {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1): the top 53 bits, exact in long double.
    Real uniform() { return static_cast<Real>(next_u64() >> 11) * 0x1p-53L; }
    Real uniform(Real lo, Real hi) { return lo + (hi - lo) * uniform(); }

  private:
    std::uint64_t state_;
};

/// FNV-1a of a name, to give each term its own seed.
inline std::uint64_t seed_of(const char* name) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const char* p = name; *p != '\0'; ++p) {
        h ^= static_cast<unsigned char>(*p);
        h *= 0x100000001b3ull;
    }
    return h;
}

enum class Spread { linear, log };

/// One parameter of a term: a float (one scalar) or an rgb (three, drawn independently).
struct ParamRange {
    bool rgb = false;
    Real lo = 0, hi = 1;
    Spread spread = Spread::linear;
};

inline ParamRange float_in(Real lo, Real hi, Spread s = Spread::linear) {
    return {false, lo, hi, s};
}
inline ParamRange rgb_in(Real lo, Real hi, Spread s = Spread::linear) {
    return {true, lo, hi, s};
}

/// The region of directions and parameters a term is tested in.
struct Domain {
    std::vector<ParamRange> params;
    Real cos_min = 0.02L;      // NoL, NoV > cos_min
    Real cos_max = 1;          // NoL, NoV <= cos_max
    Real tangent_cos_max = 1;  // |LoT|, |VoT| <= tangent_cos_max
    std::size_t count = 2048;  // points (at least 1000 per term)
};

constexpr int kMaxParams = 4;
using ParamValue = std::array<Real, 3>;  // a float parameter uses [0] (and is broadcast)

struct Sample {
    RefGeometry g;
    std::array<ParamValue, kMaxParams> p;
};

namespace detail {

struct V3 {
    Real x, y, z;
};
inline V3 operator+(V3 a, V3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator*(Real s, V3 a) {
    return {s * a.x, s * a.y, s * a.z};
}
inline Real dot(V3 a, V3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3 cross(V3 a, V3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3 unit(V3 a) {
    return (1 / std::sqrt(dot(a, a))) * a;
}

constexpr Real kPi = facet_ref::kPi;

/// A direction at polar angle acos(cos_theta) from n, azimuth phi measured from t.
inline V3 from_frame(V3 n, V3 t, V3 b, Real cos_theta, Real phi) {
    const Real s = std::sqrt(std::max<Real>(0, 1 - cos_theta * cos_theta));
    return unit(s * std::cos(phi) * t + s * std::sin(phi) * b + cos_theta * n);
}

inline Real draw_param(Rng& rng, const ParamRange& r) {
    const Real pick = rng.uniform();
    if (pick < 1.0L / 16) return r.lo;
    if (pick < 2.0L / 16) return r.hi;
    const Real u = rng.uniform();
    if (r.spread == Spread::log && r.lo > 0) return r.lo * std::pow(r.hi / r.lo, u);
    return r.lo + (r.hi - r.lo) * u;
}

inline void store(long double (&dst)[3], V3 v) {
    dst[0] = v.x;
    dst[1] = v.y;
    dst[2] = v.z;
}

}  // namespace detail

/// The deterministic sample set of a domain; seed it with seed_of(term name).
inline std::vector<Sample> generate(const Domain& d, std::uint64_t seed) {
    using namespace detail;
    Rng rng(seed);
    std::vector<Sample> out;
    out.reserve(d.count);
    const Real lo = d.cos_min, hi = d.cos_max;
    const auto cos_in_range = [&](Real c) { return c > lo && c <= hi; };
    while (out.size() < d.count) {
        const std::size_t mode = out.size() % 5;
        // The frame: N uniform on the sphere, T perpendicular to N at a random angle.
        const Real z = rng.uniform(-1, 1), phi_n = rng.uniform(0, 2 * kPi);
        const Real rho = std::sqrt(std::max<Real>(0, 1 - z * z));
        const V3 n = unit({rho * std::cos(phi_n), rho * std::sin(phi_n), z});
        const V3 helper = std::fabs(n.x) < 0.6L ? V3{1, 0, 0} : V3{0, 1, 0};
        const V3 e1 = unit(cross(helper, n));
        const V3 e2 = cross(n, e1);
        const Real psi = rng.uniform(0, 2 * kPi);
        const V3 t = unit(std::cos(psi) * e1 + std::sin(psi) * e2);
        const V3 b = cross(n, t);

        V3 l{}, v{};
        switch (mode) {
            case 0: {  // uniform
                l = from_frame(n, t, b, rng.uniform(lo, hi), rng.uniform(0, 2 * kPi));
                v = from_frame(n, t, b, rng.uniform(lo, hi), rng.uniform(0, 2 * kPi));
                break;
            }
            case 1: {  // specular: H near N, L the mirror image of V about H
                const Real u = rng.uniform();
                const V3 h =
                    from_frame(n, t, b, std::cos(kPi / 2 * u * u * u), rng.uniform(0, 2 * kPi));
                v = from_frame(n, t, b, rng.uniform(lo, hi), rng.uniform(0, 2 * kPi));
                l = (2 * dot(v, h)) * h + (-1 * v);
                l = unit(l);
                break;
            }
            case 2: {  // retro: L within 0.3 u^2 rad of V
                v = from_frame(n, t, b, rng.uniform(lo, hi), rng.uniform(0, 2 * kPi));
                const V3 side = unit(
                    cross(v, from_frame(n, t, b, rng.uniform(-1, 1), rng.uniform(0, 2 * kPi))));
                const Real u = rng.uniform();
                const Real ang = 0.3L * u * u;
                l = unit(std::cos(ang) * v + std::sin(ang) * side);
                break;
            }
            case 3: {  // grazing: one of the two directions near the horizon
                const Real graze = rng.uniform(lo, std::min(hi, lo + 0.08L));
                const Real other = rng.uniform(lo, hi);
                const bool light_grazes = rng.uniform() < 0.5L;
                l = from_frame(n, t, b, light_grazes ? graze : other, rng.uniform(0, 2 * kPi));
                v = from_frame(n, t, b, light_grazes ? other : graze, rng.uniform(0, 2 * kPi));
                break;
            }
            default: {  // tangent: L nearly along +T or -T, V uniform
                const Real sign = rng.uniform() < 0.5L ? -1 : 1;
                const Real lot = sign * rng.uniform(0.9L, std::min<Real>(1, d.tangent_cos_max));
                const Real rest = std::sqrt(std::max<Real>(0, 1 - lot * lot));
                const Real ang = rng.uniform(0, kPi);  // the rest shared by N (upper half) and B
                l = unit(lot * t + rest * std::cos(ang) * b + rest * std::sin(ang) * n);
                v = from_frame(n, t, b, rng.uniform(lo, hi), rng.uniform(0, 2 * kPi));
                break;
            }
        }
        if (!cos_in_range(dot(n, l)) || !cos_in_range(dot(n, v))) continue;
        if (std::fabs(dot(l, t)) > d.tangent_cos_max || std::fabs(dot(v, t)) > d.tangent_cos_max)
            continue;

        Sample s{};
        store(s.g.n, n);
        store(s.g.l, l);
        store(s.g.v, v);
        store(s.g.t, t);
        for (std::size_t i = 0; i < d.params.size() && i < static_cast<std::size_t>(kMaxParams);
             ++i) {
            const ParamRange& r = d.params[i];
            if (r.rgb) {
                for (int c = 0; c < 3; ++c) s.p[i][c] = draw_param(rng, r);
            } else {
                s.p[i][0] = s.p[i][1] = s.p[i][2] = draw_param(rng, r);
            }
        }
        out.push_back(s);
    }
    return out;
}

}  // namespace facet_domain
