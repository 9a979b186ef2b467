// The energy lab as a whole (runEnergyLab) and its report: Markdown, JSON and SVG charts.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/files.h"
#include "facet/lab/energy.h"
#include "facet/source.h"

namespace facet::energy {

namespace {

std::string g(double v, int digits = 6) {
    char b[48];
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    return b;
}

std::string e2(double v) {
    char b[48];
    std::snprintf(b, sizeof b, "%.1e", v);
    return b;
}

std::string pct(double v) {
    char b[48];
    std::snprintf(b, sizeof b, "%+.2f%%", 100 * v);
    return b;
}

std::string fileName(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (std::isalnum(static_cast<unsigned char>(c)) || c == '_')
            o += c;
        else if (!o.empty() && o.back() != '-')
            o += '-';
    }
    while (!o.empty() && o.back() == '-') o.pop_back();
    return o;
}

std::string verdict(const EnergyResult& r) {
    if (r.max_E > 1 + r.eps) return "gains " + pct(r.max_E - 1);
    return "<= 1";
}

nlohmann::json toJson(const Vec3& v) {
    return {v.x, v.y, v.z};
}

}  // namespace

EnergyReport runEnergyLab(const Library& lib, const EnergyLabOptions& opts) {
    const auto t0 = std::chrono::steady_clock::now();
    EnergyReport rep;
    rep.quadrature = opts.quadrature;
    std::vector<EnergyCase> cases = standardEnergyCases(lib);
    if (!opts.only.empty()) {
        std::vector<EnergyCase> kept;
        for (EnergyCase& c : cases)
            if (c.name.compare(0, opts.only.size(), opts.only) == 0) kept.push_back(std::move(c));
        cases = std::move(kept);
    }
    rep.energy = runEnergyCases(lib, cases, opts.theta_deg, opts.quadrature);
    rep.normalization = normalizationChecks(lib, opts.exponents, opts.quadrature, opts.theta_deg);
    rep.d_normalization = dNormalizationChecks(lib, opts.quadrature);
    rep.properties = functionProperties(lib);
    rep.approximations = approximationErrors(lib, opts.references);
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rep;
}

bool writeEnergyReport(const EnergyReport& r, const std::string& dir, std::string* error) {
    using nlohmann::json;
    std::ostringstream md;
    json js;
    js["quadrature"] = {
        {"points", r.quadrature.points},
        {"tolerance", r.quadrature.tolerance},
        {"method",
         "Gauss-Legendre in polar coordinates around the lobe's centre (L, or the half vector "
         "with dw_l = 4 VoH dw_h), geometric panels, rings clipped exactly at the horizon; "
         "error = |E_2m - E_m| (points doubled in theta and phi)"}};
    js["seconds"] = r.seconds;

    md << "# Energy, reciprocity and physical references\n\n"
       << "All values in double. Frame: N = z, T = x, V in the N-T plane at theta_v from N.\n\n"
       << "**Quadrature.** E(theta_v) = integral of f_r(L, V) NoL dw_l by Gauss-Legendre in polar "
          "coordinates "
          "around the lobe's centre (L around N, around the mirror direction of V, or around T for "
          "strands; "
          "the half vector h around N with dw_l = 4 VoH dw_h for H-based lobes), on panels growing "
          "geometrically from the lobe's width, with the horizon clipping each ring exactly and "
          "panels split "
          "at the integrand's kinks. The stated **quadrature error** of every value is |E_2m - "
          "E_m|, the "
          "difference to the same rule with the points doubled in theta and phi (m = "
       << r.quadrature.points << " -> " << 2 * r.quadrature.points
       << "); the value reported is E_2m. A claim E <= 1 is checked as E <= 1 + eps with eps = 4 x "
          "the "
          "largest stated error + 1e-12. Tolerance on the stated error: "
       << e2(r.quadrature.tolerance) << ". Run time " << g(r.seconds, 3) << " s.\n\n";

    // Energy.
    md << "## White-furnace directional albedo\n\n"
       << "Claims: *conserves* (asserted: E <= 1 + eps), *approximation* (approximates a "
          "conserving form; "
          "reported), *none* (unnormalized lobes, sums of lobes without coupling; reported). "
          "Models are "
          "put in the furnace with their specular lobe alone at colour 1 (or their diffuse lobe at "
          "albedo "
          "1); rows \"(defaults)\" use the declared defaults.\n\n"
       << "| case | group | claim | sweep | max E | at (sweep, theta_v) | min E | max quad. error "
          "| verdict |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    json je = json::array();
    for (const EnergyResult& e : r.energy) {
        md << "| " << e.name << " | " << e.group << " | " << claimName(e.claim) << " | "
           << (e.sweep.empty() ? "-" : e.sweep) << " | " << g(e.max_E, 7) << " | ("
           << g(e.max_E_sweep) << ", " << g(e.max_E_theta) << "°) | " << g(e.min_E, 5) << " | "
           << e2(e.max_error) << " | " << verdict(e)
           << (e.claim == Claim::Conserves && !e.conserves ? " **FAILS**" : "")
           << (e.error_ok ? "" : " (error above tolerance)") << " |\n";
        json jc = {{"name", e.name},
                   {"group", e.group},
                   {"claim", claimName(e.claim)},
                   {"why", e.why},
                   {"sweep", e.sweep},
                   {"theta_deg", e.theta_deg},
                   {"max_E", e.max_E},
                   {"max_E_sweep", e.max_E_sweep},
                   {"max_E_theta", e.max_E_theta},
                   {"min_E", e.min_E},
                   {"max_error", e.max_error},
                   {"eps", e.eps},
                   {"conserves", e.conserves},
                   {"error_ok", e.error_ok}};
        json curves = json::array();
        for (const EnergyCurve& c : e.curves)
            curves.push_back({{"sweep_value", c.sweep_value},
                              {"E", c.E},
                              {"error", c.error},
                              {"max_E", c.max_E},
                              {"min_E", c.min_E},
                              {"max_error", c.max_error}});
        jc["curves"] = curves;
        jc["svg"] = "energy/" + fileName(e.name) + ".svg";
        je.push_back(jc);
    }
    js["energy"] = je;
    md << "\nE(theta_v) charts, one curve per sweep value: `energy/<case>.svg`.\n\n";

    // Normalization identities.
    md << "## The seed's normalization factors against the integral (V = N)\n\n"
       << "| lobe | n | E(0) (quadrature) | expected | E(0) - expected | quad. error | E(0) - 1 | "
          "max over theta_v of E |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    json jn = json::array();
    for (const NormalizationCheck& c : r.normalization) {
        md << "| " << c.lobe << " | " << g(c.n) << " | " << g(c.integral, 10) << " | "
           << g(c.expected, 10) << " | " << e2(c.integral - c.expected) << " | " << e2(c.error)
           << " | " << pct(c.integral - 1) << " | " << g(c.max_E, 7) << " |\n";
        jn.push_back({{"lobe", c.lobe},
                      {"convention", c.convention},
                      {"n", c.n},
                      {"integral", c.integral},
                      {"error", c.error},
                      {"expected", c.expected},
                      {"max_E", c.max_E}});
    }
    js["normalization"] = jn;
    md << "\nConventions: ";
    {
        std::vector<std::string> seen;
        for (const NormalizationCheck& c : r.normalization)
            if (std::find(seen.begin(), seen.end(), c.lobe) == seen.end()) {
                seen.push_back(c.lobe);
                md << "`" << c.lobe << "`: " << c.convention << ". ";
            }
    }
    md << "\n\n";

    md << "## D normalization: integral of D(h) NoH dw_h\n\n| D | parameter | value | integral | "
          "integral - 1 | quad. error |\n|---|---|---|---|---|---|\n";
    json jd = json::array();
    for (const DNormalization& d : r.d_normalization) {
        md << "| " << d.d << " | " << d.param << " | " << g(d.value) << " | " << g(d.integral, 12)
           << " | " << e2(d.integral - 1) << " | " << e2(d.error) << " |\n";
        jd.push_back({{"d", d.d},
                      {"param", d.param},
                      {"value", d.value},
                      {"integral", d.integral},
                      {"error", d.error}});
    }
    js["d_normalization"] = jd;

    // Reciprocity and sign.
    md << "\n## Reciprocity and non-negativity\n\n"
       << "Deterministic samples: L and V on a grid over the upper hemisphere (cos theta from 1e-3 "
          "to 1, phi "
          "by 40°), every combination of each parameter's domain points. Reciprocal: max relative "
          "asymmetry <= 1e-9.\n\n**Not reciprocal:** ";
    bool any = false;
    for (const FunctionProperties& p : r.properties)
        if (!p.reciprocal)
            md << (any ? ", " : "") << "`" << p.name << "` (" << g(p.max_rel_asymmetry, 3) << ")",
                any = true;
    if (!any) md << "none";
    md << ".\n\n**Negative, NaN or Inf values:** ";
    any = false;
    for (const FunctionProperties& p : r.properties)
        if (p.negative || p.nan || p.inf)
            md << (any ? ", " : "") << "`" << p.name << "` (" << p.negative << " negative, "
               << p.nan << " NaN, " << p.inf << " Inf)",
                any = true;
    if (!any) md << "none";
    md << ".\n\n| function | kind | samples | max rel. asymmetry | reciprocal | negative | NaN | "
          "Inf | min value |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    json jp = json::array();
    for (const FunctionProperties& p : r.properties) {
        md << "| " << p.name << " | " << p.kind << " | " << p.samples << " | "
           << g(p.max_rel_asymmetry, 3) << " | " << (p.reciprocal ? "yes" : "**no**") << " | "
           << p.negative << " | " << p.nan << " | " << p.inf << " | " << g(p.min_value, 3)
           << " |\n";
        jp.push_back({{"name", p.name},
                      {"kind", p.kind},
                      {"samples", p.samples},
                      {"max_rel_asymmetry", p.max_rel_asymmetry},
                      {"reciprocal", p.reciprocal},
                      {"worst_l", toJson(p.worst_l)},
                      {"worst_v", toJson(p.worst_v)},
                      {"negative", p.negative},
                      {"nan", p.nan},
                      {"inf", p.inf},
                      {"min_value", p.min_value}});
    }
    js["properties"] = jp;

    // Approximation errors.
    md << "\n## Approximation error against the physical reference\n\n"
       << "Approximation error: the approximation in double against the exact reference in double. "
          "Rounding "
          "error (kept apart): the approximation's float variant (the standard library's compiled "
          "F32) "
          "against its own double on the same float inputs.\n\n"
       << "| approximation | reference | domain | measure | samples | max | RMS | max rel. | worst "
          "at | rounding (max) |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    json ja = json::array();
    for (const ApproximationError& a : r.approximations) {
        md << "| " << a.approximation << " | " << a.reference << " | " << a.domain << " | "
           << a.measure << " | " << a.samples << " | " << g(a.max_abs, 4) << " | "
           << g(a.rms_abs, 4) << " | " << g(a.max_rel, 4) << " | " << a.worst << " | "
           << (a.rounding_max_abs < 0 ? std::string("-") : g(a.rounding_max_abs, 3)) << " |\n";
        ja.push_back({{"approximation", a.approximation},
                      {"reference", a.reference},
                      {"domain", a.domain},
                      {"measure", a.measure},
                      {"samples", a.samples},
                      {"max_abs", a.max_abs},
                      {"rms_abs", a.rms_abs},
                      {"max_rel", a.max_rel},
                      {"worst", a.worst},
                      {"rounding_max_abs", a.rounding_max_abs}});
    }
    js["approximations"] = ja;

    if (!writeFileAtomic(dir + "/energy.md", md.str(), error)) return false;
    if (!writeFileAtomic(dir + "/energy.json", js.dump(1) + "\n", error)) return false;
    // A chart per case, each model at its defaults included (a user's model without @furnace
    // gets its E(theta) there).
    for (const EnergyResult& e : r.energy) {
        SvgChart c;
        c.title = "E(theta_v): " + e.name;
        c.x_label = "view angle theta_v (degrees)";
        c.y_label = "directional albedo E";
        c.x_min = 0, c.x_max = 90;
        c.reference_y = 1;
        for (const EnergyCurve& cv : e.curves) {
            SvgSeries s;
            s.label = e.sweep.empty() ? e.name : e.sweep + " = " + g(cv.sweep_value, 4);
            s.x = e.theta_deg;
            s.y = cv.E;
            c.series.push_back(std::move(s));
        }
        if (!writeFileAtomic(dir + "/energy/" + fileName(e.name) + ".svg", svgLineChart(c), error))
            return false;
    }
    return true;
}

}  // namespace facet::energy
