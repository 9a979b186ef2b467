// The chart of `facet check`: per model, how far each float backend is from the double
// reference (p99 and max relative error, log scale) and the lavapipe–CPU distance in ulps.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "facet/escape.h"
#include "facet/runtime/check.h"

namespace facet::rt {

std::string checkChartSvg(const std::vector<ModelCheck>& checks) {
    const int row = 22, left = 290, width = 1000, plot = width - left - 150, top = 60;
    const int height = top + static_cast<int>(checks.size()) * row + 60;
    // x axis: log10 of the relative error, from 1e-9 to the decade above the largest error (at
    // least 1): no bar is clipped (a relative error of 26.4 reads as 26.4, not as 1).
    const double lo = -9;
    double largest = 0;
    for (const ModelCheck& c : checks)
        for (const PairReport& p : c.pairs)
            if (std::isfinite(p.max_rel)) largest = std::max(largest, p.max_rel);
    const double hi = largest > 1 ? std::min(12.0, std::ceil(std::log10(largest))) : 0;
    auto x = [&](double rel) {
        double l = rel > 0 ? std::log10(rel) : lo;
        l = std::fmax(lo, std::fmin(hi, l));
        return left + (l - lo) / (hi - lo) * plot;
    };
    std::ostringstream s;
    s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
         "fill='white'/>\n";
    s << "<text x='20' y='20' font-size='14'>facet check: max relative error against the double "
         "reference"
      << " (values at unstable branches left out)</text>\n";
    // A bar per float backend against the reference; on the right, the float pairs' ulps.
    static const char* kColors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
    std::vector<Backend> bars;
    for (const ModelCheck& c : checks)
        for (const PairReport& p : c.pairs)
            if (!backendInfo(p.b).is_float &&
                std::find(bars.begin(), bars.end(), p.a) == bars.end())
                bars.push_back(p.a);
    auto color = [&](Backend b) {
        size_t i = std::find(bars.begin(), bars.end(), b) - bars.begin();
        return kColors[i % 4];
    };
    int lx = left;
    for (Backend b : bars) {
        s << "<text x='" << lx << "' y='38' fill='" << color(b) << "'>&#9632; " << backendName(b)
          << "</text>";
        lx += 110;
    }
    s << "<text x='" << lx << "' y='38'>right: float backends against each other, max / p99 ulp; "
      << "bold = failed</text>\n";
    for (int d = static_cast<int>(lo); d <= static_cast<int>(hi); ++d) {
        double px = x(std::pow(10.0, d));
        s << "<line x1='" << px << "' y1='" << top - 5 << "' x2='" << px << "' y2='" << height - 45
          << "' stroke='#ddd'/><text x='" << px << "' y='" << height - 30
          << "' text-anchor='middle'>1e" << d << "</text>\n";
    }
    for (size_t i = 0; i < checks.size(); ++i) {
        const ModelCheck& c = checks[i];
        int y = top + static_cast<int>(i) * row;
        s << "<text x='" << left - 8 << "' y='" << y + 14 << "' text-anchor='end'"
          << (c.pass() ? "" : " font-weight='bold'") << ">" << xmlEscape(c.name) << "</text>\n";
        const int bar_h = bars.empty() ? 7 : std::max(2, 15 / static_cast<int>(bars.size()));
        std::string right;
        for (const PairReport& p : c.pairs) {
            if (backendInfo(p.b).is_float) {
                right += (right.empty() ? "" : ", ") + std::to_string(p.max_ulp) + " / " +
                         std::to_string(p.p99_ulp);
                continue;
            }
            size_t k = std::find(bars.begin(), bars.end(), p.a) - bars.begin();
            s << "<rect x='" << left << "' y='" << y + 3 + static_cast<int>(k) * (bar_h + 1)
              << "' width='" << x(p.max_rel) - left << "' height='" << bar_h << "' fill='"
              << color(p.a) << "'/>\n";
            // The value itself at the bar's end.
            char v[32];
            std::snprintf(v, sizeof v, "%.3g", p.max_rel);
            s << "<text x='" << x(p.max_rel) + 3 << "' y='"
              << y + 3 + static_cast<int>(k) * (bar_h + 1) + bar_h << "' font-size='9' fill='"
              << color(p.a) << "'>" << v << "</text>\n";
        }
        if (!right.empty())
            s << "<text x='" << width - 10 << "' y='" << y + 14
              << "' text-anchor='end' font-size='10'>" << right << "</text>\n";
    }
    s << "<text x='" << left + plot / 2 << "' y='" << height - 10
      << "' text-anchor='middle'>relative error (log scale)</text>\n";
    s << "</svg>\n";
    return s.str();
}

}  // namespace facet::rt
