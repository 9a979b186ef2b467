// Heat maps of a term's float relative error over the two angles that matter for it
// (stability.h, stabilityHeatMap).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "facet/escape.h"
#include "facet/lab/stability.h"
#include "facet/layout.h"

namespace facet::rt {

namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;
constexpr double kLogMin = -9;  // log10 of the smallest relative error with its own colour

struct Rgb {
    uint8_t r, g, b;
};
constexpr Rgb kNan{255, 0, 255}, kInf{255, 255, 0}, kNeg{0, 255, 255}, kRefBad{128, 128, 128},
    kExact{0, 0, 0}, kOver{255, 255, 255};

// log10(relative error) in [kLogMin, 0] -> dark blue, blue, green, orange, red.
Rgb ramp(double l) {
    static const double stops[5][3] = {
        {0, 0, 96}, {0, 64, 255}, {0, 192, 96}, {255, 140, 0}, {220, 0, 0}};
    double t = std::clamp((l - kLogMin) / -kLogMin, 0.0, 1.0) * 4;
    int i = std::min(3, static_cast<int>(t));
    double f = t - i;
    auto ch = [&](int c) {
        return static_cast<uint8_t>(std::lround(stops[i][c] + (stops[i + 1][c] - stops[i][c]) * f));
    };
    return {ch(0), ch(1), ch(2)};
}

// What a parameter is comes from its declared role (@role), never its name.
bool isWidth(const IrParam& p) {
    return p.role == Role::Width && p.type == Type::Float;
}

double middle(const IrParam& p, int lane) {
    if (isWidth(p)) return 0.3;
    if (p.role == Role::Exponent && p.type == Type::Float) return 32;
    if (p.type == Type::Bool || !p.has_range) return p.default_value[lane];
    return 0.5 * (p.lo + p.hi);
}

void put(float* p, double x, double y, double z) {
    p[0] = static_cast<float>(x), p[1] = static_cast<float>(y), p[2] = static_cast<float>(z);
}

std::string degrees(const char* what) {
    return std::string(what) + " in [0, 90] degrees";
}

}  // namespace

std::string heatMapLegend() {
    return "Each heat map is 128 x 128 pixels, x left to right and y bottom to top, both axes "
           "sampled "
           "at their endpoints inclusive; colour = log10 of the CPU float relative error against "
           "the "
           "double reference, from -9 (dark blue) through blue, green, orange to 0 (red); white "
           "where "
           "the relative error is >= 1, black where the float value is exact. Magenta: NaN; "
           "yellow: "
           "Inf; cyan: negative; grey: only the reference is not finite. Axes by kind: D theta_h "
           "vs "
           "alpha (blinn_phong_ndf: log10 n), L and V 20 degrees either side of H; G theta_l vs "
           "theta_v, L and V on opposite sides of N in one plane; F theta_d (LoH = cos theta_d) vs "
           "the "
           "first parameter over its range, H = N; specular lobes theta_l vs theta_v in the plane "
           "of "
           "incidence, V on the mirror side, T in that plane; diffuse theta_l vs theta_v, V on the "
           "same side as L. Other parameters at the middle of their ranges (alpha 0.3, n 32).";
}

bool stabilityHeatMap(const UnitCode& code, size_t index, HeatMap* out, std::string* error) {
    const Function& fn = code.f32[index];
    const int W = 128, H = 128;
    out->function = fn.name;
    out->kind = stabilityKind(code, fn);
    out->width = W, out->height = H;
    const std::string& kind = out->kind;

    const RecordLayout layout = RecordLayout::of(fn);
    const std::vector<uint32_t>& offset = layout.offset;
    const uint32_t stride = layout.floats;

    // The parameter that the y axis sweeps (D and F), if any, and how.
    int y_param = -1;
    bool y_log_n = false;
    if (kind == "D") {
        for (size_t p = 0; p < fn.params.size(); ++p)
            if (isWidth(fn.params[p])) y_param = static_cast<int>(p);
        if (y_param < 0)
            for (size_t p = 0; p < fn.params.size(); ++p)
                if (fn.params[p].role == Role::Exponent)
                    y_param = static_cast<int>(p), y_log_n = true;
    } else if (kind == "F" && !fn.params.empty() && fn.params[0].type != Type::Bool) {
        y_param = 0;
    }
    double ylo = 0, yhi = 90;
    if (y_param >= 0) {
        const IrParam& p = fn.params[y_param];
        if (y_log_n)
            ylo = 0, yhi = 4;
        else if (p.has_range)
            ylo = p.lo, yhi = p.hi;
        else
            ylo = 0.5 * p.default_value[0], yhi = 1.5 * p.default_value[0];
    }
    out->y_lo = ylo, out->y_hi = yhi;
    if (y_param < 0 && (kind == "D" || kind == "F")) out->y_lo = out->y_hi = 0;
    if (kind == "D") {
        out->x_axis = degrees("theta_h");
        out->y_axis = y_param < 0 ? "none"
                      : y_log_n   ? "log10 n in [0, 4]"
                                  : "alpha in [0, 1] (every alpha parameter)";
    } else if (kind == "F") {
        out->x_axis = degrees("theta_d (LoH = cos theta_d)");
        char b[96];
        if (y_param >= 0)
            std::snprintf(b, sizeof b, "%s in [%g, %g]", fn.params[0].name.c_str(), ylo, yhi);
        out->y_axis = y_param >= 0 ? b : "none";
    } else {
        out->x_axis = degrees("theta_l");
        out->y_axis = degrees("theta_v");
    }

    SampleSet s;
    s.stride = stride;
    s.columns = sampleColumns(paramSpecs(fn));
    s.data.assign(static_cast<size_t>(W) * H * stride, 0.0f);
    s.region.assign(static_cast<size_t>(W) * H, static_cast<uint8_t>(Region::User));
    const double d20 = 20 * kPi / 180;
    for (int row = 0; row < H; ++row) {
        double fy = static_cast<double>(H - 1 - row) / (H - 1);  // row 0 = top = maximum
        for (int col = 0; col < W; ++col) {
            double fx = static_cast<double>(col) / (W - 1);
            float* rec = s.data.data() + (static_cast<size_t>(row) * W + col) * stride;
            for (size_t p = 0; p < fn.params.size(); ++p)
                for (uint32_t c = 0; c < fn.params[p].lanes(); ++c)
                    rec[offset[p] + c] =
                        static_cast<float>(middle(fn.params[p], static_cast<int>(c)));
            double ax = fx * kPi / 2, ay = fy * kPi / 2;
            put(rec + 0, 0, 0, 1);
            put(rec + 9, 1, 0, 0);
            if (kind == "D") {
                double hx = std::sin(ax), hz = std::cos(ax);
                put(rec + 3, std::cos(d20) * hx, std::sin(d20), std::cos(d20) * hz);
                put(rec + 6, std::cos(d20) * hx, -std::sin(d20), std::cos(d20) * hz);
            } else if (kind == "F") {
                put(rec + 3, std::sin(ax), 0, std::cos(ax));
                put(rec + 6, -std::sin(ax), 0, std::cos(ax));
            } else {
                double side = kind == "diffuse" ? 1 : -1;
                put(rec + 3, std::sin(ax), 0, std::cos(ax));
                put(rec + 6, side * std::sin(ay), 0, std::cos(ay));
            }
            if (y_param >= 0) {
                double y = ylo + (yhi - ylo) * fy;
                if (y_log_n) y = std::pow(10.0, y);
                if (kind == "D" && !y_log_n) {
                    for (size_t p = 0; p < fn.params.size(); ++p)
                        if (isWidth(fn.params[p])) rec[offset[p]] = static_cast<float>(y);
                } else {
                    for (uint32_t c = 0; c < fn.params[y_param].lanes(); ++c)
                        rec[offset[y_param] + c] = static_cast<float>(y);
                }
            }
        }
    }
    const CpuModel* m = code.cpu ? code.cpu->find(fn.name) : nullptr;
    if (!m) return *error = "no compiled CPU code for '" + fn.name + "'", false;
    std::vector<float> cpuf;
    std::vector<double> ref;
    runCpuF32(*m, s, &cpuf);
    runCpuF64(*m, s, &ref);
    std::vector<double> cpu(cpuf.begin(), cpuf.end());
    const size_t lanes = std::min<size_t>(3, std::max<size_t>(1, fn.outputs.size()));
    out->rgb.assign(static_cast<size_t>(W) * H * 3, 0);
    out->severity.assign(static_cast<size_t>(W) * H, 0);
    out->nan = out->inf = out->negative = 0;
    out->max_rel = 0;
    for (size_t i = 0; i < static_cast<size_t>(W) * H; ++i) {
        // The worst lane decides the pixel.
        Rgb px = kExact;
        int severity = 0;  // 4 NaN, 3 Inf, 2 negative, 1 reference not finite, 0 finite
        double rel = 0;
        for (size_t c = 0; c < lanes; ++c) {
            double a = cpu[i * 3 + c], e = ref[i * 3 + c];
            int sv = std::isnan(a) ? 4 : std::isinf(a) ? 3 : a < 0 ? 2 : !std::isfinite(e) ? 1 : 0;
            severity = std::max(severity, sv);
            if (sv == 0)
                rel = std::max(rel, e != 0 ? std::abs(a - e) / std::abs(e) : (a != 0 ? 1.0 : 0.0));
        }
        if (severity == 4)
            px = kNan, ++out->nan;
        else if (severity == 3)
            px = kInf, ++out->inf;
        else if (severity == 2)
            px = kNeg, ++out->negative;
        else if (severity == 1)
            px = kRefBad;
        else if (rel >= 1)
            px = kOver;
        else if (rel > 0)
            px = ramp(std::log10(rel));
        if (severity == 0) out->max_rel = std::max(out->max_rel, rel);
        out->severity[i] = static_cast<uint8_t>(severity);
        out->rgb[i * 3 + 0] = px.r, out->rgb[i * 3 + 1] = px.g, out->rgb[i * 3 + 2] = px.b;
    }
    return true;
}

namespace {

std::string base64(const std::string& in) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const uint32_t v = (uint32_t(uint8_t(in[i])) << 16) | (uint32_t(uint8_t(in[i + 1])) << 8) |
                           uint32_t(uint8_t(in[i + 2]));
        out += k[v >> 18], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += k[v & 63];
    }
    if (i + 1 == in.size()) {
        const uint32_t v = uint32_t(uint8_t(in[i])) << 16;
        out += k[v >> 18], out += k[(v >> 12) & 63], out += "==";
    } else if (i + 2 == in.size()) {
        const uint32_t v = (uint32_t(uint8_t(in[i])) << 16) | (uint32_t(uint8_t(in[i + 1])) << 8);
        out += k[v >> 18], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += '=';
    }
    return out;
}

std::string hex(Rgb c) {
    char b[8];
    std::snprintf(b, sizeof b, "#%02x%02x%02x", c.r, c.g, c.b);
    return b;
}

}  // namespace

std::string heatMapSvg(const HeatMap& h) {
    const int s = 3, mw = h.width * s, mh = h.height * s;
    const int left = 78, top = 44, bar_x = left + mw + 34, width = bar_x + 150,
              height = top + mh + 62;
    std::string o;
    char b[512];
    std::snprintf(b, sizeof b,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
                  "viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" font-size=\"12\">\n"
                  "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
                  width, height, width, height);
    o += b;
    std::snprintf(b, sizeof b,
                  "<text x=\"%d\" y=\"18\" font-size=\"15\" font-weight=\"bold\">%s (%s): CPU "
                  "float relative error</text>\n<text x=\"%d\" y=\"34\" font-size=\"11\">max "
                  "%.3g; NaN %zu, Inf %zu, negative %zu of %d pixels</text>\n",
                  left, xmlEscape(h.function).c_str(), xmlEscape(h.kind).c_str(), left, h.max_rel,
                  h.nan, h.inf, h.negative, h.width * h.height);
    o += b;
    // The map: nearest-neighbour scaling keeps one pixel one cell.
    std::snprintf(b, sizeof b,
                  "<image x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" "
                  "style=\"image-rendering:pixelated\" preserveAspectRatio=\"none\" "
                  "href=\"data:image/png;base64,",
                  left, top, mw, mh);
    o += b;
    o += base64(encodePng(h.width, h.height, h.rgb)) + "\"/>\n";
    std::snprintf(b, sizeof b,
                  "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"none\" "
                  "stroke=\"black\"/>\n",
                  left, top, mw, mh);
    o += b;
    // Markers: rows (right of the map) and columns (under it) that hold a failing pixel.
    for (int row = 0; row < h.height; ++row) {
        int worst = 0;
        for (int col = 0; col < h.width; ++col)
            worst = std::max<int>(worst, h.severity.empty() ? 0 : h.severity[row * h.width + col]);
        if (worst < 2) continue;
        const Rgb c = worst == 4 ? kNan : worst == 3 ? kInf : kNeg;
        std::snprintf(b, sizeof b,
                      "<rect x=\"%d\" y=\"%d\" width=\"10\" height=\"%d\" fill=\"%s\" "
                      "stroke=\"black\" stroke-width=\"0.5\"/>\n",
                      left + mw + 3, top + row * s, s, hex(c).c_str());
        o += b;
    }
    for (int col = 0; col < h.width; ++col) {
        int worst = 0;
        for (int row = 0; row < h.height; ++row)
            worst = std::max<int>(worst, h.severity.empty() ? 0 : h.severity[row * h.width + col]);
        if (worst < 2) continue;
        const Rgb c = worst == 4 ? kNan : worst == 3 ? kInf : kNeg;
        std::snprintf(b, sizeof b,
                      "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"6\" fill=\"%s\" "
                      "stroke=\"black\" stroke-width=\"0.5\"/>\n",
                      left + col * s, top + mh + 2, s, hex(c).c_str());
        o += b;
    }
    // Axes: five ticks each, at the pixel centres of the endpoints and between.
    for (int k = 0; k <= 4; ++k) {
        const double f = k / 4.0;
        const double xv = h.x_lo + (h.x_hi - h.x_lo) * f;
        const double px = left + (f * (h.width - 1) + 0.5) * s;
        std::snprintf(b, sizeof b,
                      "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"black\"/>"
                      "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%g</text>\n",
                      px, top + mh + 8, px, top + mh + 13, px, top + mh + 26, xv);
        o += b;
        if (h.y_lo == h.y_hi) continue;
        const double yv = h.y_lo + (h.y_hi - h.y_lo) * f;
        const double py = top + ((1 - f) * (h.height - 1) + 0.5) * s;
        std::snprintf(b, sizeof b,
                      "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"black\"/>"
                      "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n",
                      left - 5, py, left, py, left - 8, py + 4, yv);
        o += b;
    }
    std::snprintf(b, sizeof b, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">%s</text>\n",
                  left + mw / 2, top + mh + 44, xmlEscape(h.x_axis).c_str());
    o += b;
    std::snprintf(b, sizeof b,
                  "<text transform=\"translate(%d %d) rotate(-90)\" "
                  "text-anchor=\"middle\">%s</text>\n",
                  18, top + mh / 2, xmlEscape(h.y_axis).c_str());
    o += b;
    // The colour bar: log10 relative error from 0 (top) to kLogMin (bottom).
    o += "<defs><linearGradient id=\"bar\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
    for (int k = 0; k <= 8; ++k) {
        const double l = kLogMin * (1 - k / 8.0);
        std::snprintf(b, sizeof b, "<stop offset=\"%g\" stop-color=\"%s\"/>", k / 8.0,
                      hex(ramp(l)).c_str());
        o += b;
    }
    o += "</linearGradient></defs>\n";
    const int bar_h = mh - 110;
    std::snprintf(b, sizeof b,
                  "<rect x=\"%d\" y=\"%d\" width=\"18\" height=\"%d\" fill=\"url(#bar)\" "
                  "stroke=\"black\"/>\n<text x=\"%d\" y=\"%d\">log10 rel. error</text>\n",
                  bar_x, top, bar_h, bar_x - 20, top - 6);
    o += b;
    for (int k = 0; k <= 3; ++k) {
        const double l = kLogMin * k / 3.0;
        const double py = top + bar_h * (k / 3.0);
        std::snprintf(b, sizeof b, "<text x=\"%d\" y=\"%.1f\">%g</text>\n", bar_x + 24, py + 4,
                      l == 0 ? 0.0 : l);
        o += b;
    }
    const std::pair<Rgb, const char*> sw[] = {
        {kOver, ">= 1"}, {kExact, "exact"},  {kNan, "NaN"},
        {kInf, "Inf"},   {kNeg, "negative"}, {kRefBad, "reference not finite"}};
    int y = top + bar_h + 14;
    for (const auto& [c, what] : sw) {
        std::snprintf(b, sizeof b,
                      "<rect x=\"%d\" y=\"%d\" width=\"14\" height=\"12\" fill=\"%s\" "
                      "stroke=\"black\"/><text x=\"%d\" y=\"%d\">%s</text>\n",
                      bar_x, y, hex(c).c_str(), bar_x + 20, y + 11, what);
        o += b;
        y += 16;
    }
    return o + "</svg>\n";
}

}  // namespace facet::rt
