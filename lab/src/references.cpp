// Physical references behind every approximation, in double: exact Fresnel (dielectric; a
// conductor with complex index n + ik) behind Schlick, Schlick-SG and F82; the exact Smith
// Lambda behind every G approximation; the exact Blinn-Phong normalization behind its
// approximations. The approximation error (double against double) is kept apart from the
// rounding error (the float variant against the double of the same formula).
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <map>
#include <stdexcept>

#include "facet/lab/energy.h"
#include "facet/layout.h"
#include "facet/runtime/cpu.h"

namespace facet::energy {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, f, a, b, c);
    return buf;
}

// One evaluation point: the geometry (L, V; N = z, T = x) and a function's parameters.
struct Point {
    Vec3 L, V;
};

// The functions the approximations are studied in, and the references they may name: a
// user's file's own, then (for a user's file) the standard library's.
struct Libs {
    const Library& lib;
    const Library* refs;
    const Library* owner(const std::string& name) const {
        if (lib.find(name)) return &lib;
        return refs && refs->find(name) ? refs : nullptr;
    }
    const Function* find(const std::string& name) const {
        const Library* l = owner(name);
        return l ? l->find(name) : nullptr;
    }
    /// Every function of both, a name once (the file's own first).
    std::vector<const Function*> all() const {
        std::vector<const Function*> out;
        for (const Function& f : lib.functions()) out.push_back(&f);
        if (refs)
            for (const Function& f : refs->functions())
                if (!lib.find(f.name)) out.push_back(&f);
        return out;
    }
};

// Evaluates `name` with `params` at every point (lane `lane`).
std::vector<double> eval(const Libs& libs, const std::string& name,
                         const std::vector<double>& params, const std::vector<Point>& pts,
                         int lane) {
    const Library* owner = libs.owner(name);
    if (!owner) throw std::runtime_error("references: no function '" + name + "'");
    const Library& lib = *owner;
    const Function* fn = lib.find(name);
    Brdf b;
    b.name = name;
    b.factors = {Factor{fn, params}};
    std::vector<Vec3> L, V;
    for (const Point& p : pts) L.push_back(p.L), V.push_back(p.V);
    std::vector<double> out(3 * pts.size());
    evaluateBrdf(lib, b, pts.size(), L.data(), V.data(), out.data());
    std::vector<double> v(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) v[i] = out[3 * i + lane];
    return v;
}

// The rounding error of the standard library's float variant of `name` against its double on
// the same (float-rounded) inputs; -1 when the function is not compiled in.
double roundingError(const std::string& name, const std::vector<double>& params,
                     const std::vector<Point>& pts, int lane) {
    const rt::CpuModel* m = rt::CpuLibrary::builtin().find(name);
    if (!m || !m->f32 || !m->f64 || m->record_floats != RecordLayout::kGeometry + params.size())
        return -1;
    const size_t n = pts.size(), rs = m->record_floats;
    std::vector<std::vector<float>> cf(rs, std::vector<float>(n));
    std::vector<std::vector<double>> cd(rs, std::vector<double>(n));
    for (size_t i = 0; i < n; ++i) {
        const double rec[RecordLayout::kGeometry] = {0,          0,          1,          pts[i].L.x,
                                                     pts[i].L.y, pts[i].L.z, pts[i].V.x, pts[i].V.y,
                                                     pts[i].V.z, 1,          0,          0};
        for (size_t c = 0; c < rs; ++c) {
            const float x = static_cast<float>(
                c < RecordLayout::kGeometry ? rec[c] : params[c - RecordLayout::kGeometry]);
            cf[c][i] = x;
            cd[c][i] = x;
        }
    }
    std::vector<const float*> pf;
    std::vector<const double*> pd;
    for (size_t c = 0; c < rs; ++c) pf.push_back(cf[c].data()), pd.push_back(cd[c].data());
    std::vector<float> of[3] = {std::vector<float>(n), std::vector<float>(n),
                                std::vector<float>(n)};
    std::vector<double> od[3] = {std::vector<double>(n), std::vector<double>(n),
                                 std::vector<double>(n)};
    float* pof[3] = {of[0].data(), of[1].data(), of[2].data()};
    double* pod[3] = {od[0].data(), od[1].data(), od[2].data()};
    m->f32(n, pf.data(), pof);
    m->f64(n, pd.data(), pod);
    double worst = 0;
    for (size_t i = 0; i < n; ++i) {
        const double d = std::fabs(static_cast<double>(of[lane][i]) - od[lane][i]);
        if (std::isfinite(d)) worst = std::max(worst, d);
    }
    return worst;
}

struct Accum {
    ApproximationError e;
    double sum2 = 0;
    void add(double approx, double ref, const std::string& where) {
        const double d = std::fabs(approx - ref);
        if (!std::isfinite(d)) return;
        ++e.samples;
        sum2 += d * d;
        if (d > e.max_abs || e.samples == 1) {
            e.max_abs = d;
            e.worst = where;
        }
        if (std::fabs(ref) > 1e-6) e.max_rel = std::max(e.max_rel, d / std::fabs(ref));
    }
    ApproximationError done() {
        e.rms_abs = e.samples ? std::sqrt(sum2 / e.samples) : 0;
        return e;
    }
};

// LoH = c exactly: L and V mirror images about N, H = N.
std::vector<Point> fresnelPoints(std::vector<double>* cs) {
    std::vector<Point> p;
    const int n = 256;
    for (int i = 0; i <= n; ++i) {
        const double c = i < n ? (i + 0.5) / n : 1.0;  // midpoints of (0, 1], and 1 exactly
        const double s = std::sqrt(1 - c * c);
        p.push_back({{s, 0, c}, {-s, 0, c}});
        cs->push_back(c);
    }
    return p;
}

// (NoL, NoV) on a midpoint grid in the cosines, V at relative azimuth phi.
std::vector<Point> smithPoints(int n, const std::vector<double>& phis,
                               std::vector<std::pair<double, double>>* cos) {
    std::vector<Point> p;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (double phi : phis) {
                const double ml = (i + 0.5) / n, mv = (j + 0.5) / n;
                const double sl = std::sqrt(1 - ml * ml), sv = std::sqrt(1 - mv * mv);
                p.push_back({{sl, 0, ml}, {-sv * std::cos(phi), sv * std::sin(phi), mv}});
                cos->push_back({ml, mv});
            }
    return p;
}

/// A term of `kind`, not an @unguarded form.
bool guardedTerm(const Function& fn, const char* kind) {
    return fn.kind == Function::Kind::Term && fn.term_kind == kind &&
           fn.traits.unguarded_of.empty();
}

/// A term of `kind` declaring @approximates (not an @unguarded form).
bool approximation(const Function& fn, const char* kind) {
    return guardedTerm(fn, kind) && !fn.traits.approximates.empty();
}

/// An F term (not an @unguarded form) of one or more parameters, each an rgb reflectance: it
/// can be fitted to any conductor by its values at the parameters' LoH.
bool reflectancesOnly(const Function& fn) {
    if (!guardedTerm(fn, "F") || fn.params.empty()) return false;
    for (const IrParam& q : fn.params)
        if (q.role != Role::Reflectance || q.type != Type::Rgb) return false;
    return true;
}

/// An F term (not an @unguarded form) of a complex index: an rgb @role(ior) n and an rgb
/// @role(extinction) k, in that order (the exact conductor).
bool complexIndex(const Function& fn) {
    return guardedTerm(fn, "F") && fn.params.size() == 2 && fn.params[0].role == Role::Ior &&
           fn.params[0].type == Type::Rgb && fn.params[1].role == Role::Extinction &&
           fn.params[1].type == Type::Rgb;
}

/// An F term of one float @role(ior) that approximates nothing (not an @unguarded form): an
/// exact dielectric.
bool realIndex(const Function& fn) {
    return guardedTerm(fn, "F") && fn.traits.approximates.empty() && fn.params.size() == 1 &&
           fn.params[0].role == Role::Ior && fn.params[0].type == Type::Float;
}

/// "f82(f0, f82)": a term's name and its parameters' names.
std::string signature(const Function& fn) {
    std::string s = fn.name + "(";
    for (size_t i = 0; i < fn.params.size(); ++i) s += (i ? ", " : "") + fn.params[i].name;
    return s + ")";
}

}  // namespace

const std::vector<Metal>& metals() {
    // Complex refractive index n + ik at the R, G, B primaries, from the Tungsten renderer's
    // table src/core/bsdfs/ComplexIorData.hpp (Benedikt Bitterli, zlib licence), which
    // integrates the spectral n, k data that Mitsuba and pbrt-v3 ship (measured optical
    // constants, Palik, "Handbook of Optical Constants of Solids", 1985) against the sRGB
    // primaries. Aluminium's k (6.3 to 9.2) lies outside the conductor term's declared domain
    // k in [0, 5]; it is evaluated anyway (in double the formula holds for any k >= 0).
    static const std::vector<Metal> m = {
        {"gold (Au)",
         {0.1431189557, 0.3749570432, 1.4424785571},
         {3.9831604247, 2.3857207478, 1.6032152899}},
        {"silver (Ag)",
         {0.1552646489, 0.1167232965, 0.1383806959},
         {4.8283433224, 3.1222459278, 2.1469504455}},
        {"copper (Cu)",
         {0.2004376970, 0.9240334304, 1.1022119527},
         {3.9129485033, 2.4528477015, 2.1421879552}},
        {"aluminium (Al)",
         {1.6574599595, 0.8803689579, 0.5212287346},
         {9.2238691996, 6.2695232477, 4.8370012281}},
    };
    return m;
}

double fresnelDielectricExact(double ci, double eta) {
    // Snell: sin t = sin i / eta; rs, rp amplitude coefficients (Born & Wolf 1.5.2).
    const double si2 = std::max(0.0, 1 - ci * ci);
    const double st2 = si2 / (eta * eta);
    if (st2 >= 1) return 1;
    const double ct = std::sqrt(1 - st2);
    const double rs = (ci - eta * ct) / (ci + eta * ct);
    const double rp = (eta * ci - ct) / (eta * ci + ct);
    return 0.5 * (rs * rs + rp * rp);
}

double fresnelConductorExact(double ci, double n, double k) {
    // Complex Snell's law and Fresnel coefficients with eta = n + ik (from air).
    using C = std::complex<double>;
    const C eta(n, k);
    const C si2(std::max(0.0, 1 - ci * ci), 0);
    const C ct = std::sqrt(C(1, 0) - si2 / (eta * eta));
    const C rs = (C(ci, 0) - eta * ct) / (C(ci, 0) + eta * ct);
    const C rp = (eta * C(ci, 0) - ct) / (eta * C(ci, 0) + ct);
    return 0.5 * (std::norm(rs) + std::norm(rp));
}

std::vector<ApproximationError> approximationErrors(const Library& lib, const Library* refs) {
    const Libs libs{lib, refs};
    std::vector<ApproximationError> out;
    std::vector<double> cs;
    const std::vector<Point> fp = fresnelPoints(&cs);
    // The exact terms themselves against independent formulas: every F of one index of
    // refraction that approximates nothing (Snell's law), every F of a complex index (complex
    // Snell's law).
    for (const Function& fn : lib.functions()) {
        if (!realIndex(fn)) continue;
        Accum d;
        d.e = {signature(fn) + " (library)",
               "Fresnel equations (independent, Snell's law)",
               "ior in {1.33, 1.5, 2.4}, LoH in (0, 1]",
               "abs F",
               0,
               0,
               0,
               0,
               "",
               -1};
        for (double ior : {1.33, 1.5, 2.4}) {
            std::vector<double> v = eval(libs, fn.name, {ior}, fp, 0);
            for (size_t i = 0; i < fp.size(); ++i)
                d.add(v[i], fresnelDielectricExact(cs[i], ior),
                      fmt("ior %.2f, LoH %.4f", ior, cs[i]));
        }
        out.push_back(d.done());
    }
    for (const Function& fn : lib.functions()) {
        if (!complexIndex(fn)) continue;
        Accum c;
        c.e = {signature(fn) + " (library)",
               "Fresnel equations (independent, complex Snell's law)",
               "Au, Ag, Cu, Al (R, G, B), LoH in (0, 1]",
               "abs F",
               0,
               0,
               0,
               0,
               "",
               -1};
        for (const Metal& m : metals()) {
            std::vector<double> p = {m.n[0], m.n[1], m.n[2], m.k[0], m.k[1], m.k[2]};
            for (int ch = 0; ch < 3; ++ch) {
                std::vector<double> v = eval(libs, fn.name, p, fp, ch);
                for (size_t i = 0; i < fp.size(); ++i)
                    c.add(v[i], fresnelConductorExact(cs[i], m.n[ch], m.k[ch]),
                          std::string(m.name) + fmt(" ch %.0f, LoH %.4f", ch, cs[i]));
            }
        }
        out.push_back(c.done());
    }

    // Every F declaring @approximates(R) with a reflectance where R takes an index of
    // refraction (Schlick, Schlick-SG against the exact dielectric): f0 = ((ior - 1) / (ior +
    // 1))^2.
    for (const Function& af : lib.functions()) {
        if (!approximation(af, "F")) continue;
        const Function* rf = libs.find(af.traits.approximates);
        if (!rf || af.params.size() != 1 || rf->params.size() != 1 ||
            af.params[0].role != Role::Reflectance || rf->params[0].role != Role::Ior)
            continue;
        const std::string approx = af.name, ref = rf->name;
        std::vector<double> iors = {1.33, 1.5, 1.7, 2.0, 2.4};
        Accum all;
        all.e = {std::string(approx) + "(f0)",
                 ref + "(ior)",
                 "ior in [1, 3] by 0.05, LoH in (0, 1]",
                 "abs F",
                 0,
                 0,
                 0,
                 0,
                 "",
                 -1};
        double rounding = 0;
        for (int g = 0; g <= 40; ++g) iors.push_back(1 + 0.05 * g);
        for (size_t k = 0; k < iors.size(); ++k) {
            const double ior = iors[k], f0 = std::pow((ior - 1) / (ior + 1), 2);
            std::vector<double> a = eval(libs, approx, {f0, f0, f0}, fp, 0);
            std::vector<double> r = eval(libs, ref, {ior}, fp, 0);
            if (k < 5) {
                Accum one;
                one.e = {std::string(approx) + "(f0)",
                         ref + "(ior)",
                         fmt("ior = %.2f (f0 = %.4f), LoH in (0, 1]", ior, f0),
                         "abs F",
                         0,
                         0,
                         0,
                         0,
                         "",
                         -1};
                for (size_t i = 0; i < fp.size(); ++i) one.add(a[i], r[i], fmt("LoH %.4f", cs[i]));
                one.e.rounding_max_abs = roundingError(approx, {f0, f0, f0}, fp, 0);
                out.push_back(one.done());
            } else {
                for (size_t i = 0; i < fp.size(); ++i)
                    all.add(a[i], r[i], fmt("ior %.2f, LoH %.4f", ior, cs[i]));
                rounding = std::max(rounding, roundingError(approx, {f0, f0, f0}, fp, 0));
            }
        }
        all.e.rounding_max_abs = rounding;
        out.push_back(all.done());
    }

    // Every F whose parameters are all reflectances (@role(reflectance[, at = c])), such as
    // Schlick, Schlick-SG and F82, against every F of a complex index (@role(ior) n,
    // @role(extinction) k, the exact conductor), per metal (worst channel): each parameter is
    // the exact F at its LoH (f0 at 1, F82's f82 at 1/7).
    for (const Function& af : lib.functions()) {
        if (!reflectancesOnly(af)) continue;
        for (const Function* rfp : libs.all()) {
            const Function& rf = *rfp;
            if (!complexIndex(rf)) continue;
            const std::string approx = af.name;
            for (const Metal& m : metals()) {
                std::vector<double> p = {m.n[0], m.n[1], m.n[2], m.k[0], m.k[1], m.k[2]};
                double f0[3];  // the metal's, for the words (whatever the term takes)
                for (int ch = 0; ch < 3; ++ch) f0[ch] = fresnelConductorExact(1, m.n[ch], m.k[ch]);
                std::vector<double> ap;
                for (const IrParam& q : af.params)
                    for (int ch = 0; ch < 3; ++ch)
                        ap.push_back(fresnelConductorExact(q.reflectance_at, m.n[ch], m.k[ch]));
                Accum acc;
                acc.e = {signature(af),
                         signature(rf),
                         std::string(m.name) +
                             fmt(": f0 = (%.3f, %.3f, %.3f)", f0[0], f0[1], f0[2]) +
                             ", LoH in (0, 1]",
                         "abs F",
                         0,
                         0,
                         0,
                         0,
                         "",
                         -1};
                double rounding = 0;
                for (int ch = 0; ch < 3; ++ch) {
                    std::vector<double> a = eval(libs, approx, ap, fp, ch);
                    std::vector<double> r = eval(libs, rf.name, p, fp, ch);
                    for (size_t i = 0; i < fp.size(); ++i)
                        acc.add(a[i], r[i], fmt("channel %.0f, LoH %.4f", ch, cs[i]));
                    rounding = std::max(rounding, roundingError(approx, ap, fp, ch));
                }
                acc.e.rounding_max_abs = rounding;
                out.push_back(acc.done());
            }
        }
    }

    // G approximations against the exact Smith G of their distribution (TERMS.md pairs them),
    // and Kelemen against Cook-Torrance: NoL, NoV on a 48 x 48 midpoint grid, alpha on a
    // 20-point midpoint grid of (0, 1] (the G terms that take alpha), relative azimuth of V
    // 0 to 180 degrees by 30 for the terms that depend on H.
    struct Pair {
        std::string approx, ref;
        bool alpha;
    };
    std::vector<Pair> pairs;  // every G declaring @approximates
    for (const Function& fn : lib.functions())
        if (approximation(fn, "G") && libs.find(fn.traits.approximates))
            pairs.push_back({fn.name, fn.traits.approximates, !fn.params.empty()});
    for (const Pair& pr : pairs) {
        std::vector<std::pair<double, double>> mu;
        std::vector<double> phis = {kPi / 2};
        if (!pr.alpha)
            for (int k = 0; k <= 6; ++k) phis.push_back(k * kPi / 6);
        const std::vector<Point> gp =
            smithPoints(48, pr.alpha ? std::vector<double>{kPi / 2} : phis, &mu);
        Accum acc;
        acc.e = {pr.approx,
                 pr.ref,
                 pr.alpha ? "alpha in (0, 1] (20 midpoints), NoL, NoV in (0, 1) (48 x 48 midpoints)"
                          : "NoL, NoV in (0, 1) (48 x 48 midpoints), relative azimuth 0..180 by 30",
                 "abs G",
                 0,
                 0,
                 0,
                 0,
                 "",
                 -1};
        double rounding = 0;
        const int na = pr.alpha ? 20 : 1;
        for (int ia = 0; ia < na; ++ia) {
            const double alpha = (ia + 0.5) / na;
            std::vector<double> prm;
            if (pr.alpha) prm = {alpha};
            std::vector<double> a = eval(libs, pr.approx, prm, gp, 0);
            std::vector<double> r = eval(libs, pr.ref, prm, gp, 0);
            for (size_t i = 0; i < gp.size(); ++i)
                acc.add(a[i], r[i],
                        pr.alpha ? fmt("alpha %.3f, NoL %.4f, NoV %.4f", alpha, mu[i].first,
                                       mu[i].second)
                                 : fmt("NoL %.4f, NoV %.4f", mu[i].first, mu[i].second));
            rounding = std::max(rounding, roundingError(pr.approx, prm, gp, 0));
        }
        acc.e.rounding_max_abs = rounding;
        out.push_back(acc.done());
    }

    // Every lobe declaring @approximates(R) with settings of its extra parameters (the
    // approximate Blinn-Phong normalizations against the exact factor): the relative error of
    // the factor (constant over the geometry), the exponent log-uniform over [1, 10^4] (201
    // points), evaluated at the peak (L = V = N, NoH = 1) where f is the factor itself.
    for (const Function& af : lib.functions()) {
        if (!approximation(af, "specular") || af.traits.approximation_settings.empty()) continue;
        const Function* rf = libs.find(af.traits.approximates);
        if (!rf || rf->params.size() != 1 || rf->params[0].role != Role::Exponent) continue;
        const std::string approx = af.name, ref = rf->name;
        const std::vector<Point> peak = {{{0, 0, 1}, {0, 0, 1}}};
        for (const auto& [kname, k] : af.traits.approximation_settings) {
            Accum acc;
            acc.e = {approx + " " + kname + fmt("=%g", k),
                     ref,
                     "n in [1, 10^4] log-uniform (201 points), factor at NoH = 1",
                     "rel factor",
                     0,
                     0,
                     0,
                     0,
                     "",
                     -1};
            double signed_worst = 0;
            double rounding = 0;
            for (int i = 0; i <= 200; ++i) {
                const double n = std::pow(10.0, 4.0 * i / 200);
                std::vector<double> ap = defaultsOf(af);
                setParam(af, ap, af.params[0].name, n);
                setParam(af, ap, kname, k);
                const double a = eval(libs, approx, ap, peak, 0)[0];
                const double r = eval(libs, ref, {n}, peak, 0)[0];
                const double rel = a / r - 1;
                acc.add(a / r, 1.0, fmt("n %.4g (%+.4f)", n, rel));
                if (std::fabs(rel) > std::fabs(signed_worst)) signed_worst = rel;
                const double re = roundingError(approx, ap, peak, 0);
                if (re >= 0) rounding = std::max(rounding, re / r);
            }
            acc.e.rounding_max_abs = rounding;
            ApproximationError e = acc.done();
            e.max_rel = std::fabs(signed_worst);
            e.worst += signed_worst > 0 ? ": overshoots" : ": undershoots";
            out.push_back(e);
        }
    }
    return out;
}

}  // namespace facet::energy
