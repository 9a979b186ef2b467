// Pieces the lab's hand-written SVG charts share (svg_chart.cpp's line charts, lobes.cpp's polar
// plots) and its reports use: number formatting, tick steps, the colour cycle and a legend
// entry.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "facet/escape.h"
#include "facet/format.h"

namespace facet::svg {

/// A coordinate with two decimals.
inline std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return b;
}

/// A "nice" step (1, 2 or 5 times a power of ten) for about `n` ticks over `span`; 1 for an
/// empty, negative or non-finite span.
inline double niceStep(double span, int n) {
    if (!(span > 0) || !std::isfinite(span)) return 1;
    const double raw = span / n, p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10 * p;
}

/// The series colours, in order (matplotlib's tab10).
inline constexpr const char* kColours[10] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                             "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

/// A legend entry at (x, y): a short line in the series' colour and its label after it.
inline std::string legendEntry(double x, double y, const char* colour, const std::string& label) {
    return "<line x1=\"" + num(x) + "\" y1=\"" + num(y) + "\" x2=\"" + num(x + 24) + "\" y2=\"" +
           num(y) + "\" stroke=\"" + colour + "\" stroke-width=\"2\"/>\n<text x=\"" + num(x + 30) +
           "\" y=\"" + num(y + 4) + "\">" + xmlEscape(label) + "</text>\n";
}

}  // namespace facet::svg
