// model_test.cpp — every standard model (templates/terms/models.facet, `facet list`), the
// generated float and double C++ (facet_stdlib.h, facet_stdlib_double.h) against formulas
// written here in long double from shared/TERMS.md, term by term as the model's doc comment
// composes them, at a few geometries and parameter sets: L = V = N, the mirror direction,
// off-plane, retro-reflection, grazing, below the horizon; metallic 0, 1 and between; rgb
// parameters with three distinct channels, so that a swapped or merged channel shows.
//
// Two kinds of expected values, both independent of the generator:
//   1. Closed forms at L = V = N (every cosine 1, H = N, R = V, LoT = VoT = 0 for T ⟂ N),
//      each derived in a comment beside it. At that point the float inputs are exact, and so
//      are the cosines (dot((0,0,1), (0,0,1)) = 1 exactly).
//   2. The model's full formula (section 2 below), written from TERMS.md and models.facet's
//      composition, evaluated in long double on the inputs rounded to the variant's
//      precision (so that only the variant's arithmetic is measured, as in term_test.cpp).
//      This reference never uses a visibility form: microfacet() is F G D / (4 NoL NoV)
//      with G from TERMS.md's G column (the library emits F Vis D).
//
// Tolerance, per channel: |got - ref| <= rel |ref| + 64 u, u the variant's unit roundoff
// (2^-24 float, 2^-53 double), with
//     rel = u (256 + 32 n + 64 / min(NoL, NoV) + 64 / alpha^2)
// derived as follows. A model is ~50-100 roundings of u each on values of the result's
// magnitude: 256 u covers them with a factor 2-4. A pow(x, n) lobe multiplies its base's
// relative error (~8 u: a normalize and a dot product) by n: 32 n. A cosine near the horizon
// carries an absolute error of ~3 u (a dot product of unit vectors), relative 3 u / cos, and
// every 1 / NoL (phong, the microfacet quotient, Lambda of Smith) amplifies that: 64 / cos.
// Beckmann and GGX divide 1 - NoH^2 (absolute error ~4 u) by alpha^2: 64 / alpha^2 (the
// parameters below keep alpha >= 0.09, so this term is ~8000 u at most, 5e-4 relative in
// float: still ~20 times below the ~1% a model constant changed in its second digit moves).
// The 64 u absolute floor covers results near 0 (a lobe's tail). In double this is 3e-14 to
// 1e-12 relative.
//
// Planted to see this fail (each failed its model's test, then reverted): standard's f0
// 0.04 -> 0.4, standard without its (1 - metallic) diffuse weight, cook_torrance_beckmann with
// alpha = roughness, the fudge factor 0.2 -> 0.25, approx4's k 4 -> 5, lambert_diffuse with
// its albedo's r and g swapped, moon's 4 PI -> 2 PI, the Oren-Nayar constant 0.33 -> 0.34.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "facet_stdlib.h"         // facet::f32::model_*
#include "facet_stdlib_double.h"  // facet::f64::model_*

namespace {

using Real = long double;
using Rgb = std::array<Real, 3>;
constexpr Real kPi = 3.141592653589793238462643383279502884L;

// ---- 1. Geometry, in long double ----------------------------------------------------------

struct V3 {
    Real x, y, z;
};
Real dot(V3 a, V3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
V3 unit(V3 a) {
    const Real s = 1 / std::sqrt(dot(a, a));
    return {a.x * s, a.y * s, a.z * s};
}

/// A point: N = z, T = x, L and V from polar angle and azimuth in degrees.
struct Point {
    const char* name;
    Real theta_l, phi_l, theta_v, phi_v;
};
V3 direction(Real theta_deg, Real phi_deg) {
    const Real t = theta_deg * kPi / 180, p = phi_deg * kPi / 180;
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

/// The vectors as the variant receives them: each component rounded to S.
template <class S>
V3 rounded(V3 a) {
    return {Real(S(a.x)), Real(S(a.y)), Real(S(a.z))};
}

/// TERMS.md's conventions, computed from the (rounded) vectors.
struct Frame {
    Real NoL, NoV, NoH, LoH, VoH, VoR, LoV, LoT, VoT;
};
Frame frameOf(V3 n, V3 l, V3 v, V3 t) {
    Frame f{};
    const V3 h = unit({l.x + v.x, l.y + v.y, l.z + v.z});  // H = normalize(L + V)
    f.NoL = dot(n, l);
    f.NoV = dot(n, v);
    f.NoH = dot(n, h);
    f.LoH = dot(l, h);
    f.VoH = dot(v, h);
    const V3 r{2 * f.NoL * n.x - l.x, 2 * f.NoL * n.y - l.y, 2 * f.NoL * n.z - l.z};  // R
    f.VoR = dot(v, r);
    f.LoV = dot(l, v);
    f.LoT = dot(l, t);
    f.VoT = dot(v, t);
    return f;
}

// ---- 2. The models' formulas, from TERMS.md -----------------------------------------------
// Each term as TERMS.md's table states it; a model as models.facet composes its terms. The
// horizon rule (TERMS.md, Conventions) is applied by `modelValue`.

Real lambert(Real albedo) {  // albedo / PI
    return albedo / kPi;
}
Real phongLobe(const Frame& f, Real n) {  // max(0, VoR)^n / NoL
    return std::pow(std::max<Real>(0, f.VoR), n) / f.NoL;
}
Real blinnPhongLobe(const Frame& f, Real n) {  // max(0, NoH)^n
    return std::pow(std::max<Real>(0, f.NoH), n);
}
Real blinnPhongExactFactor(Real n) {  // (n + 2)(n + 4) / (8 PI (2^(-n/2) + n))
    return (n + 2) * (n + 4) / (8 * kPi * (std::pow(2.0L, -n / 2) + n));
}
Real heidrichSeidelLobe(const Frame& f, Real n) {
    // max(0, sqrt(1 - LoT^2) sqrt(1 - VoT^2) - LoT VoT)^n
    return std::pow(std::max<Real>(0, std::sqrt(1 - f.LoT * f.LoT) * std::sqrt(1 - f.VoT * f.VoT) -
                                          f.LoT * f.VoT),
                    n);
}
Real schlick(const Frame& f, Real f0) {  // f0 + (1 - f0)(1 - LoH)^5
    return f0 + (1 - f0) * std::pow(1 - f.LoH, 5);
}
Real beckmannD(const Frame& f, Real a) {  // exp((NoH^2 - 1) / (a^2 NoH^2)) / (PI a^2 NoH^4)
    const Real c2 = f.NoH * f.NoH;
    return std::exp((c2 - 1) / (a * a * c2)) / (kPi * a * a * c2 * c2);
}
Real ggxD(const Frame& f, Real a) {  // a^2 / (PI (NoH^2 (a^2 - 1) + 1)^2)
    const Real d = f.NoH * f.NoH * (a * a - 1) + 1;
    return a * a / (kPi * d * d);
}
Real cookTorranceG(const Frame& f) {  // min(1, 2 NoH NoV / VoH, 2 NoH NoL / VoH)
    return std::min<Real>(1, std::min(2 * f.NoH * f.NoV / f.VoH, 2 * f.NoH * f.NoL / f.VoH));
}
Real smithGgxCorrelatedG(const Frame& f, Real a) {
    // 1 / (1 + Lambda(NoL) + Lambda(NoV)), Lambda(x) = (sqrt(1 + a^2 (1 - x^2) / x^2) - 1) / 2
    const auto lambda = [&](Real x) {
        return (std::sqrt(1 + a * a * (1 - x * x) / (x * x)) - 1) / 2;
    };
    return 1 / (1 + lambda(f.NoL) + lambda(f.NoV));
}
Real microfacet(const Frame& f, Real d, Real g, Real fr) {  // F G D / (4 NoL NoV)
    return fr * g * d / (4 * f.NoL * f.NoV);
}
Real orenNayar(const Frame& f, Real albedo, Real sigma) {
    const Real s2 = sigma * sigma;
    const Real A = 1 - 0.5L * s2 / (s2 + 0.33L), B = 0.45L * s2 / (s2 + 0.09L);
    return albedo / kPi *
           (A + B * std::max<Real>(0, f.LoV - f.NoL * f.NoV) / std::max(f.NoL, f.NoV));
}

/// A parameter value: a float uses [0]; an rgb its three channels.
using Param = std::array<Real, 3>;
using Params = std::vector<Param>;
using RefFn = std::function<Rgb(const Frame&, const Params&, int channel)>;

// ---- 3. The comparison --------------------------------------------------------------------

using F32Fn = std::function<glm::vec3(const facet::Geometry&, const Params&)>;
using F64Fn = std::function<glm::dvec3(const facet::GeometryD&, const Params&)>;

struct ModelCase {
    const char* name;
    RefFn ref;  // the formula, channel by channel (returns the value in [channel])
    F32Fn f32;
    F64Fn f64;
    int n_param = -1;          // index of the pow exponent parameter, or -1
    int roughness_param = -1;  // index of the roughness parameter (alpha = roughness^2), or -1
    std::vector<Params> param_sets;
};

const Point kPoints[] = {
    {"L = V = N", 0, 0, 0, 0},         {"mirror", 30, 0, 30, 180},
    {"near mirror", 30, 0, 45, 180},   {"off-plane", 60, 0, 20, 90},
    {"generic", 50, 40, 35, 250},      {"retro", 40, 10, 40, 10},
    {"grazing light", 88, 0, 10, 180}, {"grazing both", 85, 30, 87, 200},
    {"light below", 100, 0, 30, 180},  {"view below", 30, 0, 95, 180},
};

template <class S>
Params roundedParams(const Params& p) {
    Params r = p;
    for (auto& x : r)
        for (auto& c : x) c = Real(S(c));
    return r;
}

template <class S, class G, class Vec, class Fn>
void compareAt(const ModelCase& m, const Point& pt, const Params& raw, const Fn& fn, Real* worst) {
    const Real u = std::numeric_limits<S>::epsilon() / 2;
    const V3 n{0, 0, 1}, t{1, 0, 0};
    const V3 l = rounded<S>(direction(pt.theta_l, pt.phi_l));
    const V3 v = rounded<S>(direction(pt.theta_v, pt.phi_v));
    const Params p = roundedParams<S>(raw);
    const Frame f = frameOf(n, l, v, t);
    G g{};
    g.N = Vec(S(n.x), S(n.y), S(n.z));
    g.L = Vec(S(l.x), S(l.y), S(l.z));
    g.V = Vec(S(v.x), S(v.y), S(v.z));
    g.T = Vec(S(t.x), S(t.y), S(t.z));
    const Vec got = fn(g, p);
    const bool above = f.NoL > 0 && f.NoV > 0;  // the horizon rule
    Real rel = 256;
    if (m.n_param >= 0) rel += 32 * p[m.n_param][0];
    if (above) rel += 64 / std::min(f.NoL, f.NoV);
    if (m.roughness_param >= 0) {
        const Real r = p[m.roughness_param][0];
        rel += 64 / (r * r * r * r);
    }
    for (int c = 0; c < 3; ++c) {
        const Real want = above ? m.ref(f, p, c)[c] : 0;
        const Real x = static_cast<Real>(got[c]);
        ASSERT_TRUE(std::isfinite(static_cast<double>(want))) << m.name << " " << pt.name;
        if (!above) {
            EXPECT_EQ(x, 0) << m.name << " at " << pt.name << ": the horizon rule";
            continue;
        }
        const Real tol = rel * u * std::fabs(want) + 64 * u;
        const Real err = std::fabs(x - want);
        *worst = std::max(*worst, err / tol);
        std::ostringstream params;
        for (const Param& q : p)
            params << " (" << double(q[0]) << ", " << double(q[1]) << ", " << double(q[2]) << ")";
        EXPECT_LE(err, tol) << m.name << (sizeof(S) == 4 ? " f32" : " f64") << " at " << pt.name
                            << " channel " << c << ": got " << double(x) << ", formula "
                            << double(want) << ", |error| " << double(err) << " > " << double(tol)
                            << "; params" << params.str();
    }
}

void checkModel(const ModelCase& m) {
    Real worst32 = 0, worst64 = 0;
    for (const Params& ps : m.param_sets)
        for (const Point& pt : kPoints) {
            compareAt<float, facet::Geometry, glm::vec3>(m, pt, ps, m.f32, &worst32);
            compareAt<double, facet::GeometryD, glm::dvec3>(m, pt, ps, m.f64, &worst64);
        }
    ::testing::Test::RecordProperty("f32_worst_error_over_tolerance",
                                    std::to_string(double(worst32)));
    ::testing::Test::RecordProperty("f64_worst_error_over_tolerance",
                                    std::to_string(double(worst64)));
}

/// At L = V = N: the closed form `want` (per channel), float and double, within 64 u
/// relative (a closed form is a handful of operations on exact cosines).
/// The closed form gets the parameters' rounding to the variant's precision as `fl`.
using Rnd = Real (*)(Real);
using ClosedForm = std::function<Real(int channel, Rnd fl)>;
Real roundFloat(Real x) {
    return Real(float(x));
}
Real roundDouble(Real x) {
    return Real(double(x));
}
void checkClosedForm(const char* name, const ClosedForm& form, const glm::vec3& got32,
                     const glm::dvec3& got64) {
    for (int c = 0; c < 3; ++c) {
        const Rgb want{form(c, roundFloat), form(c, roundDouble), 0};
        const Real t32 = 64 * 0x1p-24L * std::fabs(want[0]);
        const Real t64 = 64 * 0x1p-53L * std::fabs(want[1]);
        EXPECT_LE(std::fabs(Real(got32[c]) - want[0]), t32)
            << name << " f32 channel " << c << ": got " << got32[c] << ", closed form "
            << double(want[0]);
        EXPECT_LE(std::fabs(Real(got64[c]) - want[1]), t64)
            << name << " f64 channel " << c << ": got " << got64[c] << ", closed form "
            << double(want[1]);
    }
}

facet::Geometry normal32() {
    return {glm::vec3(0, 0, 1), glm::vec3(0, 0, 1), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0)};
}
facet::GeometryD normal64() {
    return {glm::dvec3(0, 0, 1), glm::dvec3(0, 0, 1), glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0)};
}
/// A parameter value rounded to float (the grazing closed forms below).
Real fl(Real x) {
    return Real(float(x));
}

template <class V>
V vec(const Param& p) {
    using S = typename V::value_type;
    return V(S(p[0]), S(p[1]), S(p[2]));
}
Param rgbp(Real r, Real g, Real b) {
    return {r, g, b};
}
Param fp(Real x) {
    return {x, x, x};
}

// Parameter sets: rgb channels distinct; exponents small and large; the ends of ranges.
const Param kAlbedo = rgbp(0.9L, 0.5L, 0.1L);
const Param kKs = rgbp(0.3L, 0.6L, 0.95L);

}  // namespace

// ---- The models ---------------------------------------------------------------------------
// Each TEST: the closed form at L = V = N, then the formula at every point of kPoints.

// The lambda arguments: f frame, p params, c channel; `d` is lambert of p[0].
#define LOBE_MODEL_TEST(model, LOBE, FACTOR)                                                   \
    TEST(Model, model) {                                                                       \
        ModelCase m;                                                                           \
        m.name = #model;                                                                       \
        m.ref = [](const Frame& f, const Params& p, int c) {                                   \
            Rgb r{};                                                                           \
            const Real n = p[2][0];                                                            \
            (void)n;                                                                           \
            r[c] = lambert(p[0][c]) + p[1][c] * (FACTOR) * (LOBE);                             \
            return r;                                                                          \
        };                                                                                     \
        m.f32 = [](const facet::Geometry& g, const Params& p) {                                \
            return facet::f32::model_##model(g, vec<glm::vec3>(p[0]), vec<glm::vec3>(p[1]),    \
                                             float(p[2][0]));                                  \
        };                                                                                     \
        m.f64 = [](const facet::GeometryD& g, const Params& p) {                               \
            return facet::f64::model_##model(g, vec<glm::dvec3>(p[0]), vec<glm::dvec3>(p[1]),  \
                                             double(p[2][0]));                                 \
        };                                                                                     \
        m.n_param = 2;                                                                         \
        m.param_sets = {{kAlbedo, kKs, fp(1)},                                                 \
                        {kAlbedo, kKs, fp(7.5L)},                                              \
                        {kAlbedo, kKs, fp(32)},                                                \
                        {rgbp(0, 1, 0.25L), rgbp(1, 0, 0.5L), fp(20)}};                        \
        checkModel(m);                                                                         \
        /* Closed form at L = V = N: NoL = 1, VoR = 1, NoH = 1, LoT = VoT = 0; lobe = 1. */    \
        {                                                                                      \
            const Real n = 20;                                                                 \
            (void)n;                                                                           \
            const ClosedForm want =                                                            \
                ([&](int c, Rnd fl) { return fl(kAlbedo[c]) / kPi + fl(kKs[c]) * (FACTOR); }); \
            checkClosedForm(#model, want,                                                      \
                            facet::f32::model_##model(normal32(), vec<glm::vec3>(kAlbedo),     \
                                                      vec<glm::vec3>(kKs), 20.0f),             \
                            facet::f64::model_##model(normal64(), vec<glm::dvec3>(kAlbedo),    \
                                                      vec<glm::dvec3>(kKs), 20.0));            \
        }                                                                                      \
    }

LOBE_MODEL_TEST(lambert_phong, phongLobe(f, n), 1)
LOBE_MODEL_TEST(lambert_blinn_phong, blinnPhongLobe(f, n), 1)
LOBE_MODEL_TEST(lambert_phong_normalized, phongLobe(f, n), (n + 1) / (2 * kPi))
LOBE_MODEL_TEST(lambert_blinn_phong_normalized, blinnPhongLobe(f, n), blinnPhongExactFactor(n))
LOBE_MODEL_TEST(lambert_blinn_phong_normalized_approx2, blinnPhongLobe(f, n), (n + 2) / (8 * kPi))
LOBE_MODEL_TEST(lambert_blinn_phong_normalized_approx4, blinnPhongLobe(f, n), (n + 4) / (8 * kPi))
LOBE_MODEL_TEST(lambert_blinn_phong_normalized_approx8, blinnPhongLobe(f, n), (n + 8) / (8 * kPi))
LOBE_MODEL_TEST(heidrich_seidel_aniso, heidrichSeidelLobe(f, n), 1)

TEST(Model, lambert_diffuse) {
    ModelCase m;
    m.name = "lambert_diffuse";
    m.ref = [](const Frame&, const Params& p, int c) {
        Rgb r{};
        r[c] = lambert(p[0][c]);
        return r;
    };
    m.f32 = [](const facet::Geometry& g, const Params& p) {
        return facet::f32::model_lambert_diffuse(g, vec<glm::vec3>(p[0]));
    };
    m.f64 = [](const facet::GeometryD& g, const Params& p) {
        return facet::f64::model_lambert_diffuse(g, vec<glm::dvec3>(p[0]));
    };
    m.param_sets = {{kAlbedo}, {rgbp(0, 1, 0.25L)}};
    checkModel(m);
    // Closed form (any geometry above the horizon): albedo / PI.
    checkClosedForm("lambert_diffuse", ([](int c, Rnd fl) { return fl(kAlbedo[c]) / kPi; }),
                    facet::f32::model_lambert_diffuse(normal32(), vec<glm::vec3>(kAlbedo)),
                    facet::f64::model_lambert_diffuse(normal64(), vec<glm::dvec3>(kAlbedo)));
}

TEST(Model, cook_torrance_beckmann) {
    ModelCase m;
    m.name = "cook_torrance_beckmann";
    m.ref = [](const Frame& f, const Params& p, int c) {
        const Real a = p[2][0] * p[2][0];  // alpha = roughness^2
        Rgb r{};
        r[c] = lambert(p[0][c]) +
               microfacet(f, beckmannD(f, a), cookTorranceG(f), schlick(f, p[1][c]));
        return r;
    };
    m.f32 = [](const facet::Geometry& g, const Params& p) {
        return facet::f32::model_cook_torrance_beckmann(g, vec<glm::vec3>(p[0]),
                                                        vec<glm::vec3>(p[1]), float(p[2][0]));
    };
    m.f64 = [](const facet::GeometryD& g, const Params& p) {
        return facet::f64::model_cook_torrance_beckmann(g, vec<glm::dvec3>(p[0]),
                                                        vec<glm::dvec3>(p[1]), double(p[2][0]));
    };
    m.roughness_param = 2;
    m.param_sets = {{kAlbedo, rgbp(0.04L, 0.5L, 0.9L), fp(0.5L)},
                    {kAlbedo, rgbp(0.9L, 0.6L, 0.3L), fp(0.3L)},
                    {rgbp(0, 1, 0.5L), rgbp(1, 0, 0.2L), fp(1)}};
    checkModel(m);
    // At L = V = N: D = exp(0) / (PI a^2) (NoH = 1), G = min(1, 2, 2) = 1, F = f0 (LoH = 1),
    // so f_r = albedo / PI + f0 / (4 PI a^2), a = roughness^2 = 0.25.
    const Param f0 = rgbp(0.04L, 0.5L, 0.9L);
    const Real a = 0.25L;
    checkClosedForm("cook_torrance_beckmann", ([&](int c, Rnd fl) {
                        return fl(kAlbedo[c]) / kPi + fl(f0[c]) / (4 * kPi * a * a);
                    }),
                    facet::f32::model_cook_torrance_beckmann(normal32(), vec<glm::vec3>(kAlbedo),
                                                             vec<glm::vec3>(f0), 0.5f),
                    facet::f64::model_cook_torrance_beckmann(normal64(), vec<glm::dvec3>(kAlbedo),
                                                             vec<glm::dvec3>(f0), 0.5));
}

TEST(Model, blinn_phong_fudge) {
    ModelCase m;
    m.name = "blinn_phong_fudge";
    m.ref = [](const Frame& f, const Params& p, int c) {
        const Real n = p[1][0];
        Rgb r{};
        // lambert(albedo) + blinn_phong_normalized(n) * constant(0.2)
        r[c] = lambert(p[0][c]) + blinnPhongExactFactor(n) * blinnPhongLobe(f, n) * 0.2L;
        return r;
    };
    m.f32 = [](const facet::Geometry& g, const Params& p) {
        return facet::f32::model_blinn_phong_fudge(g, vec<glm::vec3>(p[0]), float(p[1][0]));
    };
    m.f64 = [](const facet::GeometryD& g, const Params& p) {
        return facet::f64::model_blinn_phong_fudge(g, vec<glm::dvec3>(p[0]), double(p[1][0]));
    };
    m.n_param = 1;
    m.param_sets = {{kAlbedo, fp(1)}, {kAlbedo, fp(32)}, {rgbp(0, 1, 0.5L), fp(100)}};
    checkModel(m);
    // At L = V = N: albedo / PI + 0.2 (n + 2)(n + 4) / (8 PI (2^(-n/2) + n)); n = 2:
    // 0.2 * 4 * 6 / (8 PI * 2.5) = 0.24 / PI.
    checkClosedForm("blinn_phong_fudge",
                    ([](int c, Rnd fl) { return fl(kAlbedo[c]) / kPi + 0.24L / kPi; }),
                    facet::f32::model_blinn_phong_fudge(normal32(), vec<glm::vec3>(kAlbedo), 2.0f),
                    facet::f64::model_blinn_phong_fudge(normal64(), vec<glm::dvec3>(kAlbedo), 2.0));
}

TEST(Model, blinn_phong_schlick) {
    ModelCase m;
    m.name = "blinn_phong_schlick";
    m.ref = [](const Frame& f, const Params& p, int c) {
        const Real n = p[2][0];
        Rgb r{};
        r[c] = lambert(p[0][c]) +
               blinnPhongExactFactor(n) * blinnPhongLobe(f, n) * schlick(f, p[1][c]);
        return r;
    };
    m.f32 = [](const facet::Geometry& g, const Params& p) {
        return facet::f32::model_blinn_phong_schlick(g, vec<glm::vec3>(p[0]), vec<glm::vec3>(p[1]),
                                                     float(p[2][0]));
    };
    m.f64 = [](const facet::GeometryD& g, const Params& p) {
        return facet::f64::model_blinn_phong_schlick(g, vec<glm::dvec3>(p[0]),
                                                     vec<glm::dvec3>(p[1]), double(p[2][0]));
    };
    m.n_param = 2;
    m.param_sets = {{kAlbedo, rgbp(0.04L, 0.5L, 0.9L), fp(32)},
                    {rgbp(0, 1, 0.5L), rgbp(1, 0, 0.2L), fp(4)}};
    checkModel(m);
    // At L = V = N: F = f0 (LoH = 1); n = 2: factor 4 * 6 / (8 PI * 2.5) = 1.2 / PI.
    const Param f0 = rgbp(0.04L, 0.5L, 0.9L);
    checkClosedForm("blinn_phong_schlick",
                    ([&](int c, Rnd fl) { return fl(kAlbedo[c]) / kPi + 1.2L / kPi * fl(f0[c]); }),
                    facet::f32::model_blinn_phong_schlick(normal32(), vec<glm::vec3>(kAlbedo),
                                                          vec<glm::vec3>(f0), 2.0f),
                    facet::f64::model_blinn_phong_schlick(normal64(), vec<glm::dvec3>(kAlbedo),
                                                          vec<glm::dvec3>(f0), 2.0));
}

TEST(Model, standard) {
    ModelCase m;
    m.name = "standard";
    m.ref = [](const Frame& f, const Params& p, int c) {
        const Real base = p[0][c], metallic = p[1][0], a = p[2][0] * p[2][0];
        // f0 = mix(0.04, base_color, metallic): 0.04 for a dielectric, base_color for a metal
        // (Karis 2013, "Real Shading in Unreal Engine 4"; models.facet's doc comment).
        const Real f0 = 0.04L * (1 - metallic) + base * metallic;
        Rgb r{};
        r[c] = lambert(base) * (1 - metallic) +
               microfacet(f, ggxD(f, a), smithGgxCorrelatedG(f, a), schlick(f, f0));
        return r;
    };
    m.f32 = [](const facet::Geometry& g, const Params& p) {
        return facet::f32::model_standard(g, vec<glm::vec3>(p[0]), float(p[1][0]), float(p[2][0]));
    };
    m.f64 = [](const facet::GeometryD& g, const Params& p) {
        return facet::f64::model_standard(g, vec<glm::dvec3>(p[0]), double(p[1][0]),
                                          double(p[2][0]));
    };
    m.roughness_param = 2;
    m.param_sets = {{kAlbedo, fp(0), fp(0.5L)},
                    {kAlbedo, fp(1), fp(0.5L)},
                    {kAlbedo, fp(0.5L), fp(0.3L)},
                    {rgbp(0, 1, 0.5L), fp(0), fp(1)},
                    {rgbp(1, 0.02L, 0.5L), fp(1), fp(0.8L)}};
    checkModel(m);
    // At L = V = N: NoH = 1 gives D = a^2 / (PI a^4) = 1 / (PI a^2); Lambda(1) = 0, G = 1,
    // microfacet = F / (4 PI a^2); F = f0 (LoH = 1). roughness 0.5: a = 0.25, 4 PI a^2 = PI / 4.
    //   metallic 0: base / PI + 0.04 / (PI / 4) = (base + 0.16) / PI;
    //   metallic 1: base / (PI / 4) = 4 base / PI;
    //   metallic 0.5: base / (2 PI) + (0.02 + base / 2) * 4 / PI = (2.5 base + 0.08) / PI.
    const ClosedForm m0 = ([](int c, Rnd fl) { return (fl(kAlbedo[c]) + 0.16L) / kPi; });
    const ClosedForm m1 = ([](int c, Rnd fl) { return 4 * fl(kAlbedo[c]) / kPi; });
    const ClosedForm mh = ([](int c, Rnd fl) { return (2.5L * fl(kAlbedo[c]) + 0.08L) / kPi; });
    checkClosedForm("standard metallic 0", m0,
                    facet::f32::model_standard(normal32(), vec<glm::vec3>(kAlbedo), 0.0f, 0.5f),
                    facet::f64::model_standard(normal64(), vec<glm::dvec3>(kAlbedo), 0.0, 0.5));
    checkClosedForm("standard metallic 1", m1,
                    facet::f32::model_standard(normal32(), vec<glm::vec3>(kAlbedo), 1.0f, 0.5f),
                    facet::f64::model_standard(normal64(), vec<glm::dvec3>(kAlbedo), 1.0, 0.5));
    checkClosedForm("standard metallic 0.5", mh,
                    facet::f32::model_standard(normal32(), vec<glm::vec3>(kAlbedo), 0.5f, 0.5f),
                    facet::f64::model_standard(normal64(), vec<glm::dvec3>(kAlbedo), 0.5, 0.5));
    // Grazing, closed form: with L = V, H = L, so NoH = NoL = NoV = c and LoH = 1 (F = f0).
    // roughness 1 (a = 1): D = 1 / PI for every NoH, Lambda(c) = (1 / c - 1) / 2, so
    // G = 1 / (1 + (1 / c - 1)) = c, microfacet = f0 c / (PI 4 c^2) = f0 / (4 PI c).
    // metallic 1, c = cos(80 deg) rounded: f_r = base / (4 PI c).
    const glm::dvec3 l64(std::sin(80 * kPi / 180), 0, std::cos(80 * kPi / 180));
    const glm::vec3 l32(l64);
    const facet::Geometry g32{glm::vec3(0, 0, 1), l32, l32, glm::vec3(1, 0, 0)};
    const facet::GeometryD g64{glm::dvec3(0, 0, 1), l64, l64, glm::dvec3(1, 0, 0)};
    const glm::vec3 s32 = facet::f32::model_standard(g32, vec<glm::vec3>(kAlbedo), 1.0f, 1.0f);
    const glm::dvec3 s64 = facet::f64::model_standard(g64, vec<glm::dvec3>(kAlbedo), 1.0, 1.0);
    for (int c = 0; c < 3; ++c) {
        // NoL of the float vector is l32.z exactly (N = z); H = L up to rounding.
        const Real want32 = fl(kAlbedo[c]) / (4 * kPi * Real(l32.z));
        const Real want64 = Real(double(kAlbedo[c])) / (4 * kPi * Real(l64.z));
        // Tolerance as in checkModel at a = 1, cos = 0.17: (256 + 64 / 0.17 + 64) u.
        EXPECT_NEAR(double(s32[c]), double(want32), double(700 * 0x1p-24L * want32)) << c;
        EXPECT_NEAR(s64[c], double(want64), double(700 * 0x1p-53L * want64)) << c;
    }
}

TEST(Model, oren_nayar_diffuse) {
    ModelCase m;
    m.name = "oren_nayar_diffuse";
    m.ref = [](const Frame& f, const Params& p, int c) {
        Rgb r{};
        r[c] = orenNayar(f, p[0][c], p[1][0]);
        return r;
    };
    m.f32 = [](const facet::Geometry& g, const Params& p) {
        return facet::f32::model_oren_nayar_diffuse(g, vec<glm::vec3>(p[0]), float(p[1][0]));
    };
    m.f64 = [](const facet::GeometryD& g, const Params& p) {
        return facet::f64::model_oren_nayar_diffuse(g, vec<glm::dvec3>(p[0]), double(p[1][0]));
    };
    m.param_sets = {{kAlbedo, fp(0)}, {kAlbedo, fp(0.35L)}, {rgbp(0, 1, 0.5L), fp(1.5L)}};
    checkModel(m);
    // At L = V = N: LoV - NoL NoV = 0, so f_r = A albedo / PI, A = 1 - 0.5 s^2 / (s^2 + 0.33).
    // sigma = 0.5: s^2 = 0.25, A = 1 - 0.125 / 0.58.
    const Real A = 1 - 0.125L / 0.58L;
    checkClosedForm(
        "oren_nayar_diffuse", ([&](int c, Rnd fl) { return A * fl(kAlbedo[c]) / kPi; }),
        facet::f32::model_oren_nayar_diffuse(normal32(), vec<glm::vec3>(kAlbedo), 0.5f),
        facet::f64::model_oren_nayar_diffuse(normal64(), vec<glm::dvec3>(kAlbedo), 0.5));
    // In the plane, L and V on opposite sides at 60 degrees: LoV = cos 120 = -1/2 and
    // NoL NoV = 1/4, so max(0, LoV - NoL NoV) = 0 and f_r = A albedo / PI again. On the same
    // side (V = L): LoV - NoL NoV = 1 - 1/4 = 3/4, / max = 3/2: f_r = (A + 1.5 B) albedo / PI,
    // B = 0.45 s^2 / (s^2 + 0.09) = 0.1125 / 0.34.
    const Real B = 0.1125L / 0.34L;
    const glm::dvec3 l64(std::sin(kPi / 3), 0, 0.5);
    const facet::GeometryD same{glm::dvec3(0, 0, 1), l64, l64, glm::dvec3(1, 0, 0)};
    const glm::dvec3 got =
        facet::f64::model_oren_nayar_diffuse(same, vec<glm::dvec3>(kAlbedo), 0.5);
    for (int c = 0; c < 3; ++c) {
        const Real want = (A + 1.5L * B) * Real(double(kAlbedo[c])) / kPi;
        EXPECT_NEAR(got[c], double(want), double(1e-13L * want)) << c;
    }
}

TEST(Model, moon) {
    ModelCase m;
    m.name = "moon";
    m.ref = [](const Frame& f, const Params& p, int c) {
        Rgb r{};
        r[c] =
            p[0][c] / (4 * kPi * (f.NoL + f.NoV));  // lommel_seeliger: albedo / (4 PI (NoL + NoV))
        return r;
    };
    m.f32 = [](const facet::Geometry& g, const Params& p) {
        return facet::f32::model_moon(g, vec<glm::vec3>(p[0]));
    };
    m.f64 = [](const facet::GeometryD& g, const Params& p) {
        return facet::f64::model_moon(g, vec<glm::dvec3>(p[0]));
    };
    m.param_sets = {{kAlbedo}, {rgbp(0.12L, 0, 1)}};
    checkModel(m);
    // At L = V = N: albedo / (8 PI).
    checkClosedForm("moon", ([](int c, Rnd fl) { return fl(kAlbedo[c]) / (8 * kPi); }),
                    facet::f32::model_moon(normal32(), vec<glm::vec3>(kAlbedo)),
                    facet::f64::model_moon(normal64(), vec<glm::dvec3>(kAlbedo)));
}
