// A small SVG line chart (axes, ticks, labels, legend), written by hand: no dependency.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "facet/escape.h"
#include "facet/lab/energy.h"
#include "svg_util.h"

namespace facet::energy {

using svg::kColours;
using svg::niceStep;
using svg::num;

namespace {

std::string tickLabel(double v, double step) {
    char b[32];
    if (std::fabs(v) < 1e-9 * step) v = 0;  // no "-0"
    if (step >= 1)
        std::snprintf(b, sizeof b, "%.0f", v);
    else if (step >= 0.1)
        std::snprintf(b, sizeof b, "%.1f", v);
    else if (step >= 0.01)
        std::snprintf(b, sizeof b, "%.2f", v);
    else
        std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

}  // namespace

std::string svgLineChart(const SvgChart& chart) {
    // A logarithmic axis is a linear one over log10(y), with decade labels.
    SvgChart logged;
    if (chart.log_y) {
        logged = chart;
        for (SvgSeries& s : logged.series)
            for (double& y : s.y) y = y > 0 ? std::log10(y) : NAN;
        logged.reference_y = chart.reference_y > 0 ? std::log10(chart.reference_y) : NAN;
        logged.y_min = chart.y_min > 0 ? std::log10(chart.y_min) : -1;
        logged.y_max = chart.y_max > 0 ? std::log10(chart.y_max) : 0;
    }
    const SvgChart& c = chart.log_y ? logged : chart;
    const double W = 720, H = 440, left = 70, right = 170, top = 40, bottom = 55;
    const double pw = W - left - right, ph = H - top - bottom;
    double y0 = c.y_min, y1 = c.y_max;
    if (c.auto_y) {
        y0 = INFINITY, y1 = -INFINITY;
        for (const SvgSeries& s : c.series)
            for (double y : s.y)
                if (std::isfinite(y)) y0 = std::min(y0, y), y1 = std::max(y1, y);
        if (std::isfinite(c.reference_y))
            y0 = std::min(y0, c.reference_y), y1 = std::max(y1, c.reference_y);
        if (!std::isfinite(y0)) y0 = 0, y1 = 1;
        if (c.log_y) {
            y0 = std::floor(y0), y1 = std::ceil(y1);
        } else {
            y0 = std::min(y0, 0.0);
            const double pad = 0.05 * (y1 - y0 > 0 ? y1 - y0 : 1);
            y1 += pad;
        }
    }
    if (!(y1 > y0)) y1 = y0 + 1;
    const double x0 = c.x_min, x1 = c.x_max > c.x_min ? c.x_max : c.x_min + 1;
    auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
    auto Y = [&](double y) { return top + (1 - (y - y0) / (y1 - y0)) * ph; };

    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" viewBox=\"0 0 " << W << ' ' << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    o << "<text x=\"" << num(left + pw / 2)
      << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << xmlEscape(c.title)
      << "</text>\n";
    // Grid, ticks and labels.
    const double xs = niceStep(x1 - x0, 9),
                 ys = c.log_y ? std::max(1.0, std::ceil((y1 - y0) / 8)) : niceStep(y1 - y0, 8);
    for (double x = std::ceil(x0 / xs - 1e-9) * xs; x <= x1 + 1e-9 * xs; x += xs) {
        o << "<line x1=\"" << num(X(x)) << "\" y1=\"" << num(top) << "\" x2=\"" << num(X(x))
          << "\" y2=\"" << num(top + ph) << "\" stroke=\"#e8e8e8\"/>\n";
        o << "<line x1=\"" << num(X(x)) << "\" y1=\"" << num(top + ph) << "\" x2=\"" << num(X(x))
          << "\" y2=\"" << num(top + ph + 5) << "\" stroke=\"black\"/>\n";
        o << "<text x=\"" << num(X(x)) << "\" y=\"" << num(top + ph + 18)
          << "\" text-anchor=\"middle\">" << tickLabel(x, xs) << "</text>\n";
    }
    for (double y = std::ceil(y0 / ys - 1e-9) * ys; y <= y1 + 1e-9 * ys; y += ys) {
        o << "<line x1=\"" << num(left) << "\" y1=\"" << num(Y(y)) << "\" x2=\"" << num(left + pw)
          << "\" y2=\"" << num(Y(y)) << "\" stroke=\"#e8e8e8\"/>\n";
        o << "<line x1=\"" << num(left - 5) << "\" y1=\"" << num(Y(y)) << "\" x2=\"" << num(left)
          << "\" y2=\"" << num(Y(y)) << "\" stroke=\"black\"/>\n";
        o << "<text x=\"" << num(left - 8) << "\" y=\"" << num(Y(y) + 4)
          << "\" text-anchor=\"end\">" << (c.log_y ? "1e" + tickLabel(y, 1) : tickLabel(y, ys))
          << "</text>\n";
    }
    // Axes and their labels.
    o << "<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw)
      << "\" height=\"" << num(ph) << "\" fill=\"none\" stroke=\"black\"/>\n";
    o << "<text x=\"" << num(left + pw / 2) << "\" y=\"" << num(H - 12)
      << "\" text-anchor=\"middle\">" << xmlEscape(c.x_label) << "</text>\n";
    o << "<text transform=\"translate(18 " << num(top + ph / 2)
      << ") rotate(-90)\" text-anchor=\"middle\">" << xmlEscape(c.y_label) << "</text>\n";
    if (std::isfinite(c.reference_y) && c.reference_y >= y0 && c.reference_y <= y1)
        o << "<line x1=\"" << num(left) << "\" y1=\"" << num(Y(c.reference_y)) << "\" x2=\""
          << num(left + pw) << "\" y2=\"" << num(Y(c.reference_y))
          << "\" stroke=\"black\" stroke-dasharray=\"6 4\"/>\n";
    // Series and legend.
    for (size_t i = 0; i < c.series.size(); ++i) {
        const SvgSeries& s = c.series[i];
        const char* col = kColours[i % 10];
        o << "<polyline fill=\"none\" stroke=\"" << col << "\" stroke-width=\"1.8\" points=\"";
        for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
            if (!std::isfinite(s.y[k])) continue;
            const double y = std::min(std::max(s.y[k], y0), y1);
            o << num(X(s.x[k])) << ',' << num(Y(y)) << ' ';
        }
        o << "\"/>\n";
        const double ly = top + 10 + 18 * i;
        o << svg::legendEntry(left + pw + 12, ly, col, s.label);
    }
    o << "</svg>\n";
    return o.str();
}

}  // namespace facet::energy
