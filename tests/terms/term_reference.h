// term_reference.h — an independent long double implementation of every term of
// shared/TERMS.md, the oracle of tests/terms/term_test.cpp.
//
// Written from TERMS.md's formulas as TERMS.md states them, not from the .facet files:
// where the library computes a term another way (a visibility form, a closed form of the
// complex Fresnel equations) this file takes the other road, so the two check each other:
//   - every G term's visibility is G / (4 NoL NoV) of the G formula (the Smith terms through
//     their Λ), never the closed Vis form, except smith_ggx_correlated_fast, which TERMS.md
//     defines by its Vis (G is then Vis · 4 NoL NoV);
//   - conductor() evaluates the Fresnel amplitude coefficients with std::complex, not the
//     real closed form the library uses;
//   - f82() evaluates schlick_at(1/7) by calling schlick's formula at c = 1/7.
// Inputs are used as given (not renormalized), as TERMS.md's conventions say; the test feeds
// the exact values of the rounded float or double inputs. Terms return their raw value:
// no horizon rule, no guards.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

namespace facet_ref {

using Real = long double;
using Rgb = std::array<Real, 3>;

/// Unit vectors, used as given: normal, toward the light, toward the viewer, tangent.
struct RefGeometry {
    long double n[3], l[3], v[3], t[3];
};

constexpr Real kPi = 3.141592653589793238462643383279502884L;

struct Vec {
    Real x, y, z;
};

inline Vec vec(const long double (&a)[3]) {
    return {a[0], a[1], a[2]};
}
inline Real dot(const Vec& a, const Vec& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec cross(const Vec& a, const Vec& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec add(const Vec& a, const Vec& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec scale(const Vec& a, Real s) {
    return {a.x * s, a.y * s, a.z * s};
}
inline Vec normalize(const Vec& a) {
    return scale(a, 1 / std::sqrt(dot(a, a)));
}

/// The derived vectors and cosines of TERMS.md's conventions, in long double.
struct Frame {
    Vec N, L, V, T, B, H, R;
    Real NoL, NoV, NoH, LoH, VoH, VoR, LoV, LoT, VoT, HoT, HoB;
};

inline Frame frame(const RefGeometry& g) {
    Frame f{};
    f.N = vec(g.n);
    f.L = vec(g.l);
    f.V = vec(g.v);
    f.T = vec(g.t);
    f.B = cross(f.N, f.T);           // B = cross(N, T)
    f.H = normalize(add(f.L, f.V));  // H = normalize(L + V)
    f.NoL = dot(f.N, f.L);
    f.R = add(scale(f.N, 2 * f.NoL), scale(f.L, -1));  // R = 2 NoL N - L
    f.NoV = dot(f.N, f.V);
    f.NoH = dot(f.N, f.H);
    f.LoH = dot(f.L, f.H);
    f.VoH = dot(f.V, f.H);
    f.VoR = dot(f.V, f.R);
    f.LoV = dot(f.L, f.V);
    f.LoT = dot(f.L, f.T);
    f.VoT = dot(f.V, f.T);
    f.HoT = dot(f.H, f.T);
    f.HoB = dot(f.H, f.B);
    return f;
}

inline Real sq(Real x) {
    return x * x;
}
inline Real pw(Real x, Real n) {
    return std::pow(x, n);
}
inline Rgb rgb(Real x) {
    return {x, x, x};
}

// ---------------------------------------------------------------------------------------
// Diffuse (TERMS.md "Diffuse"): f_r per channel.

inline Rgb lambert(const RefGeometry&, const Rgb& albedo) {
    Rgb r{};
    for (int c = 0; c < 3; ++c) r[c] = albedo[c] / kPi;
    return r;
}

inline Rgb lommel_seeliger(const RefGeometry& g, const Rgb& albedo) {
    const Frame f = frame(g);
    Rgb r{};
    for (int c = 0; c < 3; ++c) r[c] = albedo[c] / (4 * kPi * (f.NoL + f.NoV));
    return r;
}

inline Rgb oren_nayar(const RefGeometry& g, const Rgb& albedo, Real sigma) {
    const Frame f = frame(g);
    const Real s2 = sigma * sigma;
    const Real A = 1 - 0.5L * s2 / (s2 + 0.33L);
    const Real B = 0.45L * s2 / (s2 + 0.09L);
    const Real shape = A + B * std::max<Real>(0, f.LoV - f.NoL * f.NoV) / std::max(f.NoL, f.NoV);
    Rgb r{};
    for (int c = 0; c < 3; ++c) r[c] = albedo[c] / kPi * shape;
    return r;
}

// ---------------------------------------------------------------------------------------
// Empirical specular lobes (TERMS.md "Empirical specular lobes").

inline Real phong(const RefGeometry& g, Real n) {
    const Frame f = frame(g);
    return pw(std::max<Real>(0, f.VoR), n) / f.NoL;
}

inline Real phong_normalized(const RefGeometry& g, Real n) {
    const Frame f = frame(g);
    return (n + 1) / (2 * kPi) * pw(std::max<Real>(0, f.VoR), n) / f.NoL;
}

inline Real modified_phong(const RefGeometry& g, Real n) {
    const Frame f = frame(g);
    return (n + 2) / (2 * kPi) * pw(std::max<Real>(0, f.VoR), n);
}

inline Real blinn_phong(const RefGeometry& g, Real n) {
    const Frame f = frame(g);
    return pw(std::max<Real>(0, f.NoH), n);
}

inline Real blinn_phong_normalized(const RefGeometry& g, Real n) {
    const Frame f = frame(g);
    return (n + 2) * (n + 4) / (8 * kPi * (std::pow(2.0L, -n / 2) + n)) *
           pw(std::max<Real>(0, f.NoH), n);
}

inline Real blinn_phong_normalized_approx(const RefGeometry& g, Real n, Real k) {
    const Frame f = frame(g);
    return (n + k) / (8 * kPi) * pw(std::max<Real>(0, f.NoH), n);
}

/// sqrt(1 - LoT^2) sqrt(1 - VoT^2) - LoT VoT is sin(tl) sin(tv) - cos(tl) cos(tv) =
/// -cos(tl + tv) with tl = acos(LoT), tv = acos(VoT); the reference uses the angle form.
inline Real heidrich_seidel(const RefGeometry& g, Real n) {
    const Frame f = frame(g);
    const Real s = -std::cos(std::acos(f.LoT) + std::acos(f.VoT));
    return pw(std::max<Real>(0, s), n);
}

// ---------------------------------------------------------------------------------------
// D — normal distributions (TERMS.md "D").

inline Real blinn_phong_ndf(const RefGeometry& g, Real n) {
    const Frame f = frame(g);
    return (n + 2) / (2 * kPi) * pw(f.NoH, n);
}

inline Real beckmann(const RefGeometry& g, Real alpha) {
    const Frame f = frame(g);
    return std::exp((sq(f.NoH) - 1) / (sq(alpha) * sq(f.NoH))) / (kPi * sq(alpha) * pw(f.NoH, 4));
}

inline Real ggx(const RefGeometry& g, Real alpha) {
    const Frame f = frame(g);
    return sq(alpha) / (kPi * sq(sq(f.NoH) * (sq(alpha) - 1) + 1));
}

inline Real ggx_aniso(const RefGeometry& g, Real alpha_t, Real alpha_b) {
    const Frame f = frame(g);
    return 1 /
           (kPi * alpha_t * alpha_b * sq(sq(f.HoT / alpha_t) + sq(f.HoB / alpha_b) + sq(f.NoH)));
}

// ---------------------------------------------------------------------------------------
// G — masking and shadowing (TERMS.md "G"). X_vis = Vis = G / (4 NoL NoV).

inline Real vis_of(const RefGeometry& g, Real G) {
    const Frame f = frame(g);
    return G / (4 * f.NoL * f.NoV);
}

inline Real implicit(const RefGeometry& g) {
    const Frame f = frame(g);
    return f.NoL * f.NoV;
}
inline Real implicit_vis(const RefGeometry& g) {
    return vis_of(g, implicit(g));
}

inline Real cook_torrance(const RefGeometry& g) {
    const Frame f = frame(g);
    return std::min({Real(1), 2 * f.NoH * f.NoV / f.VoH, 2 * f.NoH * f.NoL / f.VoH});
}

inline Real kelemen(const RefGeometry& g) {
    const Frame f = frame(g);
    return f.NoL * f.NoV / sq(f.VoH);
}
inline Real kelemen_vis(const RefGeometry& g) {
    return vis_of(g, kelemen(g));
}

inline Real neumann(const RefGeometry& g) {
    const Frame f = frame(g);
    return f.NoL * f.NoV / std::max(f.NoL, f.NoV);
}

inline Real schlick_g1(Real x, Real k) {
    return x / (x * (1 - k) + k);
}

inline Real schlick_beckmann(const RefGeometry& g, Real alpha) {
    const Frame f = frame(g);
    const Real k = alpha * std::sqrt(2 / kPi);
    return schlick_g1(f.NoL, k) * schlick_g1(f.NoV, k);
}

inline Real schlick_ggx(const RefGeometry& g, Real alpha) {
    const Frame f = frame(g);
    const Real k = alpha / 2;
    return schlick_g1(f.NoL, k) * schlick_g1(f.NoV, k);
}

/// a = x / (alpha sqrt(1 - x^2)), the argument of the Beckmann Λ.
inline Real beckmann_a(Real x, Real alpha) {
    return x / (alpha * std::sqrt(1 - sq(x)));
}

inline Real lambda_beckmann(Real a) {
    return (std::erf(a) - 1) / 2 + std::exp(-sq(a)) / (2 * a * std::sqrt(kPi));
}

inline Real lambda_beckmann_rational(Real a) {
    if (!(a < 1.6L)) return 0;
    const Real fit = (1 - 1.259L * a + 0.396L * a * a) / (3.535L * a + 2.181L * a * a);
    return std::max<Real>(0, fit);
}

inline Real smith_beckmann(const RefGeometry& g, Real alpha) {
    const Frame f = frame(g);
    return 1 / (1 + lambda_beckmann(beckmann_a(f.NoL, alpha)) +
                lambda_beckmann(beckmann_a(f.NoV, alpha)));
}

inline Real smith_beckmann_rational(const RefGeometry& g, Real alpha) {
    const Frame f = frame(g);
    return 1 / (1 + lambda_beckmann_rational(beckmann_a(f.NoL, alpha)) +
                lambda_beckmann_rational(beckmann_a(f.NoV, alpha)));
}

inline Real smith_ggx(const RefGeometry& g, Real alpha) {
    const Frame f = frame(g);
    const auto g1 = [&](Real x) {
        return 2 * x / (x + std::sqrt(sq(alpha) + (1 - sq(alpha)) * sq(x)));
    };
    return g1(f.NoL) * g1(f.NoV);
}

inline Real lambda_ggx(Real x, Real alpha) {
    return (std::sqrt(1 + sq(alpha) * (1 - sq(x)) / sq(x)) - 1) / 2;
}

inline Real smith_ggx_correlated(const RefGeometry& g, Real alpha) {
    const Frame f = frame(g);
    return 1 / (1 + lambda_ggx(f.NoL, alpha) + lambda_ggx(f.NoV, alpha));
}
inline Real smith_ggx_correlated_vis(const RefGeometry& g, Real alpha) {
    return vis_of(g, smith_ggx_correlated(g, alpha));
}

inline Real smith_ggx_correlated_fast_vis(const RefGeometry& g, Real alpha) {
    const Frame f = frame(g);
    return 0.5L / (f.NoL * (f.NoV * (1 - alpha) + alpha) + f.NoV * (f.NoL * (1 - alpha) + alpha));
}
inline Real smith_ggx_correlated_fast(const RefGeometry& g, Real alpha) {
    const Frame f = frame(g);
    return smith_ggx_correlated_fast_vis(g, alpha) * 4 * f.NoL * f.NoV;
}

// ---------------------------------------------------------------------------------------
// F — Fresnel reflectance (TERMS.md "F"), c = LoH.

inline Real one(const RefGeometry&) {
    return 1;
}

inline Real constant(const RefGeometry&, Real c) {
    return c;
}

/// Schlick's formula at a given cosine (TERMS.md's schlick_at).
inline Real schlick_at(Real f0, Real c) {
    return f0 + (1 - f0) * pw(1 - c, 5);
}

inline Rgb schlick(const RefGeometry& g, const Rgb& f0) {
    const Frame f = frame(g);
    Rgb r{};
    for (int c = 0; c < 3; ++c) r[c] = schlick_at(f0[c], f.LoH);
    return r;
}

inline Rgb schlick_f90(const RefGeometry& g, const Rgb& f0, const Rgb& f90) {
    const Frame f = frame(g);
    Rgb r{};
    for (int c = 0; c < 3; ++c) r[c] = f0[c] + (f90[c] - f0[c]) * pw(1 - f.LoH, 5);
    return r;
}

inline Rgb schlick_sg(const RefGeometry& g, const Rgb& f0) {
    const Frame f = frame(g);
    Rgb r{};
    for (int c = 0; c < 3; ++c)
        r[c] = f0[c] + (1 - f0[c]) * std::pow(2.0L, (-5.55473L * f.LoH - 6.98316L) * f.LoH);
    return r;
}

/// Cook & Torrance's exact unpolarized dielectric Fresnel at cosine c.
inline Real dielectric_at(Real ior, Real c) {
    const Real g2 = sq(ior) - 1 + sq(c);
    if (g2 < 0) return 1;
    const Real g = std::sqrt(g2);
    return 0.5L * sq((g - c) / (g + c)) * (1 + sq((c * (g + c) - 1) / (c * (g - c) + 1)));
}

inline Real dielectric(const RefGeometry& g, Real ior) {
    return dielectric_at(ior, frame(g).LoH);
}

/// Exact unpolarized Fresnel reflectance from air onto a medium of complex index
/// eta = n + i k, from the amplitude coefficients (Born & Wolf):
///   w = eta cos(theta_t) = sqrt(eta^2 - sin^2(theta_i))   (principal root: Re w >= 0, and
///       Im w >= 0 for n k >= 0, the attenuated transmitted wave),
///   r_s = (c - w) / (c + w),  r_p = (eta^2 c - w) / (eta^2 c + w),
///   F = (|r_s|^2 + |r_p|^2) / 2.
inline Real conductor_at(Real n, Real k, Real c) {
    using C = std::complex<Real>;
    const C eta(n, k);
    const C eta2 = eta * eta;
    const C w = std::sqrt(eta2 - C(1 - sq(c), 0));
    const C rs = (C(c, 0) - w) / (C(c, 0) + w);
    const C rp = (eta2 * c - w) / (eta2 * c + w);
    return (std::norm(rs) + std::norm(rp)) / 2;
}

inline Rgb conductor(const RefGeometry& g, const Rgb& n, const Rgb& k) {
    const Frame f = frame(g);
    Rgb r{};
    for (int c = 0; c < 3; ++c) r[c] = conductor_at(n[c], k[c], f.LoH);
    return r;
}

/// Hoffman's F82 model: schlick(f0) - a c (1 - c)^6 with F(1/7) = f82, clamped to [0, 1].
inline Real f82_at(Real f0, Real f82v, Real c) {
    const Real c_peak = 1.0L / 7;
    const Real a = (schlick_at(f0, c_peak) - f82v) / (c_peak * pw(1 - c_peak, 6));
    return std::clamp<Real>(schlick_at(f0, c) - a * c * pw(1 - c, 6), 0, 1);
}

inline Rgb f82(const RefGeometry& g, const Rgb& f0, const Rgb& f82v) {
    const Frame f = frame(g);
    Rgb r{};
    for (int c = 0; c < 3; ++c) r[c] = f82_at(f0[c], f82v[c], f.LoH);
    return r;
}

/// f0 from an index of refraction: ((ior - 1) / (ior + 1))^2.
inline Real f0_from_ior(Real ior) {
    return sq((ior - 1) / (ior + 1));
}

}  // namespace facet_ref
