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
#include <type_traits>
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
    // Guard regions (see "Guard regions" below): samples where `defined` is false are outside
    // the formula's domain (e.g. a reference NoH above 1) and skipped; with `unguarded`, a
    // non-finite variant value is skipped (an `_unguarded` form is compared where finite).
    std::function<bool(const facet_ref::Frame&)> defined;
    bool unguarded = false;
};

/// A pow(x, n) term turns a relative error e of its base x into n e. Part of x's error is
/// its own last roundings, which depend on no input and so are invisible to `sens`: at the
/// ridge of heidrich_seidel (VoT = -LoT) the base sqrt(1 - LoT^2) sqrt(1 - VoT^2) - LoT VoT
/// has a zero gradient in LoT and VoT, yet its ~4 roundings leave ~4 u. Allowed:
/// kPowRoundings u n |ref|, i.e. 8 roundings of the base, amplified n times.
constexpr Real kPowRoundings = 8;

inline TermCheck check_in(Domain d) {
    TermCheck c;
    c.domain = std::move(d);
    return c;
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
    std::size_t failures = 0, outside = 0, nonfinite = 0, compared = 0;
    Real worst_ratio = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample s = rounded<S>(samples[i]);
        if (check.defined && !check.defined(facet_ref::frame(s.g))) {
            ++outside;
            continue;
        }
        const Value want = ref(s.g, s.p);
        const Value got = fn(to_geometry<G, V>(s.g), s.p);
        ASSERT_EQ(want.channels, got.channels)
            << term << ": reference and generated disagree on the type";
        const Value sens = sensitivity(ref, s, n_params, prec.u, want);
        for (int c = 0; c < want.channels; ++c) {
            const Real r = want.v[c], x = got.v[c];
            if (check.unguarded && !std::isfinite(x)) {
                ++nonfinite;
                continue;
            }
            ++compared;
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
    // A region test must compare most of its samples, or it tests nothing.
    EXPECT_GE(compared, samples.size() / 2)
        << term << " " << prec.name << ": " << outside << " samples outside the formula's domain, "
        << nonfinite << " non-finite values of an unguarded form";
    ::testing::Test::RecordProperty(std::string(prec.name) + "_skipped",
                                    std::to_string(outside + nonfinite));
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
#define FACET_TERM_TEST(Suite, name, CHECK, REF, ARGS) \
    FACET_TERM_TEST_OF(Suite, name, term_##name, CHECK, REF, ARGS)
// The same for a test named `test` of the generated function `fn` (an _unguarded form, a term
// in another region).
#define FACET_TERM_TEST_OF(Suite, test, fn, CHECK, REF, ARGS)                         \
    TEST(Suite, test) {                                                               \
        run_term_check(                                                               \
            #test, CHECK,                                                             \
            [](const RefGeometry& g, const Params& p) {                               \
                (void)p;                                                              \
                return value_of(REF);                                                 \
            },                                                                        \
            [](const facet::Geometry& g, const Params& p) {                           \
                using S = float;                                                      \
                using V = glm::vec3;                                                  \
                static_assert(sizeof(S) + sizeof(V) > 0, "S and V are used by ARGS"); \
                (void)p;                                                              \
                return value_of(facet::f32::fn ARGS);                                 \
            },                                                                        \
            [](const facet::GeometryD& g, const Params& p) {                          \
                using S = double;                                                     \
                using V = glm::dvec3;                                                 \
                static_assert(sizeof(S) + sizeof(V) > 0, "S and V are used by ARGS"); \
                (void)p;                                                              \
                return value_of(facet::f64::fn ARGS);                                 \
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

// ---- Guard regions ----------------------------------------------------------------------
// The regions the guards of templates/terms/*.facet exist for, each term against the same
// long double formula (term_reference.h) and tolerance as above, where the formula is
// defined; and each `_unguarded` form, the formula as TERMS.md writes it, against the same
// reference, in the ordinary domain and, where its value is finite, in the regions:
//   grazing      NoL, NoV in (1e-4, 0.02]: the floors 1e-20 of the quotients must not move
//                a value (1e-4 keeps the float cosines, good to ~3 u = 1.8e-7, positive);
//   tiny alpha   alpha in [1e-4, 0.02] (log): the mirror guards (alpha^2 floored at 1e-18,
//                the rewritten GGX denominator) must not move a value; the reference is
//                defined only where its NoH <= 1 (the rounded vectors are unit only to
//                rounding, and above 1 Beckmann's exponent turns positive);
//   L = -V, NoL = 0, NoV = 0 exactly: no formula; each guard's doc comment states the value
//                it returns (the limit toward the degenerate point), checked there, and every
//                guarded term must be finite and not negative (TERMS.md's guarantee).
namespace {
inline Domain grazing(std::vector<facet_domain::ParamRange> p = {}) {
    Domain d = with(std::move(p));
    d.cos_min = 1e-4L;
    d.cos_max = 0.02L;
    return d;
}
inline facet_domain::ParamRange tiny_alpha() {
    return float_in(1e-4L, 0.02L, Spread::log);
}
inline TermCheck in_region(Domain d) {
    TermCheck c = check_in(std::move(d));
    c.defined = [](const facet_ref::Frame& f) {
        return f.NoH <= 1 && f.NoL <= 1 && f.NoV <= 1 && f.LoH <= 1;
    };
    return c;
}
inline TermCheck unguarded(TermCheck c) {
    c.unguarded = true;
    return c;
}
inline TermCheck smith_beckmann_in(Domain d, bool uses_erf) {
    d.cos_max = std::min(d.cos_max, 0.999L);
    TermCheck c = in_region(std::move(d));
    c.erf_f32 = uses_erf;
    return c;
}
}  // namespace

// Grazing: every term whose value depends on NoL or NoV, guarded and unguarded.
#define FACET_GRAZING(Suite, name, PARAMS, REF, ARGS)                                             \
    FACET_TERM_TEST_OF(Suite, name##_grazing, term_##name, in_region(grazing(PARAMS)), REF, ARGS) \
    FACET_TERM_TEST_OF(Suite, name##_unguarded_grazing, term_##name##_unguarded,                  \
                       unguarded(in_region(grazing(PARAMS))), REF, ARGS)                          \
    FACET_TERM_TEST_OF(Suite, name##_unguarded, term_##name##_unguarded,                          \
                       unguarded(in_region(with(PARAMS))), REF, ARGS)
#define FACET_PARAMS(...) std::vector<facet_domain::ParamRange>({__VA_ARGS__})

FACET_GRAZING(TermGuardDiffuse, lommel_seeliger, FACET_PARAMS(unit_rgb()),
              facet_ref::lommel_seeliger(g, rgb(p[0])), (g, P_RGB(0)))
FACET_GRAZING(TermGuardDiffuse, oren_nayar,
              FACET_PARAMS(unit_rgb(), float_in(0, facet_ref::kPi / 2)),
              facet_ref::oren_nayar(g, rgb(p[0]), p[1][0]), (g, P_RGB(0), P_FLOAT(1)))
FACET_GRAZING(TermGuardLobe, phong, FACET_PARAMS(exponent()), facet_ref::phong(g, p[0][0]),
              (g, P_FLOAT(0)))
FACET_GRAZING(TermGuardLobe, phong_normalized, FACET_PARAMS(exponent()),
              facet_ref::phong_normalized(g, p[0][0]), (g, P_FLOAT(0)))
FACET_GRAZING(TermGuardG, implicit, FACET_PARAMS(), facet_ref::implicit(g), (g))
FACET_GRAZING(TermGuardG, cook_torrance, FACET_PARAMS(), facet_ref::cook_torrance(g), (g))
FACET_GRAZING(TermGuardG, kelemen, FACET_PARAMS(), facet_ref::kelemen(g), (g))
FACET_GRAZING(TermGuardG, neumann, FACET_PARAMS(), facet_ref::neumann(g), (g))
FACET_GRAZING(TermGuardG, schlick_beckmann, FACET_PARAMS(alpha()),
              facet_ref::schlick_beckmann(g, p[0][0]), (g, P_FLOAT(0)))
FACET_GRAZING(TermGuardG, schlick_ggx, FACET_PARAMS(alpha()), facet_ref::schlick_ggx(g, p[0][0]),
              (g, P_FLOAT(0)))
FACET_GRAZING(TermGuardG, smith_ggx, FACET_PARAMS(alpha()), facet_ref::smith_ggx(g, p[0][0]),
              (g, P_FLOAT(0)))
FACET_GRAZING(TermGuardG, smith_ggx_correlated, FACET_PARAMS(alpha()),
              facet_ref::smith_ggx_correlated(g, p[0][0]), (g, P_FLOAT(0)))
FACET_GRAZING(TermGuardG, smith_ggx_correlated_fast, FACET_PARAMS(alpha()),
              facet_ref::smith_ggx_correlated_fast(g, p[0][0]), (g, P_FLOAT(0)))
// The visibility forms (the _unguarded Vis is term_<name>_unguarded_vis).
#define FACET_GRAZING_VIS(Suite, name, PARAMS, REF, ARGS)                                        \
    FACET_TERM_TEST_OF(Suite, name##_vis_grazing, term_##name##_vis, in_region(grazing(PARAMS)), \
                       REF, ARGS)                                                                \
    FACET_TERM_TEST_OF(Suite, name##_unguarded_vis_grazing, term_##name##_unguarded_vis,         \
                       unguarded(in_region(grazing(PARAMS))), REF, ARGS)                         \
    FACET_TERM_TEST_OF(Suite, name##_unguarded_vis, term_##name##_unguarded_vis,                 \
                       unguarded(in_region(with(PARAMS))), REF, ARGS)
FACET_GRAZING_VIS(TermGuardG, implicit, FACET_PARAMS(), facet_ref::implicit_vis(g), (g))
FACET_GRAZING_VIS(TermGuardG, kelemen, FACET_PARAMS(), facet_ref::kelemen_vis(g), (g))
FACET_GRAZING_VIS(TermGuardG, smith_ggx_correlated, FACET_PARAMS(alpha()),
                  facet_ref::smith_ggx_correlated_vis(g, p[0][0]), (g, P_FLOAT(0)))
FACET_GRAZING_VIS(TermGuardG, smith_ggx_correlated_fast, FACET_PARAMS(alpha()),
                  facet_ref::smith_ggx_correlated_fast_vis(g, p[0][0]), (g, P_FLOAT(0)))
// smith_beckmann: grazing, and its unguarded form (smith_beckmann_rational has none).
FACET_TERM_TEST_OF(TermGuardG, smith_beckmann_grazing, term_smith_beckmann,
                   smith_beckmann_in(grazing({alpha()}), true),
                   facet_ref::smith_beckmann(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST_OF(TermGuardG, smith_beckmann_unguarded_grazing, term_smith_beckmann_unguarded,
                   unguarded(smith_beckmann_in(grazing({alpha()}), true)),
                   facet_ref::smith_beckmann(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST_OF(TermGuardG, smith_beckmann_unguarded, term_smith_beckmann_unguarded,
                   unguarded(smith_beckmann_in(with({alpha()}), true)),
                   facet_ref::smith_beckmann(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST_OF(TermGuardG, smith_beckmann_rational_grazing, term_smith_beckmann_rational,
                   smith_beckmann_in(grazing({alpha()}), false),
                   facet_ref::smith_beckmann_rational(g, p[0][0]), (g, P_FLOAT(0)))

// Tiny alpha: the D terms and the alpha-dependent G terms, guarded and unguarded.
#define FACET_TINY_ALPHA(Suite, name, PARAMS, REF, ARGS)                                          \
    FACET_TERM_TEST_OF(Suite, name##_tiny_alpha, term_##name, in_region(with(PARAMS)), REF, ARGS) \
    FACET_TERM_TEST_OF(Suite, name##_unguarded_tiny_alpha, term_##name##_unguarded,               \
                       unguarded(in_region(with(PARAMS))), REF, ARGS)
// Beckmann from alpha = 1e-3: its lobe is exp(-(1 - NoH^2) / alpha^2), so below that alpha it
// is narrower in NoH than ~16 float ulps (alpha^2 = 1e-6 vs u = 6e-8) and no float evaluation
// resolves it (a float NoH rounded to 1 gives the peak where the formula is e^-13 below it:
// seen at alpha = 1.1e-4). Its guards below 1e-3 are checked at the degenerate points below.
FACET_TINY_ALPHA(TermGuardD, beckmann, FACET_PARAMS(float_in(1e-3L, 0.02L, Spread::log)),
                 facet_ref::beckmann(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TINY_ALPHA(TermGuardD, ggx, FACET_PARAMS(tiny_alpha()), facet_ref::ggx(g, p[0][0]),
                 (g, P_FLOAT(0)))
FACET_TINY_ALPHA(TermGuardD, ggx_aniso, FACET_PARAMS(tiny_alpha(), alpha()),
                 facet_ref::ggx_aniso(g, p[0][0], p[1][0]), (g, P_FLOAT(0), P_FLOAT(1)))
FACET_TINY_ALPHA(TermGuardG, schlick_beckmann, FACET_PARAMS(tiny_alpha()),
                 facet_ref::schlick_beckmann(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TINY_ALPHA(TermGuardG, schlick_ggx, FACET_PARAMS(tiny_alpha()),
                 facet_ref::schlick_ggx(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TINY_ALPHA(TermGuardG, smith_ggx, FACET_PARAMS(tiny_alpha()),
                 facet_ref::smith_ggx(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TINY_ALPHA(TermGuardG, smith_ggx_correlated, FACET_PARAMS(tiny_alpha()),
                 facet_ref::smith_ggx_correlated(g, p[0][0]), (g, P_FLOAT(0)))
// The ordinary domain for the unguarded forms not covered above.
FACET_TERM_TEST_OF(TermGuardD, blinn_phong_ndf_unguarded, term_blinn_phong_ndf_unguarded,
                   unguarded(power_check(with({exponent()}))),
                   facet_ref::blinn_phong_ndf(g, p[0][0]), (g, P_FLOAT(0)))
FACET_TERM_TEST_OF(TermGuardLobe, heidrich_seidel_unguarded, term_heidrich_seidel_unguarded,
                   unguarded(power_check(strand_domain())), facet_ref::heidrich_seidel(g, p[0][0]),
                   (g, P_FLOAT(0)))
FACET_TERM_TEST_OF(TermGuardF, schlick_unguarded, term_schlick_unguarded,
                   unguarded(check_in(with({unit_rgb()}))), facet_ref::schlick(g, rgb(p[0])),
                   (g, P_RGB(0)))
FACET_TERM_TEST_OF(TermGuardF, schlick_f90_unguarded, term_schlick_f90_unguarded,
                   unguarded(check_in(with({unit_rgb(), unit_rgb()}))),
                   facet_ref::schlick_f90(g, rgb(p[0]), rgb(p[1])), (g, P_RGB(0), P_RGB(1)))
FACET_TERM_TEST_OF(TermGuardF, schlick_sg_unguarded, term_schlick_sg_unguarded,
                   unguarded(check_in(with({unit_rgb()}))), facet_ref::schlick_sg(g, rgb(p[0])),
                   (g, P_RGB(0)))
FACET_TERM_TEST_OF(TermGuardF, dielectric_unguarded, term_dielectric_unguarded,
                   unguarded(check_in(with({float_in(1, 3)}))), facet_ref::dielectric(g, p[0][0]),
                   (g, P_FLOAT(0)))
FACET_TERM_TEST_OF(TermGuardF, conductor_unguarded, term_conductor_unguarded,
                   unguarded(check_in(with({rgb_in(0.1L, 3), rgb_in(0.5L, 5)}))),
                   facet_ref::conductor(g, rgb(p[0]), rgb(p[1])), (g, P_RGB(0), P_RGB(1)))

// L = -V, NoL = 0, NoV = 0 exactly. Each value below is the one the guard's doc comment
// derives (the limit as L -> -V, or the horizon value); each is checked in float and double.
namespace {
template <class G, class V>
G degenerate(V l, V v) {
    G g{};
    g.N = V(0, 0, 1);
    g.L = l;
    g.V = v;
    g.T = V(1, 0, 0);
    return g;
}
template <class G, class V, class Fn>
void each_degenerate(const Fn& fn) {
    using S = typename V::value_type;
    const V l(S(0.6), S(0), S(0.8));
    fn("L = -V", degenerate<G, V>(l, -l));
    fn("NoL = 0", degenerate<G, V>(V(1, 0, 0), V(0, 0, 1)));
    fn("NoV = 0", degenerate<G, V>(V(0, 0, 1), V(0, 1, 0)));
    fn("NoL = NoV = 0", degenerate<G, V>(V(1, 0, 0), V(0, 1, 0)));
    fn("NoL = NoV = 0, L = -V", degenerate<G, V>(V(1, 0, 0), V(-1, 0, 0)));
}

template <class G, class V>
void check_degenerate_values() {
    using S = typename V::value_type;
    namespace ns = facet;
    const S eps = std::numeric_limits<S>::epsilon();
    const G opp = degenerate<G, V>(V(S(0.6), S(0), S(0.8)), -V(S(0.6), S(0), S(0.8)));
    const auto f = [](auto x) { return static_cast<S>(x); };
    const V f0(S(0.04), S(0.5), S(0.9)), f90(S(1), S(0.75), S(0.25));
    // Precision-generic calls: the f32 or the f64 function of one name.
#define FACET_CALL(name, ...)                         \
    [&]() {                                           \
        if constexpr (std::is_same_v<S, float>)       \
            return ns::f32::term_##name(__VA_ARGS__); \
        else                                          \
            return ns::f64::term_##name(__VA_ARGS__); \
    }()
    // NoH, LoH, VoH are NaN at L = -V (normalize(0)).
    EXPECT_EQ(FACET_CALL(blinn_phong_ndf, opp, f(20)), S(0));  // max(NaN, 0) = 0: D = 0
    EXPECT_EQ(FACET_CALL(beckmann, opp, f(0.3)), S(0));        // clamp gives 0, d = 0: D = 0
    // ggx: c = 0, d = 1: D = alpha^2 / PI, its horizon value.
    EXPECT_NEAR(FACET_CALL(ggx, opp, f(0.3)), S(0.09 / facet_ref::kPi), 8 * eps);
    EXPECT_EQ(FACET_CALL(ggx_aniso, opp, f(0.3), f(0.1)), S(0));  // d > 0 is false for NaN
    EXPECT_EQ(FACET_CALL(cook_torrance, opp), S(1));              // min(1, NaN) = 1, then max(0, 1)
    EXPECT_EQ(FACET_CALL(kelemen, opp), S(0));                    // max(0, NoL NoV < 0) / 1e-20 = 0
    EXPECT_NEAR(FACET_CALL(kelemen_vis, opp), S(2.5e19), S(2.5e19) * 8 * eps);  // 1 / (4e-20)
    EXPECT_EQ(FACET_CALL(blinn_phong, opp, f(20)), S(0));
    EXPECT_EQ(FACET_CALL(blinn_phong_normalized, opp, f(20)), S(0));
    EXPECT_EQ(FACET_CALL(blinn_phong_normalized_approx, opp, f(20), f(8)), S(0));
    const V s = FACET_CALL(schlick, opp, f0), s90 = FACET_CALL(schlick_f90, opp, f0, f90);
    const V sg = FACET_CALL(schlick_sg, opp, f0);
    const V cond = FACET_CALL(conductor, opp, V(S(0.2), S(1), S(2)), V(S(3), S(0.5), S(0)));
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(s[c], S(1)) << "schlick at grazing incidence is 1";
        EXPECT_NEAR(s90[c], f90[c], 4 * eps) << "schlick_f90 at grazing incidence is f90";
        EXPECT_EQ(sg[c], S(1));
        EXPECT_NEAR(cond[c], S(1), 8 * eps) << "conductor at c = 0 is 1";
    }
    // dielectric: c = 1e-18, r = (g - c) / (g + c) -> 1 and q -> -1: F = 1 (for ior > 1; at
    // ior = 1 see TermGuard.dielectric_index_match_at_opposite_directions).
    for (S ior : {S(1.001), S(1.5), S(3)})
        EXPECT_NEAR(FACET_CALL(dielectric, opp, ior), S(1), 8 * eps) << ior;
    const S matched = FACET_CALL(dielectric, opp, S(1));
    EXPECT_TRUE(matched >= 0 && matched <= 1) << matched;
    // lommel_seeliger: NoL + NoV = 0 exactly, floored: albedo / (4 PI 1e-20).
    const V ls = FACET_CALL(lommel_seeliger, opp, f0);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(ls[c], S(f0[c] / (4 * facet_ref::kPi * 1e-20L)), ls[c] * 8 * eps);
    // Exactly on the horizon: NoL = 0 (L = x, V = N). smith_ggx_correlated: Lambda(0) = Inf,
    // G = 0; neumann min(0, 1) = 0; implicit 0; the Schlick G1(0) = 0; phong 0 / 1e-20 = 0
    // (VoR = V.(-L) = 0).
    const G h = degenerate<G, V>(V(1, 0, 0), V(0, 0, 1));
    EXPECT_EQ(FACET_CALL(smith_ggx_correlated, h, f(0.3)), S(0));
    EXPECT_EQ(FACET_CALL(neumann, h), S(0));
    EXPECT_EQ(FACET_CALL(implicit, h), S(0));
    EXPECT_EQ(FACET_CALL(schlick_ggx, h, f(0.3)), S(0));
    EXPECT_EQ(FACET_CALL(schlick_beckmann, h, f(0.3)), S(0));
    EXPECT_EQ(FACET_CALL(smith_ggx, h, f(0.3)), S(0));
    EXPECT_EQ(FACET_CALL(phong, h, f(20)), S(0));
    const V lh = FACET_CALL(lommel_seeliger, h, f0);  // NoL + NoV = 1
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(lh[c], S(f0[c] / (4 * facet_ref::kPi)), 4 * eps);

    // Every guarded term, at every degenerate point: finite and not negative.
    each_degenerate<G, V>([&](const char* where, const G& g) {
        std::vector<std::pair<const char*, S>> v = {
            {"lommel_seeliger", FACET_CALL(lommel_seeliger, g, f0)[1]},
            {"oren_nayar", FACET_CALL(oren_nayar, g, f0, f(0.5))[1]},
            {"phong", FACET_CALL(phong, g, f(20))},
            {"phong_normalized", FACET_CALL(phong_normalized, g, f(20))},
            {"heidrich_seidel", FACET_CALL(heidrich_seidel, g, f(20))},
            {"blinn_phong_ndf", FACET_CALL(blinn_phong_ndf, g, f(20))},
            {"beckmann", FACET_CALL(beckmann, g, f(0.3))},
            {"beckmann alpha 0", FACET_CALL(beckmann, g, f(0))},
            {"ggx", FACET_CALL(ggx, g, f(0.3))},
            {"ggx alpha 0", FACET_CALL(ggx, g, f(0))},
            {"ggx_aniso", FACET_CALL(ggx_aniso, g, f(0.3), f(0.1))},
            {"ggx_aniso alpha 0", FACET_CALL(ggx_aniso, g, f(0), f(0))},
            {"implicit", FACET_CALL(implicit, g)},
            {"cook_torrance", FACET_CALL(cook_torrance, g)},
            {"kelemen", FACET_CALL(kelemen, g)},
            {"kelemen_vis", FACET_CALL(kelemen_vis, g)},
            {"neumann", FACET_CALL(neumann, g)},
            {"schlick_beckmann", FACET_CALL(schlick_beckmann, g, f(0.3))},
            {"schlick_beckmann alpha 0", FACET_CALL(schlick_beckmann, g, f(0))},
            {"schlick_ggx", FACET_CALL(schlick_ggx, g, f(0.3))},
            {"schlick_ggx alpha 0", FACET_CALL(schlick_ggx, g, f(0))},
            {"smith_ggx", FACET_CALL(smith_ggx, g, f(0.3))},
            {"smith_ggx_correlated", FACET_CALL(smith_ggx_correlated, g, f(0.3))},
            {"smith_ggx_correlated_vis", FACET_CALL(smith_ggx_correlated_vis, g, f(0.3))},
            {"smith_ggx_correlated_fast", FACET_CALL(smith_ggx_correlated_fast, g, f(0.3))},
            {"smith_ggx_correlated_fast_vis", FACET_CALL(smith_ggx_correlated_fast_vis, g, f(0.3))},
            {"schlick", FACET_CALL(schlick, g, f0)[1]},
            {"schlick_f90", FACET_CALL(schlick_f90, g, f0, f90)[2]},
            {"schlick_sg", FACET_CALL(schlick_sg, g, f0)[0]},
            {"dielectric", FACET_CALL(dielectric, g, f(1))},
            {"conductor", FACET_CALL(conductor, g, V(S(0.2)), V(S(3)))[0]},
        };
        for (const auto& [name, x] : v) {
            EXPECT_TRUE(std::isfinite(x)) << name << " at " << where << ": " << x;
            EXPECT_GE(x, S(0)) << name << " at " << where;
        }
    });
#undef FACET_CALL
}
}  // namespace

TEST(TermGuard, degenerate_points_f32) {
    check_degenerate_values<facet::Geometry, glm::vec3>();
}
TEST(TermGuard, degenerate_points_f64) {
    check_degenerate_values<facet::GeometryD, glm::dvec3>();
}

// dielectric at ior = 1 (no interface) and L = -V: the guard takes c = 1e-18, g^2 = c^2 (a
// normal float), g = c, r = 0 and F = 0 in both precisions: the value of F at ior = 1 for every
// c > 0 (no interface reflects nothing; Cook & Torrance 1982's formula with g = c). With the
// earlier floor 1e-30, c^2 underflowed in float only and float said 1 where double said 0.
TEST(TermGuard, dielectric_index_match_at_opposite_directions) {
    const glm::vec3 l32(0.6f, 0, 0.8f);
    const glm::dvec3 l64(0.6, 0, 0.8);
    const float f32 = facet::f32::term_dielectric(degenerate<facet::Geometry>(l32, -l32), 1.0f);
    const double f64 = facet::f64::term_dielectric(degenerate<facet::GeometryD>(l64, -l64), 1.0);
    EXPECT_EQ(f32, 0.0f);
    EXPECT_EQ(f64, 0.0);
}

// The generated parameter tables: model_x(g) and model_x(g, model_x_params{}) evaluate the model
// at the defaults its declaration gives. Expected: the same model called with those defaults
// spelled out, as templates/terms/models.facet writes them (standard: base_color (0.8, 0.8,
// 0.8), metallic 0, roughness 0.5; cook_torrance_beckmann: albedo 0.8, f0 0.04, roughness 0.5).
TEST(GeneratedParams, DefaultsAreTheDeclaredOnes) {
    const float s = 0.6f, c = 0.8f;
    facet::Geometry g{{0, 0, 1}, {s, 0, c}, {-0.28f, 0.0f, 0.96f}, {1, 0, 0}};
    const glm::vec3 want = facet::f32::model_standard(g, glm::vec3(0.8f), 0.0f, 0.5f);
    const glm::vec3 got = facet::f32::model_standard(g);
    EXPECT_EQ(got.x, want.x);
    EXPECT_EQ(got.y, want.y);
    EXPECT_EQ(got.z, want.z);
    facet::f32::model_standard_params p;
    EXPECT_EQ(p.roughness, 0.5f);
    p.metallic = 1.0f;
    const glm::vec3 metal = facet::f32::model_standard(g, p);
    EXPECT_EQ(metal.x, facet::f32::model_standard(g, glm::vec3(0.8f), 1.0f, 0.5f).x);
    EXPECT_NE(metal.x, want.x);
    const glm::vec3 ct = facet::f32::model_cook_torrance_beckmann(g);
    EXPECT_EQ(
        ct.x,
        facet::f32::model_cook_torrance_beckmann(g, glm::vec3(0.8f), glm::vec3(0.04f), 0.5f).x);
    facet::GeometryD gd{{0, 0, 1}, {0.6, 0, 0.8}, {-0.28, 0.0, 0.96}, {1, 0, 0}};
    EXPECT_EQ(facet::f64::model_standard(gd).y,
              facet::f64::model_standard(gd, glm::dvec3(0.8), 0.0, 0.5).y);
}
