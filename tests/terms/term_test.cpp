// term_test.cpp — every standard-library term, generated float and double C++ against the
// independent long double reference of term_reference.h, on the deterministic sample sets of
// term_domain.h. One TEST per term (and one per visibility form).
//
// How a sample is compared. The sample's vectors and parameters are first rounded to the
// variant's precision; the reference is evaluated on exactly those rounded values (converted
// back to long double), so that the comparison measures the variant's arithmetic only and
// not the rounding of its inputs. Per output channel the error must satisfy
//
//     |got - ref| <= rel * |ref|  +  K_sens * sens  +  floor * scale  (+ term extra)
//
// rel    the rounding of the last few operations, relative to the result.
//        float:  256 ulp = 256 * 2^-24 ~= 1.5e-5 ("a few hundred ULP"): a term is a chain of
//        a few dozen roundings (u = 2^-24 each) on values of the result's magnitude, so
//        32..64 u is the expected worst case; 256 u leaves a factor 4 and still catches any
//        wrong formula, whose error is O(1).
//        double: 1e-10. Double's u is 1.1e-16; the worst first-order amplification in these
//        domains (pow with n = 1000, a GGX or Beckmann peak at alpha = 0.02 with its
//        1 - NoH^2 cancellation, ~1e4) gives ~1e-12, and 1e-10 leaves a factor 100.
// sens   the conditioning of the term at the sample: the sum over every scalar input x_j
//        (the 12 vector components and each parameter channel) of
//        max |ref(x +- d_j) - ref(x)|, with d_j = u for a unit-vector component (a float
//        dot product of unit vectors is good to a few u absolute) and d_j = u |x_j| for a
//        parameter. This is the first-order effect of rounding each input once, computed
//        in long double (64-bit significand: finite differences of size u_float or
//        u_double resolve). The variant rounds its derived cosines, H and R several
//        times (H = normalize(L + V) takes ~8 roundings before NoH), so K_sens = 32.
//        This is what makes one tolerance work from pow(x, 1000) to the Beckmann tail: an
//        exponent n multiplies a cosine's relative error by n, and 1 - NoH^2 near the peak
//        of a narrow lobe by 1 / alpha^2, and the finite differences see exactly that.
// floor  an absolute floor near zero (a relative test alone is exact at zero, and a
//        difference of near-equal O(1) values, e.g. conductor() at n ~ 1, k ~ 0 where F ~ 0,
//        leaves an O(u) absolute error): float 64 u ~= 3.8e-6, double 1e-12, times the
//        term's natural magnitude `scale` (1 for G and F, which are in [0, 1]; 1 for the
//        rest too: the lobes' and D's large values are covered by rel, their tails being
//        tiny in absolute terms).
// extra  pow(x, n) terms (the lobes, blinn_phong_ndf): 8 u n |ref|, the base's own last
//        roundings amplified n times, which no input perturbation sees where the base has a
//        zero gradient (the ridge of heidrich_seidel), see kPowRoundings.
//        smith_beckmann in float: the f32 erf is Abramowitz-Stegun 7.1.26 (error <= 1.5e-7
//        absolute, not a rounding error, so no finite difference sees it), see kErfF32.
//
// Any NaN or Inf in the variant is a failure; so is one in the reference (a domain bug).
//
// Domain restrictions (besides NoL, NoV in (0.02, 1] for every term):
//   smith_beckmann, smith_beckmann_rational: NoL, NoV <= 0.999. a = x / (alpha sqrt(1 - x^2))
//     is infinite at x = 1, and a float cosine of unit-to-rounding vectors may exceed 1,
//     where sqrt(1 - x^2) is NaN (guards come in a later issue). Nothing is lost:
//     at x = 0.999, a >= 22 and both Λ are below 1e-200.
//   heidrich_seidel: |LoT|, |VoT| <= 0.999, for the same sqrt(1 - x^2) at |x| -> 1 (the
//     strand parallel to L or V).
//   conductor: k >= 0.5 wherever n < 1 (two TESTs), where the closed form's
//     sqrt((a^2 + b^2 + t0) / 2) cancels; see the conductor TESTs.
//   The quotients phong / NoL, lommel_seeliger / (NoL + NoV), oren_nayar / max(NoL, NoV),
//   microfacet-style / VoH: the 0.02 bound keeps them finite and no worse conditioned than
//   1 / 0.02 = 50, which `sens` measures.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "facet_stdlib.h"  // facet::Geometry, facet::f32
#if __has_include("facet_stdlib_double.h")
#include "facet_stdlib_double.h"  // facet::GeometryD, facet::f64 (emitted as a header of its own)
#endif
#include "term_domain.h"
#include "term_reference.h"

namespace {

using facet_domain::Domain;
using facet_domain::float_in;
using facet_domain::ParamValue;
using facet_domain::rgb_in;
using facet_domain::Sample;
using facet_domain::Spread;
using facet_ref::Real;
using facet_ref::RefGeometry;
using facet_ref::Rgb;

/// A term's value: 1 channel (float terms) or 3 (rgb terms).
struct Value {
    int channels = 1;
    std::array<Real, 3> v{};
};

inline Value value_of(Real x) {
    return Value{1, {x, 0, 0}};
}
inline Value value_of(float x) {
    return value_of(static_cast<Real>(x));
}
inline Value value_of(double x) {
    return value_of(static_cast<Real>(x));
}
inline Value value_of(const Rgb& x) {
    return Value{3, x};
}
inline Value value_of(const glm::vec3& x) {
    return Value{3, {Real(x.x), Real(x.y), Real(x.z)}};
}
inline Value value_of(const glm::dvec3& x) {
    return Value{3, {Real(x.x), Real(x.y), Real(x.z)}};
}

using Params = std::array<ParamValue, facet_domain::kMaxParams>;
using RefFn = std::function<Value(const RefGeometry&, const Params&)>;
using F32Fn = std::function<Value(const facet::Geometry&, const Params&)>;
using F64Fn = std::function<Value(const facet::GeometryD&, const Params&)>;

// Parameter conversions used inside the per-term lambdas: p[i] is parameter i.
inline Rgb rgb(const ParamValue& p) {
    return {p[0], p[1], p[2]};
}
template <class V>
V vec(const ParamValue& p) {
    using S = typename V::value_type;
    return V(static_cast<S>(p[0]), static_cast<S>(p[1]), static_cast<S>(p[2]));
}

constexpr Real kU32 = 0x1p-24L;  // float unit roundoff
constexpr Real kU64 = 0x1p-53L;  // double unit roundoff

/// Abramowitz & Stegun 7.1.26, the f32 erf, has |error| <= 1.5e-7 on [0, inf). Its float
/// evaluation adds Horner rounding on t = 1 / (1 + p a) and five coefficients whose
/// absolute sum is 4.48: <= 10 roundings * 4.48 * u ~= 45 u ~= 2.7e-6 in the worst case
/// (a -> 0), so the bound used is 1.5e-7 + 48 u ~= 3.0e-6. In G = 1 / (1 + Λl + Λv),
/// Λ = (erf(a) - 1) / 2 + ... carries half the erf error and dG/dΛ = -G^2, so the two Λ
/// add |ΔG| <= 2 * (kErfF32 / 2) * G^2 = kErfF32 * G^2.
constexpr Real kErfF32 = 1.5e-7L + 48 * kU32;

struct Precision {
    const char* name;
    Real u;       // unit roundoff, the size of the finite-difference steps
    Real rel;     // relative part of the bound
    Real floor;   // absolute floor (times the term's scale)
    Real k_sens;  // multiple of the first-order input-rounding sensitivity
};
constexpr Precision kF32{"f32", kU32, 256 * kU32, 64 * kU32, 32};
constexpr Precision kF64{"f64", kU64, 1e-10L, 1e-12L, 32};

/// What one term's test needs beside its three implementations.
struct TermCheck {
    Domain domain;
    Real scale = 1;
    bool erf_f32 = false;  // add the f32 erf approximation's error (smith_beckmann)
    int exponent = -1;     // index of the exponent parameter n of a pow(x, n) term, or -1
};

/// A pow(x, n) term turns a relative error e of its base x into n e. Part of x's error is
/// its own last roundings, which depend on no input and so are invisible to `sens`: at the
/// ridge of heidrich_seidel (VoT = -LoT) the base sqrt(1 - LoT^2) sqrt(1 - VoT^2) - LoT VoT
/// has a zero gradient in LoT and VoT, yet its ~4 roundings leave ~4 u. Allowed:
/// kPowRoundings u n |ref|, i.e. 8 roundings of the base, amplified n times.
constexpr Real kPowRoundings = 8;

inline TermCheck check_in(Domain d) {
    return TermCheck{std::move(d)};
}
/// A pow(x, n) term whose exponent n is parameter `index`.
inline TermCheck power_check(Domain d, int index = 0) {
    TermCheck c = check_in(std::move(d));
    c.exponent = index;
    return c;
}

// The domains. NoL, NoV in (0.02, 1]; parameters as term_domain.h draws them.
inline Domain geometry_only() {
    return Domain{};
}
inline Domain with(std::vector<facet_domain::ParamRange> p) {
    Domain d;
    d.params = std::move(p);
    return d;
}
inline facet_domain::ParamRange exponent() {
    return float_in(1, 1000, Spread::log);
}
inline facet_domain::ParamRange alpha() {
    return float_in(0.02L, 1, Spread::log);
}
inline facet_domain::ParamRange unit_rgb() {
    return rgb_in(0, 1);
}

template <class S>
Real round_to(Real x) {
    return static_cast<Real>(static_cast<S>(x));
}

template <class S>
Sample rounded(const Sample& s) {
    Sample r = s;
    for (int i = 0; i < 3; ++i) {
        r.g.n[i] = round_to<S>(s.g.n[i]);
        r.g.l[i] = round_to<S>(s.g.l[i]);
        r.g.v[i] = round_to<S>(s.g.v[i]);
        r.g.t[i] = round_to<S>(s.g.t[i]);
    }
    for (auto& p : r.p)
        for (auto& c : p) c = round_to<S>(c);
    return r;
}

template <class G, class V>
G to_geometry(const RefGeometry& r) {
    using S = typename V::value_type;
    const auto v3 = [](const long double(&a)[3]) {
        return V(static_cast<S>(a[0]), static_cast<S>(a[1]), static_cast<S>(a[2]));
    };
    G g{};
    g.N = v3(r.n);
    g.L = v3(r.l);
    g.V = v3(r.v);
    g.T = v3(r.t);
    return g;
}

/// First-order input-rounding sensitivity per channel (see the header comment).
Value sensitivity(const RefFn& ref, const Sample& s, std::size_t n_params, Real u,
                  const Value& at) {
    Value sens{at.channels, {0, 0, 0}};
    const auto accumulate = [&](const Sample& a, const Sample& b) {
        const Value fa = ref(a.g, a.p), fb = ref(b.g, b.p);
        for (int c = 0; c < at.channels; ++c) {
            const Real da = std::fabs(fa.v[c] - at.v[c]), db = std::fabs(fb.v[c] - at.v[c]);
            const Real d = std::max(da, db);
            if (std::isfinite(d)) sens.v[c] += d;
        }
    };
    for (int w = 0; w < 4; ++w) {
        for (int i = 0; i < 3; ++i) {
            Sample up = s, down = s;
            long double* pu = w == 0 ? up.g.n : w == 1 ? up.g.l : w == 2 ? up.g.v : up.g.t;
            long double* pd = w == 0 ? down.g.n : w == 1 ? down.g.l : w == 2 ? down.g.v : down.g.t;
            pu[i] += u;
            pd[i] -= u;
            accumulate(up, down);
        }
    }
    for (std::size_t k = 0; k < n_params; ++k) {
        for (int c = 0; c < 3; ++c) {
            const Real x = s.p[k][c];
            if (x == 0) continue;
            Sample up = s, down = s;
            up.p[k][c] = x * (1 + u);
            down.p[k][c] = x * (1 - u);
            accumulate(up, down);
        }
    }
    return sens;
}

std::string describe(const Sample& s, std::size_t n_params) {
    std::ostringstream os;
    os.precision(9);
    const auto v = [&](const char* name, const long double(&a)[3]) {
        os << name << "=(" << static_cast<double>(a[0]) << ", " << static_cast<double>(a[1]) << ", "
           << static_cast<double>(a[2]) << ") ";
    };
    v("N", s.g.n);
    v("L", s.g.l);
    v("V", s.g.v);
    v("T", s.g.t);
    const facet_ref::Frame f = facet_ref::frame(s.g);
    os << "NoL=" << static_cast<double>(f.NoL) << " NoV=" << static_cast<double>(f.NoV)
       << " NoH=" << static_cast<double>(f.NoH) << " LoH=" << static_cast<double>(f.LoH);
    for (std::size_t k = 0; k < n_params; ++k)
        os << " p" << k << "=(" << static_cast<double>(s.p[k][0]) << ", "
           << static_cast<double>(s.p[k][1]) << ", " << static_cast<double>(s.p[k][2]) << ")";
    return os.str();
}

/// Compare one variant against the reference over the term's sample set.
template <class Fn, class G, class V, class S>
void compare(const char* term, const TermCheck& check, const Precision& prec, const RefFn& ref,
             const Fn& fn) {
    const std::vector<Sample> samples =
        facet_domain::generate(check.domain, facet_domain::seed_of(term));
    ASSERT_GE(samples.size(), 1000u);
    const std::size_t n_params = check.domain.params.size();
    std::size_t failures = 0;
    Real worst_ratio = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample s = rounded<S>(samples[i]);
        const Value want = ref(s.g, s.p);
        const Value got = fn(to_geometry<G, V>(s.g), s.p);
        ASSERT_EQ(want.channels, got.channels)
            << term << ": reference and generated disagree on the type";
        const Value sens = sensitivity(ref, s, n_params, prec.u, want);
        for (int c = 0; c < want.channels; ++c) {
            const Real r = want.v[c], x = got.v[c];
            if (!std::isfinite(r)) {
                ADD_FAILURE() << term << " " << prec.name
                              << ": reference not finite (domain bug) at sample " << i << ": "
                              << describe(s, n_params);
                return;
            }
            Real tol = prec.rel * std::fabs(r) + prec.k_sens * sens.v[c] + prec.floor * check.scale;
            if (check.erf_f32 && prec.u == kU32) tol += kErfF32 * r * r;
            if (check.exponent >= 0)
                tol += kPowRoundings * prec.u * s.p[check.exponent][0] * std::fabs(r);
            const Real err = std::fabs(x - r);
            const bool ok = std::isfinite(x) && err <= tol;
            if (std::isfinite(x)) worst_ratio = std::max(worst_ratio, err / tol);
            if (!ok && ++failures <= 5) {
                ADD_FAILURE() << term << " " << prec.name << " sample " << i << " channel " << c
                              << ": got " << static_cast<double>(x) << ", reference "
                              << static_cast<double>(r) << ", |error| " << static_cast<double>(err)
                              << " > tolerance " << static_cast<double>(tol) << " (sensitivity "
                              << static_cast<double>(sens.v[c]) << ")\n  " << describe(s, n_params);
            }
        }
    }
    EXPECT_EQ(failures, 0u) << term << " " << prec.name << ": " << failures
                            << " failing channel values of " << samples.size() << " samples";
    ::testing::Test::RecordProperty(std::string(prec.name) + "_worst_error_over_tolerance",
                                    std::to_string(static_cast<double>(worst_ratio)));
}

void run_term_check(const char* term, const TermCheck& check, const RefFn& ref, const F32Fn& f32,
                    const F64Fn& f64) {
    compare<F32Fn, facet::Geometry, glm::vec3, float>(term, check, kF32, ref, f32);
    compare<F64Fn, facet::GeometryD, glm::dvec3, double>(term, check, kF64, ref, f64);
}

}  // namespace

// One TEST per term. REF is the reference call (g: RefGeometry, p: parameters); ARGS the
// argument list of the generated facet::f32::term_<name> / facet::f64::term_<name>, in which
// S is the variant's scalar type and V its vec3 type.
#define FACET_TERM_TEST(Suite, name, CHECK, REF, ARGS)                                \
    TEST(Suite, name) {                                                               \
        run_term_check(                                                               \
            #name, CHECK,                                                             \
            [](const RefGeometry& g, const Params& p) {                               \
                (void)p;                                                              \
                return value_of(REF);                                                 \
            },                                                                        \
            [](const facet::Geometry& g, const Params& p) {                           \
                using S = float;                                                      \
                using V = glm::vec3;                                                  \
                static_assert(sizeof(S) + sizeof(V) > 0, "S and V are used by ARGS"); \
                (void)p;                                                              \
                return value_of(facet::f32::term_##name ARGS);                        \
            },                                                                        \
            [](const facet::GeometryD& g, const Params& p) {                          \
                using S = double;                                                     \
                using V = glm::dvec3;                                                 \
                static_assert(sizeof(S) + sizeof(V) > 0, "S and V are used by ARGS"); \
                (void)p;                                                              \
                return value_of(facet::f64::term_##name ARGS);                        \
            });                                                                       \
    }

#define P_FLOAT(i) static_cast<S>(p[i][0])
#define P_RGB(i) vec<V>(p[i])

// ---- Diffuse --------------------------------------------------------------------------
FACET_TERM_TEST(TermDiffuse, lambert, check_in(with({unit_rgb()})),
                facet_ref::lambert(g, rgb(p[0])), (g, P_RGB(0)))
FACET_TERM_TEST(TermDiffuse, lommel_seeliger, check_in(with({unit_rgb()})),
                facet_ref::lommel_seeliger(g, rgb(p[0])), (g, P_RGB(0)))
FACET_TERM_TEST(TermDiffuse, oren_nayar,
                check_in(with({unit_rgb(), float_in(0, facet_ref::kPi / 2)})),
                facet_ref::oren_nayar(g, rgb(p[0]), p[1][0]), (g, P_RGB(0), P_FLOAT(1)))

// ---- Empirical specular lobes ---------------------------------------------------------
FACET_TERM_TEST(TermLobe, phong, power_check(with({exponent()})), facet_ref::phong(g, p[0][0]),
                (g, P_FLOAT(0)))
FACET_TERM_TEST(TermLobe, phong_normalized, power_check(with({exponent()})),
                facet_ref::phong_normalized(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermLobe, modified_phong, power_check(with({exponent()})),
                facet_ref::modified_phong(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermLobe, blinn_phong, power_check(with({exponent()})),
                facet_ref::blinn_phong(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermLobe, blinn_phong_normalized, power_check(with({exponent()})),
                facet_ref::blinn_phong_normalized(g, p[0][0]), (g, P_FLOAT(0)))
// k in [2, 8] continuously (the library's k in {2, 4, 8} are inside, and both ends are drawn).
FACET_TERM_TEST(TermLobe, blinn_phong_normalized_approx,
                power_check(with({exponent(), float_in(2, 8)})),
                facet_ref::blinn_phong_normalized_approx(g, p[0][0], p[1][0]),
                (g, P_FLOAT(0), P_FLOAT(1)))
namespace {
inline Domain strand_domain() {
    Domain d = with({exponent()});
    d.tangent_cos_max = 0.999L;  // sqrt(1 - LoT^2) at |LoT| -> 1: see the header comment
    return d;
}
}  // namespace
FACET_TERM_TEST(TermLobe, heidrich_seidel, power_check(strand_domain()),
                facet_ref::heidrich_seidel(g, p[0][0]), (g, P_FLOAT(0)))

// ---- D --------------------------------------------------------------------------------
FACET_TERM_TEST(TermD, blinn_phong_ndf, power_check(with({exponent()})),
                facet_ref::blinn_phong_ndf(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermD, beckmann, check_in(with({alpha()})), facet_ref::beckmann(g, p[0][0]),
                (g, P_FLOAT(0)))
FACET_TERM_TEST(TermD, ggx, check_in(with({alpha()})), facet_ref::ggx(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermD, ggx_aniso, check_in(with({alpha(), alpha()})),
                facet_ref::ggx_aniso(g, p[0][0], p[1][0]), (g, P_FLOAT(0), P_FLOAT(1)))

// ---- G (and Vis where the term has a closed form) ------------------------------------
FACET_TERM_TEST(TermG, implicit, check_in(geometry_only()), facet_ref::implicit(g), (g))
FACET_TERM_TEST(TermG, implicit_vis, check_in(geometry_only()), facet_ref::implicit_vis(g), (g))
FACET_TERM_TEST(TermG, cook_torrance, check_in(geometry_only()), facet_ref::cook_torrance(g), (g))
FACET_TERM_TEST(TermG, kelemen, check_in(geometry_only()), facet_ref::kelemen(g), (g))
FACET_TERM_TEST(TermG, kelemen_vis, check_in(geometry_only()), facet_ref::kelemen_vis(g), (g))
FACET_TERM_TEST(TermG, neumann, check_in(geometry_only()), facet_ref::neumann(g), (g))
FACET_TERM_TEST(TermG, schlick_beckmann, check_in(with({alpha()})),
                facet_ref::schlick_beckmann(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermG, schlick_ggx, check_in(with({alpha()})), facet_ref::schlick_ggx(g, p[0][0]),
                (g, P_FLOAT(0)))
namespace {
inline TermCheck beckmann_smith_check(bool uses_erf) {
    Domain d = with({alpha()});
    d.cos_max = 0.999L;  // sqrt(1 - x^2) at x -> 1: see the header comment
    TermCheck c = check_in(d);
    c.erf_f32 = uses_erf;
    return c;
}
}  // namespace
FACET_TERM_TEST(TermG, smith_beckmann, beckmann_smith_check(true),
                facet_ref::smith_beckmann(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermG, smith_beckmann_rational, beckmann_smith_check(false),
                facet_ref::smith_beckmann_rational(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermG, smith_ggx, check_in(with({alpha()})), facet_ref::smith_ggx(g, p[0][0]),
                (g, P_FLOAT(0)))
FACET_TERM_TEST(TermG, smith_ggx_correlated, check_in(with({alpha()})),
                facet_ref::smith_ggx_correlated(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermG, smith_ggx_correlated_vis, check_in(with({alpha()})),
                facet_ref::smith_ggx_correlated_vis(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermG, smith_ggx_correlated_fast, check_in(with({alpha()})),
                facet_ref::smith_ggx_correlated_fast(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST(TermG, smith_ggx_correlated_fast_vis, check_in(with({alpha()})),
                facet_ref::smith_ggx_correlated_fast_vis(g, p[0][0]), (g, P_FLOAT(0)))

// ---- F --------------------------------------------------------------------------------
FACET_TERM_TEST(TermF, one, check_in(geometry_only()), facet_ref::one(g), (g))
FACET_TERM_TEST(TermF, constant, check_in(with({float_in(0, 1)})), facet_ref::constant(g, p[0][0]),
                (g, P_FLOAT(0)))
FACET_TERM_TEST(TermF, schlick, check_in(with({unit_rgb()})), facet_ref::schlick(g, rgb(p[0])),
                (g, P_RGB(0)))
FACET_TERM_TEST(TermF, schlick_f90, check_in(with({unit_rgb(), unit_rgb()})),
                facet_ref::schlick_f90(g, rgb(p[0]), rgb(p[1])), (g, P_RGB(0), P_RGB(1)))
FACET_TERM_TEST(TermF, schlick_sg, check_in(with({unit_rgb()})),
                facet_ref::schlick_sg(g, rgb(p[0])), (g, P_RGB(0)))
FACET_TERM_TEST(TermF, dielectric, check_in(with({float_in(1, 3)})),
                facet_ref::dielectric(g, p[0][0]), (g, P_FLOAT(0)))
// conductor() is tested in two parts of n in [0.1, 3], k in [0, 5]. The closed form's
// a = sqrt((a^2 + b^2 + t0) / 2), t0 = n^2 - k^2 - s^2, cancels where t0 < 0 and n k is
// small (a^2 + b^2 = |t0| + 2 n^2 k^2 / |t0| + ...): at n = 0.14, k = 0.005 float loses ~5
// digits of a and F is off by 3e-5. Those are unphysical pairs (n < 1 with k ~ 0 is a
// dielectric seen from inside, which dielectric() covers; metals with n < 1 have k > 1), so
// k >= 0.5 wherever n < 1: metals n in [0.1, 3] with k in [0.5, 5], and absorbing
// dielectrics n in [1, 3] with k in [0, 0.5] (including k = 0, where conductor = dielectric).
FACET_TERM_TEST(TermF, conductor, check_in(with({rgb_in(0.1L, 3), rgb_in(0.5L, 5)})),
                facet_ref::conductor(g, rgb(p[0]), rgb(p[1])), (g, P_RGB(0), P_RGB(1)))
TEST(TermF, conductor_low_k) {
    run_term_check(
        "conductor_low_k", check_in(with({rgb_in(1, 3), rgb_in(0, 0.5L)})),
        [](const RefGeometry& g, const Params& p) {
            return value_of(facet_ref::conductor(g, rgb(p[0]), rgb(p[1])));
        },
        [](const facet::Geometry& g, const Params& p) {
            return value_of(
                facet::f32::term_conductor(g, vec<glm::vec3>(p[0]), vec<glm::vec3>(p[1])));
        },
        [](const facet::GeometryD& g, const Params& p) {
            return value_of(
                facet::f64::term_conductor(g, vec<glm::dvec3>(p[0]), vec<glm::dvec3>(p[1])));
        });
}
FACET_TERM_TEST(TermF, f82, check_in(with({unit_rgb(), unit_rgb()})),
                facet_ref::f82(g, rgb(p[0]), rgb(p[1])), (g, P_RGB(0), P_RGB(1)))

// dielectric() below 1 (light inside the denser medium): total internal reflection, the
// F = 1 branch, and the sqrt(g^2) edge at the critical angle, which `sens` measures.
TEST(TermF, dielectric_inside) {
    run_term_check(
        "dielectric_inside", check_in(with({float_in(1.0L / 3, 1)})),
        [](const RefGeometry& g, const Params& p) {
            return value_of(facet_ref::dielectric(g, p[0][0]));
        },
        [](const facet::Geometry& g, const Params& p) {
            return value_of(facet::f32::term_dielectric(g, static_cast<float>(p[0][0])));
        },
        [](const facet::GeometryD& g, const Params& p) {
            return value_of(facet::f64::term_dielectric(g, static_cast<double>(p[0][0])));
        });
}

// ---- The oracle itself ----------------------------------------------------------------
// A few identities the reference must satisfy, so that a broken oracle cannot pass a broken
// library: each D integrates to 1 (∫ D NoH dω_h, midpoint rule in mu = 1 - s^2, which
// resolves lobes as narrow as alpha = 0.05); Schlick is f0 at LoH = 1; the exact dielectric
// is ((ior - 1) / (ior + 1))^2 at normal incidence; the complex conductor with k = 0 is the
// dielectric at every angle.
namespace {
RefGeometry half_vector_geometry(Real theta, Real phi) {  // L = V = h, N = z, T = x
    RefGeometry g{};
    g.n[2] = 1;
    g.t[0] = 1;
    const Real h[3] = {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                       std::cos(theta)};
    for (int i = 0; i < 3; ++i) g.l[i] = g.v[i] = h[i];
    return g;
}
template <class D>
Real integrate_ndf(const D& d, int m, int azimuths) {
    Real sum = 0;
    for (int i = 0; i < m; ++i) {
        const Real s = (i + 0.5L) / m, mu = 1 - s * s;
        for (int j = 0; j < azimuths; ++j) {
            const Real phi = (j + 0.5L) / azimuths * 2 * facet_ref::kPi;
            sum += d(half_vector_geometry(std::acos(mu), phi)) * mu * (2 * s / m) *
                   (2 * facet_ref::kPi / azimuths);
        }
    }
    return sum;
}
}  // namespace

TEST(TermReference, distributions_are_normalized) {
    for (Real a : {0.05L, 0.2L, 0.6L, 1.0L}) {
        EXPECT_NEAR(static_cast<double>(integrate_ndf(
                        [&](const RefGeometry& g) { return facet_ref::ggx(g, a); }, 20000, 1)),
                    1.0, 1e-6)
            << a;
        EXPECT_NEAR(static_cast<double>(integrate_ndf(
                        [&](const RefGeometry& g) { return facet_ref::beckmann(g, a); }, 20000, 1)),
                    1.0, 1e-6)
            << a;
    }
    for (Real n : {1.0L, 30.0L, 300.0L})
        EXPECT_NEAR(
            static_cast<double>(integrate_ndf(
                [&](const RefGeometry& g) { return facet_ref::blinn_phong_ndf(g, n); }, 20000, 1)),
            1.0, 1e-6)
            << n;
    EXPECT_NEAR(
        static_cast<double>(integrate_ndf(
            [](const RefGeometry& g) { return facet_ref::ggx_aniso(g, 0.3L, 0.1L); }, 2000, 180)),
        1.0, 1e-5);
}

TEST(TermReference, fresnel_identities) {
    const RefGeometry normal = half_vector_geometry(0, 0);
    const Rgb f0{0, 0.04L, 0.9L};
    const Rgb s = facet_ref::schlick(normal, f0);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(s[c], f0[c]);
    for (Real ior = 1; ior <= 3; ior += 0.125L) {
        EXPECT_NEAR(static_cast<double>(facet_ref::dielectric(normal, ior)),
                    static_cast<double>(facet_ref::f0_from_ior(ior)), 1e-15);
        for (Real c = 0.01L; c <= 1; c += 0.01L)
            EXPECT_NEAR(static_cast<double>(facet_ref::conductor_at(ior, 0, c)),
                        static_cast<double>(facet_ref::dielectric_at(ior, c)), 1e-15);
    }
}
