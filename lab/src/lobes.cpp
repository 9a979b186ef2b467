// BRDF lobe plots: polar plots in the plane of incidence, theta_h / theta_d slices and overlays
// (lobes.h). The polar chart is drawn here; the slices use the energy lab's line chart on a
// logarithmic axis (a lobe spans decades).
#include "facet/lab/lobes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "facet/escape.h"
#include "facet/files.h"
#include "facet/suggest.h"
#include "svg_util.h"

namespace facet::lobes {

using svg::kColours;
using svg::niceStep;
using svg::num;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

struct PolarCurve {
    std::string label;
    double theta_i = 0;              // degrees: the light's direction, drawn as a dashed ray
    std::vector<double> theta_o, f;  // degrees, luminance of f
};

// A half-disc polar chart: N up, the light from the left, radius linear in f (the lobe's true
// proportions; a chart's rings say its scale), a ray per curve toward its light.
std::string polarSvg(const std::string& title, const std::string& note,
                     const std::vector<PolarCurve>& curves) {
    const double W = 900, H = 460, cx = 320, cy = 400, R = 290;
    double top = 0;
    for (const PolarCurve& c : curves)
        for (double v : c.f)
            if (std::isfinite(v)) top = std::max(top, v);
    const double step = niceStep(top, 4);
    const double rmax = top > 0 ? std::ceil(top / step - 1e-9) * step : 1;
    // A point at angle theta from N and radius r, as "x,y"; a ray from the centre to it.
    auto P = [&](double theta_deg, double r) {
        const double s = r / rmax * R, t = theta_deg * kDeg;
        return num(cx + s * std::sin(t)) + "," + num(cy - s * std::cos(t));
    };
    auto ray = [&](double theta_deg, const std::string& attributes) {
        return "<polyline points=\"" + num(cx) + "," + num(cy) + " " + P(theta_deg, rmax) + "\" " +
               attributes + "/>\n";
    };
    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" viewBox=\"0 0 " << W << ' ' << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
         "fill=\"white\"/>\n";
    o << "<text x=\"" << num(cx) << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
      << xmlEscape(title) << "</text>\n";
    o << "<text x=\"" << num(cx)
      << "\" y=\"40\" text-anchor=\"middle\" font-size=\"11\" "
         "fill=\"#555\">"
      << xmlEscape(note) << "</text>\n";
    // Rings with their values, and rays every 15 degrees (labelled every 30).
    for (double r = step; r <= rmax + 1e-9 * step; r += step) {
        const double s = r / rmax * R;
        o << "<path d=\"M " << num(cx - s) << ' ' << num(cy) << " A " << num(s) << ' ' << num(s)
          << " 0 0 1 " << num(cx + s) << ' ' << num(cy) << "\" fill=\"none\" stroke=\"#ddd\"/>\n";
        o << "<text x=\"" << num(cx + s) << "\" y=\"" << num(cy + 14)
          << "\" text-anchor=\"middle\" font-size=\"10\">" << sigDigits(r, 3) << "</text>\n";
    }
    for (int a = -90; a <= 90; a += 15) {
        o << ray(a, "stroke=\"#eee\"");
        if (a % 30 == 0) {
            const double t = a * kDeg, s = R + 14;
            o << "<text x=\"" << num(cx + s * std::sin(t)) << "\" y=\""
              << num(cy - s * std::cos(t) + 4) << "\" text-anchor=\"middle\" font-size=\"10\">" << a
              << "°</text>\n";
        }
    }
    o << "<line x1=\"" << num(cx - R) << "\" y1=\"" << num(cy) << "\" x2=\"" << num(cx + R)
      << "\" y2=\"" << num(cy) << "\" stroke=\"black\"/>\n";
    o << "<text x=\"" << num(cx) << "\" y=\"" << num(cy + 30)
      << "\" text-anchor=\"middle\">f (luminance, sr⁻¹) against the view angle θo; light from "
         "the left</text>\n";
    for (size_t i = 0; i < curves.size(); ++i) {
        const PolarCurve& c = curves[i];
        const char* col = kColours[i % 10];
        o << ray(-c.theta_i, "stroke=\"" + std::string(col) + "\" stroke-dasharray=\"5 4\"");
        o << "<polyline fill=\"none\" stroke=\"" << col << "\" stroke-width=\"1.8\" points=\"";
        for (size_t k = 0; k < c.theta_o.size() && k < c.f.size(); ++k)
            if (std::isfinite(c.f[k])) o << P(c.theta_o[k], std::max(c.f[k], 0.0)) << ' ';
        o << "\"/>\n";
        const double ly = 70 + 18 * static_cast<double>(i);
        o << svg::legendEntry(cx + R + 30, ly, col, c.label);
    }
    o << "</svg>\n";
    return o.str();
}

std::vector<double> steps(double from, double to, double step) {
    std::vector<double> v;
    for (int k = 0; from + k * step <= to + 1e-9; ++k) v.push_back(from + k * step);
    return v;
}

// f along the plane of incidence at one incidence angle, view angles -90..90 by 1/4 degree (a
// Blinn-Phong lobe of exponent 10^4 is about 1.5 degrees wide).
PolarCurve inPlaneCurve(const Library& lib, const Brdf& b, double theta_i, std::string label) {
    PolarCurve c;
    c.label = std::move(label);
    c.theta_i = theta_i;
    c.theta_o = steps(-90, 90, 0.25);
    std::vector<Vec3> L(c.theta_o.size(), inPlaneLight(theta_i)), V;
    for (double t : c.theta_o) V.push_back(inPlaneView(t));
    c.f = lobeValues(lib, b, L, V);
    return c;
}

std::string fileStem(const std::string& name) {
    std::string s;
    for (char ch : name) s += std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' ? ch : '_';
    return s;
}

}  // namespace

Vec3 inPlaneLight(double theta_i_deg) {
    return {-std::sin(theta_i_deg * kDeg), 0, std::cos(theta_i_deg * kDeg)};
}
Vec3 inPlaneView(double theta_o_deg) {
    return {std::sin(theta_o_deg * kDeg), 0, std::cos(theta_o_deg * kDeg)};
}

void halfDiffDirections(double theta_h_deg, double theta_d_deg, double phi_d_deg, Vec3* L,
                        Vec3* V) {
    const double th = theta_h_deg * kDeg, td = theta_d_deg * kDeg, pd = phi_d_deg * kDeg;
    const double dx = std::sin(td) * std::cos(pd), dy = std::sin(td) * std::sin(pd),
                 dz = std::cos(td);
    // The rotation about the B axis (y) that takes the pole to H.
    auto rot = [&](double x, double y, double z) {
        return Vec3{x * std::cos(th) + z * std::sin(th), y, -x * std::sin(th) + z * std::cos(th)};
    };
    *L = rot(dx, dy, dz);
    *V = rot(-dx, -dy, dz);
}

double luminance(const double* rgb) {
    return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
}

std::vector<double> lobeValues(const Library& lib, const Brdf& brdf, const std::vector<Vec3>& L,
                               const std::vector<Vec3>& V) {
    std::vector<double> rgb(3 * L.size()), f(L.size());
    energy::evaluateBrdf(lib, brdf, L.size(), L.data(), V.data(), rgb.data());
    for (size_t i = 0; i < L.size(); ++i) f[i] = luminance(&rgb[3 * i]);
    return f;
}

Brdf brdfOf(const Library& lib, const std::string& name) {
    Brdf b;
    b.name = name;
    if (const Function* fn = lib.find(name)) b.factors = {{fn, energy::defaultsOf(*fn)}};
    return b;
}

bool writeLobePlots(const Library& lib, const LobePlotOptions& o, const std::string& dir,
                    LobePlots* out, std::string* error) {
    *out = LobePlots{};
    auto write = [&](const std::string& file, const std::string& text) {
        out->files.push_back(file);
        return writeFileAtomic(dir + "/" + file, text, error);
    };
    char buf[96];
    for (const Function& fn : lib.functions()) {
        if (fn.kind != Function::Kind::Model && fn.kind != Function::Kind::Material) continue;
        if (!o.only.empty() && fn.name != o.only) continue;
        const Brdf b = brdfOf(lib, fn.name);
        std::vector<PolarCurve> curves;
        for (double ti : o.incidence) {
            std::snprintf(buf, sizeof buf, "θi = %g°", ti);
            curves.push_back(inPlaneCurve(lib, b, ti, buf));
        }
        const std::string stem = fileStem(fn.name);
        if (!write(stem + ".svg",
                   polarSvg(fn.name + ": f in the plane of incidence",
                            "at its defaults; one curve per incidence angle, the dashed ray its "
                            "light",
                            curves)))
            return false;
        // Slices in the half/difference angles, phi_d = 90 degrees (BRDF Explorer's default).
        energy::SvgChart ch;
        ch.log_y = true;
        ch.reference_y = NAN;
        ch.x_min = 0, ch.x_max = 90;
        ch.y_label = "f (luminance, sr⁻¹), log scale";
        const std::vector<double> grid = steps(0, 89.75, 0.25);
        for (int pass = 0; pass < 2; ++pass) {
            const bool h = pass == 0;
            ch.series.clear();
            ch.title = fn.name + (h ? ": θh slices (φd = 90°)" : ": θd slices (φd = 90°)");
            ch.x_label = h ? "θh, the half vector's angle to N (degrees)"
                           : "θd, the angle between L and H (degrees)";
            for (double fixed : h ? o.theta_d : o.theta_h) {
                std::vector<Vec3> L(grid.size()), V(grid.size());
                for (size_t k = 0; k < grid.size(); ++k)
                    halfDiffDirections(h ? grid[k] : fixed, h ? fixed : grid[k], 90, &L[k], &V[k]);
                std::snprintf(buf, sizeof buf, h ? "θd = %g°" : "θh = %g°", fixed);
                ch.series.push_back({buf, grid, lobeValues(lib, b, L, V)});
            }
            if (!write(stem + (h ? "_theta_h.svg" : "_theta_d.svg"), energy::svgLineChart(ch)))
                return false;
        }
    }
    for (const std::vector<std::string>& names : o.overlays) {
        std::vector<PolarCurve> curves;
        std::string stem = "overlay";
        for (const std::string& n : names) {
            const Function* fn = lib.find(n);
            if (!fn ||
                (fn->kind != Function::Kind::Model && fn->kind != Function::Kind::Material)) {
                std::vector<std::string> names;
                for (const Function& g : lib.functions())
                    if (g.kind == Function::Kind::Model || g.kind == Function::Kind::Material)
                        names.push_back(g.name);
                *error = "--overlay: '" + n + "' is not a model or material of the unit" +
                         didYouMean(n, names);
                return false;
            }
            curves.push_back(inPlaneCurve(lib, brdfOf(lib, n), o.overlay_incidence, n));
            stem += "_" + fileStem(n);
        }
        std::snprintf(buf, sizeof buf, "θi = %g°, each at its defaults", o.overlay_incidence);
        if (!write(stem + ".svg", polarSvg("overlay: f in the plane of incidence", buf, curves)))
            return false;
    }
    return true;
}

}  // namespace facet::lobes
