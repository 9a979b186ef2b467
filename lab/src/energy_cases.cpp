// The energy lab's cases: every standard model in a white-furnace configuration and at its
// defaults, the diffuse and lobe terms alone, every D x G combination; the seed's
// normalization identities and the D normalization.
#include <cmath>
#include <map>
#include <stdexcept>

#include "facet/lab/energy.h"

namespace facet::energy {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

const std::vector<double> kExponents = {1, 2, 5, 10, 20, 50, 100, 1000, 10000};
const std::vector<double> kAlphas = {0.002, 0.01, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1};
const std::vector<double> kRoughness = {0.045, 0.1, 0.2, 0.35, 0.5, 0.75, 1};
const std::vector<double> kSigmas = {0, 0.2, 0.35, 0.5, 0.8, 1.2, 1.5707963};

const Function& need(const Library& lib, const std::string& name) {
    const Function* f = lib.find(name);
    if (!f) throw std::runtime_error("energy lab: the library has no function '" + name + "'");
    return *f;
}

Factor factor(const Library& lib, const std::string& name,
              const std::map<std::string, double>& set = {}) {
    Factor f;
    f.fn = &need(lib, name);
    f.params = defaultsOf(*f.fn);
    for (auto& [k, v] : set)
        if (!setParam(*f.fn, f.params, k, v))
            throw std::runtime_error("energy lab: " + name + " has no parameter '" + k + "'");
    return f;
}

Brdf single(const Library& lib, const std::string& name,
            const std::map<std::string, double>& set = {}) {
    Brdf b;
    b.name = name;
    b.factors = {factor(lib, name, set)};
    return b;
}

/// A G term's factor: its visibility form where it has one (no division), else G itself.
void addG(const Library& lib, Brdf& b, const std::string& g, double alpha) {
    const Function& gf = need(lib, g);
    std::map<std::string, double> set;
    if (!gf.params.empty()) set["alpha"] = alpha;
    if (lib.find(g + "_vis")) {
        b.factors.push_back(factor(lib, g + "_vis", set));
    } else {
        b.factors.push_back(factor(lib, g, set));
        b.divide_by_4_nol_nov = true;
    }
}

double widthOf(const std::string& sweep, double v) {
    if (sweep == "n") return std::min(1.0, 1 / std::sqrt(v));
    if (sweep == "alpha") return std::max(v, 1e-4);
    if (sweep == "roughness") return std::max(v * v, 1e-4);
    return 1;
}

std::vector<double> sweepValues(const std::string& sweep) {
    if (sweep == "n") return kExponents;
    if (sweep == "alpha") return kAlphas;
    if (sweep == "roughness") return kRoughness;
    if (sweep == "sigma") return kSigmas;
    return {0};
}

EnergyCase makeCase(std::string name, std::string group, std::string sweep, Claim claim,
                    std::string why, std::function<Brdf(double)> make, Lobe::Centre centre) {
    EnergyCase c;
    c.name = std::move(name);
    c.group = std::move(group);
    c.sweep = sweep;
    c.sweep_values = sweepValues(sweep);
    c.claim = claim;
    c.why = std::move(why);
    c.make = std::move(make);
    c.lobe = [sweep, centre](double v) { return Lobe{centre, widthOf(sweep, v)}; };
    return c;
}

// How each standard model is put in the furnace: its specular lobe alone with colour 1 (or its
// diffuse lobe with albedo 1), the parameter it sweeps, its lobe's centre, and its claim.
struct ModelSpec {
    std::map<std::string, double> furnace;
    std::string sweep;
    Lobe::Centre centre;
    Claim claim;
    std::string why;
};

const std::map<std::string, ModelSpec>& modelSpecs() {
    using C = Lobe::Centre;
    static const std::map<std::string, ModelSpec> m = {
        {"lambert_diffuse",
         {{{"albedo", 1}}, "", C::Normal, Claim::Conserves, "Lambert: E = albedo exactly"}},
        {"lambert_phong",
         {{{"albedo", 0}, {"ks", 1}},
          "n",
          C::Mirror,
          Claim::None,
          "unnormalized Phong lobe: E(0) = 2 pi / (n + 1)"}},
        {"lambert_blinn_phong",
         {{{"albedo", 0}, {"ks", 1}},
          "n",
          C::HalfVector,
          Claim::None,
          "unnormalized Blinn-Phong lobe: E(0) = 8 pi (n + 2^(-n/2)) / ((n + 2)(n + 4))"}},
        {"lambert_phong_normalized",
         {{{"albedo", 0}, {"ks", 1}},
          "n",
          C::Mirror,
          Claim::Conserves,
          "(n + 1)/(2 pi) normalizes the lobe without the cosine; f NoL is the normalized lobe"}},
        {"lambert_blinn_phong_normalized",
         {{{"albedo", 0}, {"ks", 1}},
          "n",
          C::HalfVector,
          Claim::Conserves,
          "exact factor: E(0) = 1 with the cosine (Giesen 2009)"}},
        {"lambert_blinn_phong_normalized_approx2",
         {{{"albedo", 0}, {"ks", 1}},
          "n",
          C::HalfVector,
          Claim::Approximation,
          "factor (n + 2)/(8 pi)"}},
        {"lambert_blinn_phong_normalized_approx4",
         {{{"albedo", 0}, {"ks", 1}},
          "n",
          C::HalfVector,
          Claim::Approximation,
          "factor (n + 4)/(8 pi)"}},
        {"lambert_blinn_phong_normalized_approx8",
         {{{"albedo", 0}, {"ks", 1}},
          "n",
          C::HalfVector,
          Claim::Approximation,
          "factor (n + 8)/(8 pi)"}},
        {"heidrich_seidel_aniso",
         {{{"albedo", 0}, {"ks", 1}},
          "n",
          C::TangentCone,
          Claim::None,
          "unnormalized strand lobe"}},
        {"cook_torrance_beckmann",
         {{{"albedo", 0}, {"f0", 1}},
          "roughness",
          C::HalfVector,
          Claim::Conserves,
          "V-cavity G with a normalized D (Heitz 2014): single scattering, E <= 1"}},
        {"blinn_phong_fudge",
         {{{"albedo", 0}},
          "n",
          C::HalfVector,
          Claim::Conserves,
          "0.2 x the exact normalized Blinn-Phong"}},
        {"blinn_phong_schlick",
         {{{"albedo", 0}, {"f0", 1}},
          "n",
          C::HalfVector,
          Claim::Conserves,
          "exact normalized Blinn-Phong, F = 1 at f0 = 1"}},
        {"standard",
         {{{"base_color", 1}, {"metallic", 1}},
          "roughness",
          C::HalfVector,
          Claim::Conserves,
          "metal (f0 = 1): GGX with height-correlated Smith, single scattering, E <= 1"}},
        {"oren_nayar_diffuse",
         {{{"albedo", 1}},
          "sigma",
          C::Normal,
          Claim::Approximation,
          "the qualitative model approximates the full Oren-Nayar model (no interreflection "
          "term)"}},
        {"moon",
         {{{"albedo", 1}},
          "",
          C::Normal,
          Claim::Conserves,
          "Lommel-Seeliger: E = (1 - mu ln(1 + 1/mu)) / 2 <= 1/2, mu = cos theta_v"}},
    };
    return m;
}

std::string firstSweepParam(const Function& fn) {
    for (const char* s : {"n", "roughness", "alpha", "sigma"})
        for (const IrParam& p : fn.params)
            if (p.name == s && p.type == Type::Float) return s;
    return "";
}

}  // namespace

const char* claimName(Claim c) {
    switch (c) {
        case Claim::Conserves:
            return "conserves";
        case Claim::Approximation:
            return "approximation";
        case Claim::None:
            return "none";
    }
    return "?";
}

std::vector<double> standardThetas() {
    std::vector<double> t;
    for (int d = 0; d <= 85; d += 5) t.push_back(d);
    t.push_back(87);
    t.push_back(89);
    return t;
}

double blinnPhongApproxRatio(double n, double k) {
    return (n + k) * (std::exp2(-n / 2) + n) / ((n + 2) * (n + 4));
}

std::vector<EnergyCase> standardEnergyCases(const Library& lib) {
    using C = Lobe::Centre;
    std::vector<EnergyCase> cases;
    const Library* L = &lib;

    // Models: white-furnace configuration (claims asserted) and defaults (reported).
    for (const Function& fn : lib.functions()) {
        if (fn.kind != Function::Kind::Model) continue;
        const std::string name = fn.name;
        auto it = modelSpecs().find(name);
        std::string sweep = it != modelSpecs().end() ? it->second.sweep : firstSweepParam(fn);
        C centre = it != modelSpecs().end() ? it->second.centre : C::HalfVector;
        if (it != modelSpecs().end()) {
            const ModelSpec& s = it->second;
            std::string label = name == "standard" ? "standard (metal)" : name;
            cases.push_back(makeCase(
                label, "model", sweep, s.claim, s.why,
                [L, name, s](double v) {
                    auto set = s.furnace;
                    if (!s.sweep.empty()) set[s.sweep] = v;
                    return single(*L, name, set);
                },
                centre));
            if (name == "standard")
                cases.push_back(makeCase(
                    "standard (dielectric, base_color 1)", "model", sweep, Claim::None,
                    "Lambert plus a specular lobe without (1 - F) weighting: the sum can exceed 1",
                    [L, name, sweep](double v) {
                        return single(*L, name, {{"base_color", 1}, {"metallic", 0}, {sweep, v}});
                    },
                    centre));
        }
        cases.push_back(makeCase(
            name + " (defaults)", "model defaults", sweep, Claim::None,
            "declared defaults; the lobes add without coupling",
            [L, name, sweep](double v) {
                std::map<std::string, double> set;
                if (!sweep.empty()) set[sweep] = v;
                return single(*L, name, set);
            },
            centre));
        if (name == "cook_torrance_beckmann")  // its G is cook_torrance: kinks across rings
            for (size_t i = cases.size() - 2; i < cases.size(); ++i) {
                auto base = cases[i].lobe;
                cases[i].lobe = [base](double v) {
                    Lobe l = base(v);
                    l.phi_kinks = halfVectorKinks("cook_torrance");
                    return l;
                };
            }
        if (it == modelSpecs().end())
            cases.back().lobe = [](double) { return Lobe(C::HalfVector, 0.05); };
    }
    if (!lib.find("lambert")) return cases;  // not the standard library: models only

    // Diffuse terms, albedo 1.
    cases.push_back(makeCase(
        "lambert", "diffuse", "", Claim::Conserves, "E = 1 exactly",
        [L](double) {
            return single(*L, "lambert", {{"albedo", 1}});
        },
        C::Normal));
    cases.push_back(makeCase(
        "lommel_seeliger", "diffuse", "", Claim::Conserves, "E = (1 - mu ln(1 + 1/mu)) / 2 <= 1/2",
        [L](double) {
            return single(*L, "lommel_seeliger", {{"albedo", 1}});
        },
        C::Normal));
    cases.push_back(makeCase(
        "oren_nayar", "diffuse", "sigma", Claim::Approximation,
        "qualitative model (no interreflection term)",
        [L](double v) {
            return single(*L, "oren_nayar", {{"albedo", 1}, {"sigma", v}});
        },
        C::Normal));

    // Lobe terms alone.
    struct LobeSpec {
        const char* name;
        double k;
        C centre;
        Claim claim;
        const char* why;
    };
    const LobeSpec lobes[] = {
        {"phong", 0, C::Mirror, Claim::None, "unnormalized: E(0) = 2 pi / (n + 1)"},
        {"phong_normalized", 0, C::Mirror, Claim::Conserves,
         "(n + 1)/(2 pi): exact without the cosine"},
        {"modified_phong", 0, C::Mirror, Claim::Conserves,
         "(n + 2)/(2 pi): exact with the cosine (Lafortune)"},
        {"blinn_phong", 0, C::HalfVector, Claim::None, "unnormalized"},
        {"blinn_phong_normalized", 0, C::HalfVector, Claim::Conserves,
         "exact factor, with the cosine"},
        {"blinn_phong_normalized_approx", 2, C::HalfVector, Claim::Approximation, "(n + 2)/(8 pi)"},
        {"blinn_phong_normalized_approx", 4, C::HalfVector, Claim::Approximation, "(n + 4)/(8 pi)"},
        {"blinn_phong_normalized_approx", 8, C::HalfVector, Claim::Approximation, "(n + 8)/(8 pi)"},
        {"heidrich_seidel", 0, C::TangentCone, Claim::None, "unnormalized strand lobe"},
    };
    for (const LobeSpec& s : lobes) {
        std::string name = s.name;
        double k = s.k;
        std::string label = k > 0 ? name + " k=" + std::to_string(static_cast<int>(k)) : name;
        cases.push_back(makeCase(
            label, "lobe", "n", s.claim, s.why,
            [L, name, k](double v) {
                std::map<std::string, double> set = {{"n", v}};
                if (k > 0) set["k"] = k;
                return single(*L, name, set);
            },
            s.centre));
    }

    // Microfacet D x G with F = 1. G takes the D's alpha (Blinn-Phong: alpha = sqrt(2/(n + 2)),
    // Walter et al. 2007; anisotropic GGX with alpha_b = alpha / 2: alpha = sqrt(alpha_t alpha_b)).
    struct DSpec {
        const char* name;
        const char* family;
    };
    const DSpec ds[] = {{"ggx", "ggx"},
                        {"beckmann", "beckmann"},
                        {"blinn_phong_ndf", "beckmann"},
                        {"ggx_aniso", "ggx"}};
    const char* generic[] = {"implicit", "cook_torrance", "kelemen", "neumann"};
    const char* ggx_family[] = {"smith_ggx_correlated", "smith_ggx", "smith_ggx_correlated_fast",
                                "schlick_ggx"};
    const char* beckmann_family[] = {"smith_beckmann", "smith_beckmann_rational",
                                     "schlick_beckmann"};
    for (const DSpec& d : ds) {
        std::vector<std::string> gs(std::begin(generic), std::end(generic));
        if (std::string(d.family) == "ggx")
            gs.insert(gs.end(), std::begin(ggx_family), std::end(ggx_family));
        else
            gs.insert(gs.end(), std::begin(beckmann_family), std::end(beckmann_family));
        const std::string dn = d.name;
        const bool exact_d = dn == "ggx" || dn == "beckmann";
        for (const std::string& g : gs) {
            Claim claim = Claim::None;
            std::string why;
            if (g == "cook_torrance") {
                claim = Claim::Conserves;
                why = "V-cavity masking is consistent with any normalized D (Heitz 2014, sec. 4)";
            } else if (exact_d && (g == "smith_ggx_correlated" || g == "smith_beckmann")) {
                claim = Claim::Conserves;
                why = "Smith with the D's own Lambda: single scattering, E <= 1";
            } else if (exact_d && g == "smith_ggx") {
                claim = Claim::Conserves;
                why = "separable Smith <= height-correlated Smith";
            } else if (g == "kelemen") {
                claim = Claim::Approximation;
                why = "approximates cook_torrance";
            } else if (exact_d && (g == "smith_ggx_correlated_fast" || g == "schlick_ggx" ||
                                   g == "schlick_beckmann" || g == "smith_beckmann_rational")) {
                claim = Claim::Approximation;
                why = "approximates the exact Smith G of its D";
            } else if (g == "implicit" || g == "neumann") {
                why = "no claim (a convenient G)";
            } else {
                why = "Smith G of another D (isotropic or Beckmann-matched by Walter's mapping)";
            }
            const bool bp = dn == "blinn_phong_ndf", aniso = dn == "ggx_aniso";
            const std::string sweep = bp ? "n" : "alpha";
            cases.push_back(makeCase(
                dn + " + " + g, "microfacet", sweep, claim, why,
                [L, dn, g, bp, aniso](double v) {
                    Brdf b;
                    b.name = dn + " + " + g;
                    double alpha = v;
                    if (bp) {
                        b.factors.push_back(factor(*L, dn, {{"n", v}}));
                        alpha = std::sqrt(2 / (v + 2));
                    } else if (aniso) {
                        b.factors.push_back(factor(*L, dn, {{"alpha_t", v}, {"alpha_b", v / 2}}));
                        alpha = v / std::sqrt(2.0);
                    } else {
                        b.factors.push_back(factor(*L, dn, {{"alpha", v}}));
                    }
                    addG(*L, b, g, alpha);
                    return b;
                },
                C::HalfVector));
            auto base = cases.back().lobe;
            cases.back().lobe = [base, g, aniso, bp](double v) {
                Lobe l = base(v);
                if (aniso) l.width = std::max(v / 2, 1e-4);
                const double alpha = bp ? std::sqrt(2 / (v + 2)) : aniso ? v / std::sqrt(2.0) : v;
                l.phi_kinks = halfVectorKinks(g, alpha);
                return l;
            };
        }
    }
    return cases;
}

EnergyResult runEnergyCase(const Library& lib, const EnergyCase& c,
                           const std::vector<double>& theta_deg, const QuadratureOptions& q) {
    EnergyResult r;
    r.name = c.name, r.group = c.group, r.sweep = c.sweep, r.why = c.why, r.claim = c.claim;
    r.theta_deg = theta_deg;
    bool first = true;
    for (double v : c.sweep_values) {
        EnergyCurve curve;
        curve.sweep_value = v;
        const Brdf b = c.make(v);
        const Lobe lobe = c.lobe(v);
        for (size_t i = 0; i < theta_deg.size(); ++i) {
            double err = 0;
            double e = directionalAlbedo(lib, b, lobe, theta_deg[i] * kDeg, q, &err);
            curve.E.push_back(e);
            curve.error.push_back(err);
            if (i == 0 || e > curve.max_E) curve.max_E = e;
            if (i == 0 || e < curve.min_E) curve.min_E = e;
            curve.max_error = std::max(curve.max_error, std::isnan(err) ? INFINITY : err);
            if (first || e > r.max_E) {
                r.max_E = e;
                r.max_E_sweep = v;
                r.max_E_theta = theta_deg[i];
            }
            if (first || e < r.min_E) r.min_E = e;
            first = false;
        }
        r.max_error = std::max(r.max_error, curve.max_error);
        r.curves.push_back(std::move(curve));
    }
    r.eps = 4 * r.max_error + 1e-12;
    r.conserves = r.max_E <= 1 + r.eps;
    r.error_ok = r.max_error <= q.tolerance;
    return r;
}

std::vector<NormalizationCheck> normalizationChecks(const Library& lib,
                                                    const std::vector<double>& exponents,
                                                    const QuadratureOptions& q,
                                                    const std::vector<double>& thetas) {
    using C = Lobe::Centre;
    struct Spec {
        const char* name;
        double k;
        C centre;
        const char* convention;
    };
    const Spec specs[] = {
        {"phong_normalized", 0, C::Mirror,
         "without the cosine: integral of (n+1)/(2pi) VoR^n dw = 1"},
        {"modified_phong", 0, C::Mirror,
         "with the cosine: integral of (n+2)/(2pi) VoR^n NoL dw = 1"},
        {"blinn_phong_normalized", 0, C::HalfVector,
         "with the cosine: integral of f NoL dw = 1 (the 2^(-n/2) term is the horizon clipping)"},
        {"blinn_phong_normalized_approx", 2, C::HalfVector, "(n+2)/(8pi) over the exact factor"},
        {"blinn_phong_normalized_approx", 4, C::HalfVector, "(n+4)/(8pi) over the exact factor"},
        {"blinn_phong_normalized_approx", 8, C::HalfVector, "(n+8)/(8pi) over the exact factor"},
        {"phong", 0, C::Mirror, "unnormalized: E(0) = 2pi/(n+1)"},
        {"blinn_phong", 0, C::HalfVector, "unnormalized: E(0) = 8pi (n + 2^(-n/2)) / ((n+2)(n+4))"},
    };
    std::vector<NormalizationCheck> out;
    for (const Spec& s : specs) {
        if (!lib.find(s.name)) continue;
        for (double n : exponents) {
            NormalizationCheck c;
            c.lobe = s.k > 0 ? std::string(s.name) + " k=" + std::to_string(static_cast<int>(s.k))
                             : s.name;
            c.convention = s.convention;
            c.n = n;
            std::map<std::string, double> set = {{"n", n}};
            if (s.k > 0) set["k"] = s.k;
            Brdf b = single(lib, s.name, set);
            Lobe lobe{s.centre, widthOf("n", n)};
            c.integral = directionalAlbedo(lib, b, lobe, 0, q, &c.error);
            if (s.k > 0)
                c.expected = blinnPhongApproxRatio(n, s.k);
            else if (std::string(s.name) == "phong")
                c.expected = 2 * kPi / (n + 1);
            else if (std::string(s.name) == "blinn_phong")
                c.expected = 8 * kPi * (n + std::exp2(-n / 2)) / ((n + 2) * (n + 4));
            c.max_E = c.integral;
            for (double t : thetas) {
                if (t == 0) continue;
                c.max_E = std::max(c.max_E, directionalAlbedo(lib, b, lobe, t * kDeg, q, nullptr));
            }
            out.push_back(c);
        }
    }
    return out;
}

std::vector<DNormalization> dNormalizationChecks(const Library& lib, const QuadratureOptions& q) {
    std::vector<DNormalization> out;
    auto one = [&](const std::string& d, const std::string& label, double v,
                   const std::map<std::string, double>& set, double width) {
        if (!lib.find(d)) return;
        DNormalization r;
        r.d = d, r.param = label, r.value = v;
        r.integral = integrateD(lib, factor(lib, d, set), width, q, &r.error);
        out.push_back(r);
    };
    for (double n : kExponents) one("blinn_phong_ndf", "n", n, {{"n", n}}, widthOf("n", n));
    for (double a : kAlphas) one("beckmann", "alpha", a, {{"alpha", a}}, a);
    for (double a : kAlphas) one("ggx", "alpha", a, {{"alpha", a}}, a);
    for (double a : kAlphas)
        one("ggx_aniso", "alpha_t (alpha_b = alpha_t / 2)", a, {{"alpha_t", a}, {"alpha_b", a / 2}},
            a / 2);
    return out;
}

}  // namespace facet::energy
