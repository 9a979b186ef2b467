// The energy lab (issue 4): white-furnace albedo with its quadrature error, the seed's
// normalization identities, D normalization, reciprocity, non-negativity, and the
// approximation errors against independent checks. Each expected value names its source.
#include "facet/lab/energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "facet/program.h"

using namespace facet::energy;

namespace {

constexpr double kPi = 3.14159265358979323846;

const Library& lib() {
    static std::unique_ptr<Library> l = Library::standard();
    return *l;
}

// The test's own view angles (the report uses 20): enough to see the grazing behaviour.
const std::vector<double> kThetas = {0, 30, 60, 80, 89};

const std::vector<EnergyCase>& cases() {
    static std::vector<EnergyCase> c = standardEnergyCases(lib());
    return c;
}

const EnergyResult& result(const std::string& name) {
    static std::map<std::string, EnergyResult> done;
    auto it = done.find(name);
    if (it != done.end()) return it->second;
    for (const EnergyCase& c : cases())
        if (c.name == name)
            return done[name] = runEnergyCase(lib(), c, kThetas, QuadratureOptions{});
    ADD_FAILURE() << "no energy case " << name;
    static EnergyResult none;
    return none;
}

Brdf single(const std::string& name, const std::map<std::string, double>& set) {
    const facet::Function* fn = lib().find(name);
    EXPECT_NE(fn, nullptr) << name;
    Factor f{fn, defaultsOf(*fn)};
    for (auto& [k, v] : set) EXPECT_TRUE(setParam(*fn, f.params, k, v)) << name << "." << k;
    Brdf b;
    b.name = name;
    b.factors = {f};
    return b;
}

double albedo(const std::string& name, const std::map<std::string, double>& set, Lobe lobe,
              double theta_deg, double* err) {
    return directionalAlbedo(lib(), single(name, set), lobe, theta_deg * kPi / 180,
                             QuadratureOptions{}, err);
}

// The test's own Fresnel equations (amplitude coefficients rs, rp; Born & Wolf, Principles of
// Optics, 1.5.2), written here independently of the library and of references.cpp.
double fresnelGlass(double ci, double eta) {
    const double st = std::sqrt(1 - ci * ci) / eta;
    const double ct = std::sqrt(1 - st * st);
    const double rs = (ci - eta * ct) / (ci + eta * ct), rp = (ct - eta * ci) / (ct + eta * ci);
    return (rs * rs + rp * rp) / 2;
}

double termAt(const std::string& name, const std::vector<double>& params, Vec3 L, Vec3 V,
              int lane = 0) {
    const facet::Function* fn = lib().find(name);
    Brdf b;
    b.name = name;
    b.factors = {Factor{fn, params}};
    double out[3];
    evaluateBrdf(lib(), b, 1, &L, &V, out);
    return out[lane];
}

Vec3 dir(double cos_theta, double phi) {
    const double s = std::sqrt(1 - cos_theta * cos_theta);
    return {s * std::cos(phi), s * std::sin(phi), cos_theta};
}

// The directional albedo of the qualitative Oren-Nayar model (TERMS.md; albedo 1):
//   E(theta_v) = integral over the hemisphere of f cos theta_l, f = (A + B max(0, LoV - NoL NoV)
//   / max(NoL, NoV)) / pi, A = 1 - 0.5 s^2 / (s^2 + 0.33), B = 0.45 s^2 / (s^2 + 0.09).
// With LoV - NoL NoV = sin_l sin_v cos(phi), the phi integral of max(0, cos phi) is 2, so
//   E = A + (2 B / pi) sin_v * integral_0^1 mu sqrt(1 - mu^2) / max(mu, mu_v) dmu,
// which splits at mu = mu_v into two smooth pieces, each integrated in t with mu = sin(t) (no
// square-root endpoint singularity) by the composite midpoint rule at 4000 and 8000 points
// with Richardson extrapolation (error well below 1e-9).
double orenNayarAlbedo(double sigma, double theta_v_deg) {
    const double s2 = sigma * sigma, A = 1 - 0.5 * s2 / (s2 + 0.33), B = 0.45 * s2 / (s2 + 0.09);
    const double tv = theta_v_deg * kPi / 180, mv = std::cos(tv), sv = std::sin(tv);
    auto piece = [&](double t0, double t1) {
        auto mid = [&](int n) {
            double sum = 0, h = (t1 - t0) / n;
            for (int i = 0; i < n; ++i) {
                const double t = t0 + (i + 0.5) * h, mu = std::sin(t);
                sum += mu * std::cos(t) / std::max(mu, mv) * std::cos(t);
            }
            return sum * h;
        };
        const double a = mid(4000), b = mid(8000);
        return b + (b - a) / 3;
    };
    const double tsplit = std::asin(std::min(mv, 1.0));
    const double integral = piece(0, tsplit) + piece(tsplit, kPi / 2);
    return A + 2 * B / kPi * sv * integral;
}

}  // namespace

// ∫ D(h) NoH dω_h = 1 for every D (Walter et al. 2007, eq. 4: the projected microfacet area
// equals the macro-surface's).
TEST(EnergyLab, DistributionsAreNormalized) {
    const auto d = dNormalizationChecks(lib(), QuadratureOptions{});
    ASSERT_GE(d.size(), 30u);
    std::set<std::string> names;
    for (const DNormalization& x : d) {
        names.insert(x.d);
        EXPECT_LT(x.error, 1e-6) << x.d << " "
                                 << x.value;  // anisotropic GGX: ~9e-7 (phi resolution)
        EXPECT_NEAR(x.integral, 1.0, 1e-9 + 4 * x.error)
            << x.d << " " << x.param << " = " << x.value;
    }
    EXPECT_EQ(names, (std::set<std::string>{"beckmann", "blinn_phong_ndf", "ggx", "ggx_aniso"}));
}

// The quadrature itself against closed forms: Lambert's E = 1, and Lommel-Seeliger's
// E(mu) = (1 - mu ln(1 + 1/mu)) / 2 (integrate mu_l / (4 pi (mu_l + mu)) over the hemisphere).
TEST(EnergyLab, QuadratureMatchesClosedForms) {
    for (double t : {0.0, 30.0, 60.0, 85.0, 89.0}) {
        double err = 0;
        EXPECT_NEAR(albedo("lambert", {{"albedo", 1}}, Lobe(Lobe::Centre::Normal, 1), t, &err), 1.0,
                    1e-13);
        const double mu = std::cos(t * kPi / 180);
        const double ls = (1 - mu * std::log(1 + 1 / mu)) / 2;
        EXPECT_NEAR(
            albedo("lommel_seeliger", {{"albedo", 1}}, Lobe(Lobe::Centre::Normal, 1), t, &err), ls,
            1e-10)
            << t;
        EXPECT_LT(err, 1e-9);
    }
    // Unnormalized Phong at V = N: E = 2 pi / (n + 1) (integral of cos^n over the hemisphere).
    for (double n : {1.0, 10.0, 1000.0, 10000.0}) {
        double err = 0;
        const double e =
            albedo("phong", {{"n", n}}, Lobe(Lobe::Centre::Mirror, 1 / std::sqrt(n)), 0, &err);
        EXPECT_NEAR(e, 2 * kPi / (n + 1), 1e-10 * 2 * kPi / (n + 1) + 4 * err) << n;
    }
}

// The seed's factors at normal incidence, each under its own convention (TERMS.md errata):
// Phong's (n + 1)/(2 pi) without the cosine, Blinn-Phong's (n+2)(n+4)/(8 pi (2^(-n/2) + n)) with
// it; Lafortune & Willems' (n + 2)/(2 pi) with it. The approximations (n + k)/(8 pi) give the
// closed-form ratio of the factors (k = 2, 4 under-shoot for every n; k = 8 over-shoots, most
// near n = 10: 18 / (14 * 12 / 10.03125) - 1 = +7.48%).
// The closed-form ratio of the approximate factor (n + k)/(8 pi) to the exact Blinn-Phong factor
// (n+2)(n+4)/(8 pi (2^(-n/2) + n)) (derived here, independently of lobes.facet's @albedo).
double blinnPhongApproxRatio(double n, double k) {
    return (n + k) * (std::exp2(-n / 2) + n) / ((n + 2) * (n + 4));
}

TEST(EnergyLab, SeedNormalizationIdentities) {
    const std::vector<double> ns = {1, 2, 5, 10, 20, 100, 1000, 10000};
    const auto checks = normalizationChecks(lib(), ns, QuadratureOptions{}, kThetas);
    ASSERT_EQ(checks.size(), 8 * ns.size());
    for (const NormalizationCheck& c : checks) {
        EXPECT_LT(c.error, 1e-8) << c.lobe << " n " << c.n;
        EXPECT_NEAR(c.integral, c.expected, 1e-9 * c.expected + 4 * c.error)
            << c.lobe << " n " << c.n;
        // The stated E(0) (lobes.facet's @albedo) against the closed forms derived here.
        const double n = c.n;
        double want = 1;  // the exact factors, each under its convention
        if (c.lobe == "phong") want = 2 * kPi / (n + 1);
        if (c.lobe == "blinn_phong") want = 8 * kPi * (n + std::exp2(-n / 2)) / ((n + 2) * (n + 4));
        for (int k : {2, 4, 8})
            if (c.lobe == "blinn_phong_normalized_approx k=" + std::to_string(k))
                want = blinnPhongApproxRatio(n, k);
        EXPECT_NEAR(c.expected, want, 1e-13 * want) << c.lobe << " n " << n;
        if (c.lobe == "phong_normalized" || c.lobe == "modified_phong" ||
            c.lobe == "blinn_phong_normalized") {
            EXPECT_NEAR(c.integral, 1.0, 1e-9) << c.lobe << " n " << c.n;
            // Away from normal incidence the exact lobes lose energy.
            EXPECT_LE(c.max_E, 1 + 1e-9) << c.lobe << " n " << c.n;
        }
        if (c.lobe == "blinn_phong_normalized_approx k=2" ||
            c.lobe == "blinn_phong_normalized_approx k=4") {
            EXPECT_LT(c.integral, 1.0) << c.lobe << " n " << c.n;
        }
        if (c.lobe == "blinn_phong_normalized_approx k=8") {
            EXPECT_GT(c.integral, 1.0) << c.n;
        }
    }
    EXPECT_NEAR(blinnPhongApproxRatio(10, 8), 18 * 10.03125 / (12 * 14), 1e-15);
    EXPECT_NEAR(blinnPhongApproxRatio(10, 8) - 1, 0.07478, 1e-5);
    double worst = 0, at = 0;
    for (double n = 1; n <= 100; n += 0.25)
        if (blinnPhongApproxRatio(n, 8) > worst) worst = blinnPhongApproxRatio(n, 8), at = n;
    EXPECT_NEAR(at, 10, 3);
    EXPECT_LT(worst, 1.076);
}

// E <= 1 + eps for every case that claims it, each value's quadrature error stated and below
// the tolerance (1e-6); every case's error below 1e-4.
TEST(EnergyLab, ClaimedConservationHolds) {
    size_t claims = 0;
    for (const EnergyCase& c : cases()) {
        if (c.claim != Claim::Conserves) continue;
        ++claims;
        const EnergyResult& r = result(c.name);
        EXPECT_TRUE(r.error_ok) << c.name << " error " << r.max_error;
        EXPECT_LE(r.max_E, 1 + r.eps)
            << c.name << " at " << c.sweep << " = " << r.max_E_sweep << ", theta " << r.max_E_theta;
        EXPECT_GT(r.min_E, 0) << c.name;
    }
    EXPECT_GE(claims, 20u);
}

// What does not conserve, by how much (values from the closed forms or this lab's report).
TEST(EnergyLab, ReportedGainsAndLosses) {
    // Unnormalized lobes gain at n = 1: Phong 2 pi / 2 = pi, Blinn-Phong 8 pi (1 + 2^-0.5) / 15.
    EXPECT_NEAR(result("phong").max_E, kPi, 1e-9);
    EXPECT_NEAR(result("blinn_phong").max_E, 8 * kPi * (1 + std::sqrt(0.5)) / 15, 1e-9);
    // (n + 8)/(8 pi) gains 7.48% at n = 10, normal incidence (the closed-form factor ratio).
    const EnergyResult& k8 = result("blinn_phong_normalized_approx k=8");
    EXPECT_NEAR(k8.max_E, blinnPhongApproxRatio(10, 8), 1e-8);
    EXPECT_EQ(k8.max_E_sweep, 10);
    EXPECT_LE(result("blinn_phong_normalized_approx k=2").max_E, 1.0);
    EXPECT_LE(result("blinn_phong_normalized_approx k=4").max_E, 1.0);
    // Lambert plus a specular lobe without (1 - F) weighting: E(0) = 1 + the specular albedo.
    EXPECT_GT(result("standard (dielectric, base_color 1)").min_E, 1.0);
    // The qualitative Oren-Nayar model gains a little at grazing view: its largest E over the
    // case's sigma sweep and this test's view angles, by the test's own quadrature of TERMS.md's
    // formula (orenNayarAlbedo above), not by the lab's.
    const EnergyResult& on = result("oren_nayar");
    double on_max = 0;
    for (const EnergyCurve& c : on.curves)
        for (double t : kThetas) on_max = std::max(on_max, orenNayarAlbedo(c.sweep_value, t));
    EXPECT_NEAR(on.max_E, on_max, 2e-6);
    EXPECT_GT(on_max, 1.0);
    EXPECT_LE(result("ggx + kelemen").max_E, 1.0);
    EXPECT_LE(result("ggx + schlick_ggx").max_E, 1.0);
}

// A closed form for a whole microfacet BRDF: GGX with height-correlated Smith G and F = 1 at
// alpha = 1, at normal incidence. Derivation: at alpha = 1, D = 1/pi for every h, and
// Lambda(x) = (sqrt(1 + (1 - x^2)/x^2) - 1)/2 = (1/x - 1)/2, so with V = N (Lambda(1) = 0)
// G = 1/(1 + Lambda(mu_l)) = 2 mu_l/(1 + mu_l). With V = N, VoH = NoH = cos t (t the angle of
// h), mu_l = cos 2t, and dw_l = 4 VoH dw_h, so
//   E = int f mu_l dw_l = int D G / (4 mu_l) mu_l 4 cos t dw_h
//     = 2 int_0^{pi/4} (2 cos 2t / (1 + cos 2t)) cos t sin t dt = 2 int_0^{pi/4} cos 2t tan t dt
//     = 2 [sin^2 t + ln cos t]_0^{pi/4} = 1 - ln 2 = 0.30685...
// The same holds for the standard model's furnace case (metal, base_color 1: F = 1, no diffuse)
// at roughness 1 (alpha = roughness^2 = 1).
TEST(EnergyLab, GgxCorrelatedSmithAtAlphaOneIsOneMinusLn2) {
    const double expected = 1 - std::log(2.0);
    size_t found = 0;
    for (const EnergyCase& c : cases()) {
        if (c.name != "ggx + smith_ggx_correlated" && c.name != "standard (metal)") continue;
        ++found;
        double err = 0;
        const double e =
            directionalAlbedo(lib(), c.make(1.0), c.lobe(1.0), 0, QuadratureOptions{}, &err);
        EXPECT_NEAR(e, expected, 1e-9 + 4 * err) << c.name;
        EXPECT_LT(err, 1e-7) << c.name;
    }
    EXPECT_EQ(found, 2u);
}

// The quadrature's error estimate |E_2m - E_m| is honest: on a coarse rule (2 points per panel)
// it is nonzero and bounds the refined value's actual error against a fine rule (16 points,
// whose own estimate is far smaller), for GGX + correlated Smith at alpha 0.5 over view angles.
// Every integrand of the library is even in the azimuth about the plane of N, T and V (it reads
// B only squared), so a rule that evaluated one side of that plane twice would still integrate
// each of them exactly. A user's term that reads B once tells the two sides apart:
// max(L.B, 0) / pi has E = (1/pi) int_{L.B > 0} (L.B) NoL dw = (1/pi) * 2 * int_0^{pi/2}
// sin^2 t cos t dt = 2 / (3 pi) at every view angle (L.B = sin t sin phi, NoL = cos t), the
// same lobe about N; and (1 + L.B) / pi, whose odd part integrates to 0, has E = 1.
TEST(EnergyLab, QuadratureTellsTheTwoSidesOfThePlaneOfIncidenceApart) {
    auto prog = facet::loadProgramFromText("sided.facet", R"(
/// One side of the plane of incidence only.
term diffuse one_side() {
    return max(dot(L, B), 0) / PI
}
/// Leaning toward B.
term diffuse leaning() {
    return (1 + dot(L, B)) / PI
}
)");
    const auto user = Library::fromProgram(std::move(prog), false);
    for (const char* name : {"one_side", "leaning"}) {
        Brdf b;
        b.name = name;
        b.factors = {{user->find(name), {}}};
        const double want = std::string(name) == "one_side" ? 2 / (3 * kPi) : 1.0;
        for (double t : {0.0, 30.0, 75.0}) {
            double err = 0;
            const double e = directionalAlbedo(*user, b, Lobe(Lobe::Centre::Normal, 1),
                                               t * kPi / 180, QuadratureOptions{}, &err);
            EXPECT_NEAR(e, want, 1e-9 + 4 * err) << name << " at " << t;
        }
    }
}

TEST(EnergyLab, QuadratureErrorEstimateBoundsTheActualError) {
    const EnergyCase* ggx = nullptr;
    for (const EnergyCase& c : cases())
        if (c.name == "ggx + smith_ggx_correlated") ggx = &c;
    ASSERT_NE(ggx, nullptr);
    QuadratureOptions coarse, fine;
    coarse.points = 2;
    fine.points = 16;
    for (double deg : {0.0, 45.0, 80.0}) {
        const double t = deg * kPi / 180;
        double err = 0, err_fine = 0;
        const double e = directionalAlbedo(lib(), ggx->make(0.5), ggx->lobe(0.5), t, coarse, &err);
        const double ref =
            directionalAlbedo(lib(), ggx->make(0.5), ggx->lobe(0.5), t, fine, &err_fine);
        EXPECT_GT(err, 0) << deg;
        EXPECT_LT(err_fine, 0.01 * err) << deg;
        EXPECT_LE(std::fabs(e - ref), err + err_fine) << deg;
    }
}

// Reciprocity: the only non-reciprocal functions are the Phong lobes written as BRDFs
// (max(0, VoR)^n / NoL) and the models built on them; Lommel-Seeliger is reciprocal.
TEST(EnergyLab, ReciprocityAndNonNegativity) {
    const auto props = functionProperties(lib());
    std::set<std::string> non;
    size_t n = 0;
    for (const FunctionProperties& p : props) {
        ++n;
        if (!p.reciprocal) non.insert(p.name);
        EXPECT_EQ(p.negative, 0u) << p.name;
        EXPECT_EQ(p.nan, 0u) << p.name;
        EXPECT_EQ(p.inf, 0u) << p.name;
        EXPECT_GE(p.min_value, 0) << p.name;
        if (p.name == "lommel_seeliger" || p.name == "moon" || p.name == "oren_nayar" ||
            p.name == "heidrich_seidel") {
            EXPECT_TRUE(p.reciprocal) << p.name << " " << p.max_rel_asymmetry;
        }
    }
    EXPECT_EQ(n, lib().functions().size());
    for (const char* name :
         {"phong", "phong_normalized", "lambert_phong", "lambert_phong_normalized"})
        EXPECT_EQ(non.count(name), 1u) << name;
    for (const std::string& name : non)  // and nothing else (their unguarded variants aside)
        EXPECT_TRUE(name.rfind("phong", 0) == 0 || name.rfind("lambert_phong", 0) == 0) << name;
    for (const FunctionProperties& p : props)
        if (non.count(p.name)) {
            EXPECT_GT(p.max_rel_asymmetry, 0.1) << p.name;  // NoL / NoV, not rounding
        }
}

// Physical references: the library's exact Fresnel against the test's own equations, Schlick
// at normal incidence equal to f0, Schlick's error for glass (ior 1.5) recomputed here from the
// test's own Fresnel equations (0.0357 absolute, near grazing, LoH ~ 0.05),
// F82 through its anchor, the G approximations' errors against an independent Lambda.
TEST(EnergyLab, ApproximationErrorsMatchIndependentChecks) {
    const auto errs = approximationErrors(lib());
    auto row = [&](const std::string& a,
                   const std::string& domain_prefix) -> const ApproximationError& {
        for (const ApproximationError& e : errs)
            if (e.approximation == a && e.domain.rfind(domain_prefix, 0) == 0) return e;
        ADD_FAILURE() << "no row " << a << " / " << domain_prefix;
        static ApproximationError none;
        return none;
    };
    // The references are exact: to rounding against independent complex Snell's law.
    EXPECT_LT(row("dielectric(ior) (library)", "").max_abs, 1e-14);
    EXPECT_LT(row("conductor(n, k) (library)", "").max_abs, 1e-13);
    for (double ior : {1.33, 1.5, 2.4})
        for (double c : {0.05, 0.3, 0.7, 1.0})
            EXPECT_NEAR(termAt("dielectric", {ior}, dir(c, 0), {-std::sqrt(1 - c * c), 0, c}),
                        fresnelGlass(c, ior), 1e-15);

    // Schlick at normal incidence is f0 exactly (Schlick 1994, eq. 24 at cos = 1).
    for (double f0 : {0.02, 0.04, 0.5, 0.9})
        EXPECT_EQ(termAt("schlick", {f0, f0, f0}, {0, 0, 1}, {0, 0, 1}), f0);
    // Schlick against the exact dielectric for glass: recompute the max over a fine grid here.
    const double f0 = 0.04;  // ((1.5 - 1) / (1.5 + 1))^2
    double worst = 0;
    for (int i = 1; i <= 20000; ++i) {
        const double c = i / 20000.0;
        worst =
            std::max(worst, std::fabs(f0 + (1 - f0) * std::pow(1 - c, 5) - fresnelGlass(c, 1.5)));
    }
    const ApproximationError& glass = row("schlick(f0)", "ior = 1.50");
    EXPECT_NEAR(glass.max_abs, worst, 2e-4);  // the report's 257-point grid against 20000 points
    EXPECT_GT(glass.max_abs, 0.03);
    EXPECT_LT(glass.max_abs, 0.04);
    EXPECT_LT(glass.rms_abs, glass.max_abs);
    EXPECT_GE(glass.rounding_max_abs, 0);
    EXPECT_LT(glass.rounding_max_abs, 1e-6);  // float rounding, far below the approximation error

    // F82: through f0 at cos = 1 and through the exact conductor's value at cos = 1/7 (Hoffman
    // 2019: the F82 anchor), for gold's red channel.
    const Metal& au = metals()[0];
    const double au_f0 = fresnelConductorExact(1, au.n[0], au.k[0]);
    const double au_f82 = fresnelConductorExact(1.0 / 7, au.n[0], au.k[0]);
    const double c7 = 1.0 / 7, s7 = std::sqrt(1 - c7 * c7);
    EXPECT_NEAR(
        termAt("f82", {au_f0, au_f0, au_f0, au_f82, au_f82, au_f82}, {s7, 0, c7}, {-s7, 0, c7}),
        au_f82, 1e-15);
    EXPECT_NEAR(termAt("f82", {au_f0, au_f0, au_f0, au_f82, au_f82, au_f82}, {0, 0, 1}, {0, 0, 1}),
                au_f0, 1e-15);
    // Gold's red f0 (Tungsten's n, k): ((n-1)^2 + k^2) / ((n+1)^2 + k^2).
    const double n = au.n[0], k = au.k[0];
    EXPECT_NEAR(au_f0, ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k), 1e-15);
    EXPECT_GT(au_f0, 0.9);
    // F82 is exact at its anchors, so it beats Schlick on every metal.
    for (const Metal& m : metals())
        EXPECT_LT(row("f82(f0, f82)", m.name).max_abs, row("schlick(f0)", m.name).max_abs)
            << m.name;

    // Smith: the library's exact G against Lambda written here (Heitz 2014, eqs. 72 and 86).
    for (double alpha : {0.05, 0.3, 1.0})
        for (double ml : {0.01, 0.3, 0.9})
            for (double mv : {0.02, 0.5, 0.99}) {
                auto lg = [&](double x) {
                    return (std::sqrt(1 + alpha * alpha * (1 - x * x) / (x * x)) - 1) / 2;
                };
                auto lb = [&](double x) {
                    const double a = x / (alpha * std::sqrt(1 - x * x));
                    return (std::erf(a) - 1) / 2 + std::exp(-a * a) / (2 * a * std::sqrt(kPi));
                };
                const Vec3 L = dir(ml, 0), V = dir(mv, 2.0);
                EXPECT_NEAR(termAt("smith_ggx_correlated", {alpha}, L, V),
                            1 / (1 + lg(ml) + lg(mv)), 1e-14);
                EXPECT_NEAR(termAt("smith_beckmann", {alpha}, L, V), 1 / (1 + lb(ml) + lb(mv)),
                            1e-13);
            }
    // The separable form never exceeds the correlated one (Heitz 2014, sec. 6): its error is
    // one-signed, and the report's max is the max of (correlated - separable) on its grid.
    double sep = 0;
    for (int ia = 0; ia < 20; ++ia)
        for (int i = 0; i < 48; ++i)
            for (int j = 0; j < 48; ++j) {
                const double alpha = (ia + 0.5) / 20, ml = (i + 0.5) / 48, mv = (j + 0.5) / 48,
                             a2 = alpha * alpha;
                auto g1 = [&](double x) { return 2 * x / (x + std::sqrt(a2 + (1 - a2) * x * x)); };
                auto lg = [&](double x) {
                    return (std::sqrt(1 + a2 * (1 - x * x) / (x * x)) - 1) / 2;
                };
                const double d = 1 / (1 + lg(ml) + lg(mv)) - g1(ml) * g1(mv);
                EXPECT_GE(d, -1e-15);
                sep = std::max(sep, d);
            }
    EXPECT_NEAR(row("smith_ggx", "").max_abs, sep, 1e-12);
    // The approximate Blinn-Phong factors: their relative error is the closed-form ratio - 1.
    EXPECT_NEAR(row("blinn_phong_normalized_approx k=8", "").max_rel,
                blinnPhongApproxRatio(10, 8) - 1, 2e-3);
    for (const ApproximationError& e : errs) {
        EXPECT_GT(e.samples, 0u) << e.approximation;
        EXPECT_LE(e.rms_abs, e.max_abs + 1e-300) << e.approximation;
    }
}

// A user's Fresnel terms get the references a library term gets, from their roles alone: an
// exact conductor of their own (@role(ior) n, @role(extinction) k: pbrt's closed form, written
// here) is checked against complex Snell's law, and an F of two reflectances, one taken at
// LoH = 1/2 (@role(reflectance, at = 0.5)), is fitted to it per metal with fh = the exact F at
// 1/2. The expected error is recomputed here over the report's grid (midpoints of 256 cells of
// LoH and 1) from the independent fresnelConductorExact: the term returns fh, so its error is
// |F(1/2) - F(LoH)|. Fitting fh at normal incidence instead would be off by F(1) - F(1/2).
// A user's file names the library's exact terms as its references: its Schlick, written as
// the library's, is compared with the library's exact dielectric (@approximates) and fitted to
// its exact conductor (roles), row for row the figures the library's own Schlick gets.
TEST(EnergyLab, AUsersApproximationIsComparedWithTheLibrarysReferences) {
    auto prog = facet::loadProgramFromText("mine.facet", R"(
/// A user's Schlick.
@approximates(dielectric)
term F my_schlick(@role(reflectance) f0: rgb in [0, 1]) {
    return f0 + (1 - f0) * pow(1 - clamp(LoH, 0, 1), 5)
}
)");
    const auto user = Library::fromProgram(std::move(prog), false);
    const auto mine = approximationErrors(*user, &lib());
    const auto theirs = approximationErrors(lib());
    size_t matched = 0;
    for (const ApproximationError& e : mine) {
        EXPECT_EQ(e.approximation, "my_schlick(f0)");
        for (const ApproximationError& t : theirs)
            if (t.approximation == "schlick(f0)" && t.reference == e.reference &&
                t.domain == e.domain) {
                EXPECT_EQ(e.max_abs, t.max_abs) << e.domain;
                EXPECT_EQ(e.samples, t.samples) << e.domain;
                ++matched;
            }
    }
    // Five single iors and the ior sweep against dielectric(ior), four metals against
    // conductor(n, k).
    EXPECT_EQ(mine.size(), 6 + metals().size());
    EXPECT_EQ(matched, mine.size());
    EXPECT_TRUE(approximationErrors(*user).empty());  // without the library: nothing to name
}

TEST(EnergyLab, AUsersFresnelTermsAreComparedByTheirRoles) {
    auto prog = facet::loadProgramFromText("mine.facet", R"(
/// A user's exact conductor (pbrt-v3, FrConductor).
term F my_conductor(@role(ior) n: rgb in [0.1, 3], @role(extinction) k: rgb in [0, 5]) {
    let c = LoH
    let c2 = c * c
    let s2 = 1 - c2
    let t0 = n * n - k * k - s2
    let a2b2 = sqrt(t0 * t0 + 4 * n * n * k * k)
    let a = sqrt(0.5 * (a2b2 + t0))
    let rs = (a2b2 + c2 - 2 * a * c) / (a2b2 + c2 + 2 * a * c)
    let t3 = c2 * a2b2 + s2 * s2
    let rp = rs * (t3 - 2 * a * c * s2) / (t3 + 2 * a * c * s2)
    return 0.5 * (rp + rs)
}

/// The reflectance at LoH = 1/2, everywhere.
term F my_half(@role(reflectance) f0: rgb in [0, 1], @role(reflectance, at = 0.5) fh: rgb in [0, 1]) {
    return fh + 0 * f0
}
)");
    const auto user = Library::fromProgram(std::move(prog), false);
    const auto errs = approximationErrors(*user);
    auto rows = [&](const std::string& a, const std::string& r) {
        std::vector<const ApproximationError*> out;
        for (const ApproximationError& e : errs)
            if (e.approximation == a && e.reference == r) out.push_back(&e);
        return out;
    };
    const auto exact = rows("my_conductor(n, k) (library)",
                            "Fresnel equations (independent, complex Snell's law)");
    ASSERT_EQ(exact.size(), 1u);
    EXPECT_LT(exact[0]->max_abs, 1e-12);  // the textbook form cancels a little for silver
    const auto fits = rows("my_half(f0, fh)", "my_conductor(n, k)");
    ASSERT_EQ(fits.size(), metals().size());
    for (size_t i = 0; i < metals().size(); ++i) {
        const Metal& m = metals()[i];
        EXPECT_EQ(fits[i]->domain.rfind(m.name, 0), 0u) << fits[i]->domain;
        double worst = 0;
        for (int ch = 0; ch < 3; ++ch) {
            const double fh = fresnelConductorExact(0.5, m.n[ch], m.k[ch]);
            for (int j = 0; j <= 256; ++j) {
                const double c = j < 256 ? (j + 0.5) / 256 : 1.0;
                worst = std::max(worst, std::fabs(fh - fresnelConductorExact(c, m.n[ch], m.k[ch])));
            }
        }
        EXPECT_NEAR(fits[i]->max_abs, worst, 1e-12) << m.name;
    }
    // Nothing else: neither term approximates a dielectric.
    EXPECT_EQ(errs.size(), 1 + metals().size());
}

// The compiled double batch and the IR interpreter agree (the same IR, the same operations).
TEST(EnergyLab, CompiledAndInterpretedAgree) {
    auto interp = Library::standard();
    interp->setInterpretOnly(true);
    std::vector<Vec3> L, V;
    for (double cl : {0.01, 0.4, 0.9})
        for (double cv : {0.05, 0.6, 1.0})
            for (double p : {0.0, 1.0, 2.5}) L.push_back(dir(cl, 0)), V.push_back(dir(cv, p));
    size_t compiled = 0;
    for (const facet::Function& fn : lib().functions()) {
        if (lib().compiled(fn)) ++compiled;
        const facet::Function* other = interp->find(fn.name);
        ASSERT_NE(other, nullptr);
        EXPECT_FALSE(interp->compiled(*other));
        Brdf a, b;
        a.factors = {Factor{&fn, defaultsOf(fn)}};
        b.factors = {Factor{other, defaultsOf(*other)}};
        std::vector<double> oa(3 * L.size()), ob(3 * L.size());
        evaluateBrdf(lib(), a, L.size(), L.data(), V.data(), oa.data());
        evaluateBrdf(*interp, b, L.size(), L.data(), V.data(), ob.data());
        for (size_t i = 0; i < oa.size(); ++i)
            EXPECT_NEAR(oa[i], ob[i], 1e-13 * std::fabs(ob[i]) + 1e-300)
                << fn.name << " sample " << i / 3;
    }
    EXPECT_EQ(compiled, lib().functions().size());  // the whole standard library runs compiled
}

TEST(EnergyLab, SvgChartHasAxesTicksLabelsAndLegend) {
    SvgChart c;
    c.title = "t<1>";
    c.x_label = "x";
    c.y_label = "y";
    c.x_min = 0, c.x_max = 90;
    c.series = {{"a", {0, 45, 90}, {1, 0.5, 0.2}}, {"b", {0, 90}, {0.9, 1.1}}};
    const std::string s = svgLineChart(c);
    EXPECT_EQ(s.rfind("<svg", 0), 0u);
    EXPECT_NE(s.find("t&lt;1&gt;"), std::string::npos);
    EXPECT_EQ(std::count(s.begin(), s.end(), '\n') > 20, true);
    size_t polylines = 0;
    for (size_t p = s.find("<polyline"); p != std::string::npos; p = s.find("<polyline", p + 1))
        ++polylines;
    EXPECT_EQ(polylines, 2u);
    EXPECT_NE(s.find(">90<"), std::string::npos);              // an x tick label
    EXPECT_NE(s.find("stroke-dasharray"), std::string::npos);  // the E = 1 line
}

// The full report in a CI-sized form: Markdown, JSON and one SVG per plotted case, from every
// analysis, with fewer view angles and exponents than `facet lab` (this replaces the coarse
// WritesReport run and the DISABLED full one; FACET_ENERGY_FULL=1 runs the full sizes, about a
// minute). Asserted: every model of the library has its cases, every claim is checked (a case that
// claims conservation conserves within its stated quadrature error), every section and case is in
// the Markdown and JSON. Writes to $FACET_ENERGY_REPORT_DIR (default: the test temp folder).
TEST(EnergyLab, WriteFullReport) {
    const char* d = std::getenv("FACET_ENERGY_REPORT_DIR");
    const std::string dir = d ? d : ::testing::TempDir() + "facet-energy-full";
    EnergyLabOptions o;
    if (!std::getenv("FACET_ENERGY_FULL")) {
        o.theta_deg = {0, 60, 85};
        o.exponents = {1, 10};
    }
    const EnergyReport r = runEnergyLab(lib(), o);
    std::string error;
    ASSERT_TRUE(writeEnergyReport(r, dir, &error)) << error;
    // Every case of the standard set ran, with every view angle.
    std::set<std::string> names;
    for (const EnergyResult& e : r.energy) {
        names.insert(e.name);
        EXPECT_EQ(e.theta_deg, o.theta_deg) << e.name;
        ASSERT_FALSE(e.curves.empty()) << e.name;
        for (const EnergyCurve& c : e.curves) EXPECT_EQ(c.E.size(), o.theta_deg.size()) << e.name;
    }
    for (const EnergyCase& c : cases()) EXPECT_EQ(names.count(c.name), 1u) << c.name;
    // Every model of the library is present (its furnace case and its defaults).
    size_t models = 0;
    for (const facet::Function& fn : lib().functions())
        if (fn.kind == facet::Function::Kind::Model) {
            ++models;
            EXPECT_EQ(names.count(fn.name + " (defaults)"), 1u) << fn.name;
        }
    EXPECT_GE(models, 15u);
    // Every claim checked.
    size_t conserves = 0;
    for (const EnergyResult& e : r.energy) {
        EXPECT_TRUE(e.error_ok) << e.name << " " << e.max_error;
        if (e.claim == Claim::Conserves) {
            ++conserves;
            EXPECT_TRUE(e.conserves) << e.name << " " << e.max_E;
            EXPECT_LE(e.max_E, 1 + e.eps) << e.name;
        }
        EXPECT_EQ(e.conserves, e.max_E <= 1 + e.eps) << e.name;
    }
    EXPECT_GE(conserves, 20u);
    for (const NormalizationCheck& c : r.normalization)
        EXPECT_NEAR(c.integral, c.expected, 1e-9 * c.expected + 4 * c.error)
            << c.lobe << " " << c.n;
    EXPECT_EQ(r.normalization.size(), 8 * o.exponents.size());
    EXPECT_GE(r.d_normalization.size(), 30u);
    for (const DNormalization& x : r.d_normalization)
        EXPECT_NEAR(x.integral, 1.0, 1e-9 + 4 * x.error);
    EXPECT_EQ(r.properties.size(), lib().functions().size());
    EXPECT_FALSE(r.approximations.empty());
    // The written report holds all of it.
    std::ifstream md(dir + "/energy.md"), js(dir + "/energy.json");
    ASSERT_TRUE(md.good() && js.good());
    std::stringstream ms;
    ms << md.rdbuf();
    for (const char* section : {"## White-furnace directional albedo", "**Not reciprocal:**"})
        EXPECT_NE(ms.str().find(section), std::string::npos) << section;
    for (const EnergyResult& e : r.energy)
        EXPECT_NE(ms.str().find(e.name), std::string::npos) << e.name;
    const nlohmann::json j = nlohmann::json::parse(js);
    ASSERT_EQ(j["energy"].size(), r.energy.size());
    // One SVG per plotted case.
    size_t svgs = 0;
    for (const auto& e : j["energy"])
        if (e.contains("svg")) {
            ++svgs;
            std::ifstream f(dir + "/" + e["svg"].get<std::string>());
            std::stringstream s;
            s << f.rdbuf();
            EXPECT_EQ(s.str().rfind("<svg", 0), 0u) << e["svg"];
            EXPECT_NE(s.str().find("view angle theta_v (degrees)"), std::string::npos);
        }
    EXPECT_GE(svgs, 40u);
    std::printf("wrote %s in %.1f s\n", dir.c_str(), r.seconds);
}
