// The energy lab's cases: every standard model in a white-furnace configuration and at its
// defaults, the diffuse and lobe terms alone, every D x G combination; the seed's
// normalization identities and the D normalization.
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "facet/format.h"
#include "facet/lab/energy.h"
#include "facet/layout.h"
#include "facet/lower.h"
#include "facet/runtime/judge.h"
#include "facet/runtime/parts.h"
#include "roles.h"

namespace facet::energy {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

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

/// A G term's factor: its visibility form where it has one (no division), else G itself. A G
/// with a parameter takes it as the microfacet alpha (@pairs requires one @role(width)).
void addG(const Library& lib, Brdf& b, const std::string& g, double alpha) {
    const Function& gf = need(lib, g);
    std::vector<double> params = defaultsOf(gf);
    if (!params.empty()) params[0] = alpha;
    if (const Function* vis = lib.find(g + "_vis")) {
        b.factors.push_back({vis, params});
    } else {
        b.factors.push_back({&gf, params});
        b.divide_by_4_nol_nov = true;
    }
}

Claim claimOf(ClaimTrait c) {
    switch (c) {
        case ClaimTrait::Normalized:
        case ClaimTrait::Conserves:
            return Claim::Conserves;
        case ClaimTrait::Approximation:
            return Claim::Approximation;
        default:
            return Claim::None;
    }
}

Lobe::Centre centreOf(LobeTrait l) {
    switch (l) {
        case LobeTrait::Normal:
            return Lobe::Centre::Normal;
        case LobeTrait::Mirror:
            return Lobe::Centre::Mirror;
        case LobeTrait::TangentCone:
            return Lobe::Centre::TangentCone;
        default:
            return Lobe::Centre::HalfVector;
    }
}

/// The parameter a function's cases sweep: its first with a swept role (-1: none).
int sweepParam(const Function& fn) {
    for (size_t i = 0; i < fn.params.size(); ++i)
        if (fn.params[i].type == Type::Float && lab::sweeps(fn.params[i].role))
            return static_cast<int>(i);
    return -1;
}

/// The width-like parameters of a D: @role(width) or @role(exponent). The lab sweeps the
/// first; with several (anisotropic), the k-th takes v / 2^k (a 2:1 anisotropy), the lobe
/// width is the smallest and the G's alpha the geometric mean of their alphas.
std::vector<int> widthParams(const Function& fn) {
    std::vector<int> w;
    for (size_t i = 0; i < fn.params.size(); ++i)
        if (fn.params[i].role == Role::Width || fn.params[i].role == Role::Exponent)
            w.push_back(static_cast<int>(i));
    return w;
}
struct DSetting {
    std::vector<double> params;
    double width = 1, alpha = 1;
};
DSetting dAt(const Function& d, double v) {
    DSetting s;
    s.params = defaultsOf(d);
    const std::vector<int> w = widthParams(d);
    double log_alpha = 0;
    s.width = INFINITY;
    for (size_t k = 0; k < w.size(); ++k) {
        const IrParam& p = d.params[w[k]];
        const double x = v / std::exp2(static_cast<double>(k));
        setParam(d, s.params, p.name, x);
        s.width = std::min(s.width, lab::widthOf(p.role, x));
        log_alpha += std::log(lab::alphaOf(p.role, x));
    }
    s.alpha = w.empty() ? 1 : std::exp(log_alpha / static_cast<double>(w.size()));
    if (w.empty()) s.width = 1;
    return s;
}
std::string dParamLabel(const Function& d) {
    const std::vector<int> w = widthParams(d);
    if (w.empty()) return "";
    std::string l = d.params[w[0]].name;
    if (w.size() > 1) {
        l += " (";
        for (size_t k = 1; k < w.size(); ++k)
            l += (k > 1 ? ", " : "") + d.params[w[k]].name + " = " + d.params[w[0]].name + " / " +
                 std::to_string(1 << k);
        l += ")";
    }
    return l;
}

/// The kink curves of the G terms a model's result comes from (its origins).
std::function<std::vector<double>(double, double)> modelKinks(const Library& lib,
                                                              const Function& fn) {
    for (const Origin& o : fn.origins)
        if (const Function* t = lib.find(o.term))
            if (!t->traits.kinks.empty()) return halfVectorKinks(t->traits.kinks);
    return {};
}

bool derivedTerm(const Function& fn, const char* kind) {
    return fn.kind == Function::Kind::Term && fn.term_kind == kind &&
           fn.traits.unguarded_of.empty();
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

std::vector<EnergyCase> standardEnergyCases(const Library& lib) {
    using C = Lobe::Centre;
    std::vector<EnergyCase> cases;
    const Library* L = &lib;
    auto add = [&](std::string name, std::string group, const Function& fn, int sweep, Claim claim,
                   std::string why, std::function<Brdf(double)> make, C centre,
                   double declared_width) {
        EnergyCase c;
        c.name = std::move(name);
        c.group = std::move(group);
        const Role role = sweep >= 0 ? fn.params[sweep].role : Role::None;
        c.sweep = sweep >= 0 ? fn.params[sweep].name : "";
        c.sweep_values = lab::sweepValues(role);
        c.claim = claim;
        c.why = std::move(why);
        c.make = std::move(make);
        c.lobe = [role, centre, declared_width](double v) {
            return Lobe{centre, declared_width > 0 ? declared_width : lab::widthOf(role, v)};
        };
        cases.push_back(std::move(c));
    };
    auto singleAt = [L](const std::string& name, std::vector<std::pair<std::string, double>> set,
                        std::string sweep) {
        return [L, name, set, sweep](double v) {
            std::map<std::string, double> m(set.begin(), set.end());
            if (!sweep.empty()) m[sweep] = v;
            return single(*L, name, m);
        };
    };

    // Models: each declared white-furnace configuration (@furnace; the first carries the
    // model's @claims) and the declared defaults (reported).
    for (const Function& fn : lib.functions()) {
        if (fn.kind != Function::Kind::Model) continue;
        const Traits& tr = fn.traits;
        const int sweep = sweepParam(fn);
        const std::string sname = sweep >= 0 ? fn.params[sweep].name : "";
        const C centre = centreOf(tr.lobe);
        const size_t first = cases.size();
        for (size_t i = 0; i < tr.furnace.size(); ++i) {
            const Traits::Furnace& f = tr.furnace[i];
            add(f.label.empty() ? fn.name : fn.name + " (" + f.label + ")", "model", fn, sweep,
                i == 0 ? claimOf(tr.claim) : Claim::None, i == 0 ? tr.claim_why : f.why,
                singleAt(fn.name, f.set, sname), centre, tr.lobe_width);
        }
        add(fn.name + " (defaults)", "model defaults", fn, sweep, Claim::None,
            "declared defaults; the lobes add without coupling", singleAt(fn.name, {}, sname),
            centre, tr.lobe_width);
        if (auto kinks = modelKinks(lib, fn))
            for (size_t i = first; i < cases.size(); ++i) {
                auto base = cases[i].lobe;
                cases[i].lobe = [base, kinks](double v) {
                    Lobe l = base(v);
                    l.phi_kinks = kinks;
                    return l;
                };
            }
    }

    // Diffuse and lobe terms alone, their albedo-role parameters at 1: those with a declared
    // @claims, and each setting of an @approximates (an approximation of a normalized lobe).
    for (const char* kind : {"diffuse", "specular"})
        for (const Function& fn : lib.functions()) {
            if (!derivedTerm(fn, kind)) continue;
            const Traits& tr = fn.traits;
            const int sweep = sweepParam(fn);
            const std::string sname = sweep >= 0 ? fn.params[sweep].name : "";
            std::vector<std::pair<std::string, double>> base;
            for (const IrParam& p : fn.params)
                if (p.role == Role::Albedo) base.push_back({p.name, 1});
            const std::string group = std::string(kind) == "diffuse" ? "diffuse" : "lobe";
            if (tr.claim != ClaimTrait::None)
                add(fn.name, group, fn, sweep, claimOf(tr.claim), tr.claim_why,
                    singleAt(fn.name, base, sname), centreOf(tr.lobe), tr.lobe_width);
            if (tr.approximates.empty() || tr.claim != ClaimTrait::None) continue;
            const Function* ref = lib.find(tr.approximates);
            if (!ref) continue;
            for (const auto& [k, v] : tr.approximation_settings) {
                auto set = base;
                set.push_back({k, v});
                add(fn.name + " " + k + "=" + sigDigits(v, 6), group, fn, sweep,
                    Claim::Approximation,
                    "approximates " + tr.approximates + " (" + k + " = " + sigDigits(v, 6) + ")",
                    singleAt(fn.name, set, sname), centreOf(ref->traits.lobe), tr.lobe_width);
            }
        }

    // Microfacet D x G with F = 1, for every D that names its G terms (@pairs) and with every
    // G that takes no parameter. The G takes the D's alpha (an exponent's by Walter's mapping,
    // several widths' geometric mean). Claims follow the traits: a G claiming `conserves`
    // conserves with any normalized D; the D's own G (its first @pairs) conserves with it when
    // the D has one plain width (else Walter's mapping or an isotropic G stands between them);
    // a G `bound` by that one conserves too; an approximation of it is an approximation.
    std::vector<const Function*> generic;
    for (const Function& fn : lib.functions())
        if (derivedTerm(fn, "G") && fn.params.empty()) generic.push_back(&fn);
    for (const Function& d : lib.functions()) {
        if (!derivedTerm(d, "D") || d.traits.pairs.empty()) continue;
        const std::vector<int> w = widthParams(d);
        const bool normalized = d.traits.claim == ClaimTrait::Normalized;
        const bool exact = normalized && w.size() == 1 && d.params[w[0]].role == Role::Width;
        const std::string own = d.traits.pairs[0];
        std::vector<const Function*> gs = generic;
        for (const std::string& g : d.traits.pairs)
            if (const Function* gf = lib.find(g)) gs.push_back(gf);
        for (const Function* gp : gs) {
            const Function& gf = *gp;
            const Traits& gt = gf.traits;
            const Function* ref = gt.approximates.empty() ? nullptr : lib.find(gt.approximates);
            Claim claim = Claim::None;
            std::string why;
            if (gt.claim == ClaimTrait::Conserves && normalized) {
                claim = Claim::Conserves, why = gt.claim_why;
            } else if (exact && gf.name == own) {
                claim = Claim::Conserves;
                why = "Smith with the D's own Lambda: single scattering, E <= 1";
            } else if (exact && gt.claim == ClaimTrait::Bound && gt.approximates == own) {
                claim = Claim::Conserves, why = gt.claim_why;
            } else if (ref && ref->params.empty()) {
                claim = Claim::Approximation, why = "approximates " + gt.approximates;
            } else if (exact && gt.approximates == own) {
                claim = Claim::Approximation, why = "approximates the exact Smith G of its D";
            } else if (gf.params.empty()) {
                why = "no claim (a convenient G)";
            } else {
                why = "Smith G of another D (isotropic or Beckmann-matched by Walter's mapping)";
            }
            const std::string dn = d.name, g = gf.name, label = dn + " + " + g;
            const std::string kinks = gt.kinks;
            const int sweep = w.empty() ? -1 : w[0];
            add(
                label, "microfacet", d, sweep, claim, why,
                [L, dn, g, label](double v) {
                    const Function& df = need(*L, dn);
                    DSetting s = dAt(df, v);
                    Brdf b;
                    b.name = label;
                    b.factors.push_back({&df, s.params});
                    addG(*L, b, g, s.alpha);
                    return b;
                },
                C::HalfVector, 0);
            const Function* dp = &d;
            cases.back().lobe = [dp, kinks](double v) {
                DSetting s = dAt(*dp, v);
                Lobe l{C::HalfVector, s.width};
                if (!kinks.empty()) l.phi_kinks = halfVectorKinks(kinks, s.alpha);
                return l;
            };
        }
    }
    return cases;
}

std::vector<EnergyResult> runEnergyCases(const Library& lib, const std::vector<EnergyCase>& cases,
                                         const std::vector<double>& theta_deg,
                                         const QuadratureOptions& q) {
    // Every (case, sweep value) as a BRDF and its lobe, then every view angle of each as an
    // integral of its own, spread over the cores: a case's integrals vary a hundredfold in cost.
    struct Curve {
        Brdf brdf;
        Lobe lobe;
    };
    std::vector<Curve> curves;
    for (const EnergyCase& c : cases)
        for (double v : c.sweep_values) curves.push_back({c.make(v), c.lobe(v)});
    const size_t nt = theta_deg.size();
    std::vector<double> E(curves.size() * nt), err(curves.size() * nt, 0.0);
    rt::forEachIndex(curves.size() * nt, [&](size_t k) {
        const Curve& cv = curves[k / nt];
        E[k] = directionalAlbedo(lib, cv.brdf, cv.lobe, theta_deg[k % nt] * kDeg, q, &err[k]);
    });
    std::vector<EnergyResult> out;
    size_t at = 0;  // the first integral of the case's next curve
    for (const EnergyCase& c : cases) {
        EnergyResult r;
        r.name = c.name, r.group = c.group, r.sweep = c.sweep, r.why = c.why, r.claim = c.claim;
        r.theta_deg = theta_deg;
        bool first = true;
        for (double v : c.sweep_values) {
            EnergyCurve curve;
            curve.sweep_value = v;
            for (size_t i = 0; i < nt; ++i, ++at) {
                const double e = E[at], er = err[at];
                curve.E.push_back(e);
                curve.error.push_back(er);
                if (i == 0 || e > curve.max_E) curve.max_E = e;
                if (i == 0 || e < curve.min_E) curve.min_E = e;
                curve.max_error = std::max(curve.max_error, std::isnan(er) ? INFINITY : er);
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
        out.push_back(std::move(r));
    }
    return out;
}

EnergyResult runEnergyCase(const Library& lib, const EnergyCase& c,
                           const std::vector<double>& theta_deg, const QuadratureOptions& q) {
    return runEnergyCases(lib, {c}, theta_deg, q)[0];
}

std::vector<NormalizationCheck> normalizationChecks(const Library& lib,
                                                    const std::vector<double>& exponents,
                                                    const QuadratureOptions& q,
                                                    const std::vector<double>& thetas) {
    // Every term that states its albedo at normal incidence, `@albedo(E0, "convention")`: the
    // expression (over the term's parameters) against the quadrature of the lobe at V = N, over
    // the exponent sweep, once per setting of an approximation's extra parameters.
    std::vector<NormalizationCheck> out;
    struct Integrals {
        Brdf brdf;
        Lobe lobe;
    };
    std::vector<Integrals> todo;  // out's lobes
    for (const Function& fn : lib.functions()) {
        if (fn.kind != Function::Kind::Term || !fn.traits.albedo) continue;
        const TermDecl* decl = lib.program().terms.at(fn.name);
        const Function e0 = lowerAlbedo(*decl, Precision::F64);
        LobeTrait centre = fn.traits.lobe;
        if (centre == LobeTrait::Unset && !fn.traits.approximates.empty())
            if (const Function* of = lib.find(fn.traits.approximates)) centre = of->traits.lobe;
        int sweep = -1;
        for (size_t i = 0; i < fn.params.size(); ++i)
            if (fn.params[i].role == Role::Exponent) sweep = static_cast<int>(i);
        std::vector<std::map<std::string, double>> settings;
        for (const auto& [k, v] : fn.traits.approximation_settings) settings.push_back({{k, v}});
        if (settings.empty()) settings.push_back({});
        const std::vector<double> values = sweep >= 0 ? exponents : std::vector<double>{0};
        for (const auto& setting : settings)
            for (double n : values) {
                NormalizationCheck c;
                c.lobe = fn.name;
                for (const auto& [k, v] : setting)
                    c.lobe += " " + k + "=" + std::to_string(static_cast<int>(v));
                c.convention = fn.traits.albedo_why;
                c.n = n;
                std::map<std::string, double> set = setting;
                if (sweep >= 0) set[fn.params[sweep].name] = n;
                Brdf b = single(lib, fn.name, set);
                const double width =
                    sweep >= 0 ? lab::widthOf(Role::Exponent, n) : fn.traits.lobe_width;
                // E0 in double at these parameters (its record: no geometry, the lanes).
                std::vector<double> rec(RecordLayout::kGeometry, 0.0);
                for (double v : b.factors[0].params) rec.push_back(v);
                double r[3] = {0, 0, 0};
                rt::evaluateF64(e0, rec.data(), r);
                c.expected = r[0];
                out.push_back(c);
                todo.push_back({std::move(b), Lobe{centreOf(centre), width}});
            }
    }
    // The integrals, each alone, over the cores: at V = N (with its error) and at every other
    // view angle (for max_E).
    std::vector<double> at = {0};
    for (double t : thetas)
        if (t != 0) at.push_back(t);
    const size_t na = at.size();
    std::vector<double> E(out.size() * na);
    rt::forEachIndex(E.size(), [&](size_t k) {
        const Integrals& w = todo[k / na];
        const size_t j = k % na;
        E[k] = directionalAlbedo(lib, w.brdf, w.lobe, at[j] * kDeg, q,
                                 j == 0 ? &out[k / na].error : nullptr);
    });
    for (size_t i = 0; i < out.size(); ++i) {
        NormalizationCheck& c = out[i];
        c.integral = E[i * na];
        c.max_E = c.integral;
        for (size_t j = 1; j < na; ++j) c.max_E = std::max(c.max_E, E[i * na + j]);
    }
    return out;
}

std::vector<DNormalization> dNormalizationChecks(const Library& lib, const QuadratureOptions& q) {
    // Every D claiming `normalized` (@claims), over its width parameter's sweep; the integrals
    // over the cores.
    std::vector<DNormalization> out;
    std::vector<std::pair<Factor, double>> todo;  // out's D and lobe width
    for (const Function& d : lib.functions()) {
        if (!derivedTerm(d, "D") || d.traits.claim != ClaimTrait::Normalized) continue;
        const std::vector<int> w = widthParams(d);
        if (w.empty()) continue;
        for (double v : lab::sweepValues(d.params[w[0]].role)) {
            DSetting s = dAt(d, v);
            DNormalization r;
            r.d = d.name, r.param = dParamLabel(d), r.value = v;
            out.push_back(r);
            todo.push_back({Factor{&d, s.params}, s.width});
        }
    }
    rt::forEachIndex(out.size(), [&](size_t i) {
        out[i].integral = integrateD(lib, todo[i].first, todo[i].second, q, &out[i].error);
    });
    return out;
}

}  // namespace facet::energy
