// The chart of `facet check`: per model, how far each float backend is from the double
// reference (max relative error, log scale), the lavapipe–CPU distance in ulps, and each pair's
// worst error against its derived bound (log scale, the tolerance line at 1).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "facet/escape.h"
#include "facet/runtime/check.h"

namespace facet::rt {

std::string checkChartSvg(const std::vector<ModelCheck>& checks) {
    // Two panels: the relative error (x from `left`, `plot` wide), then the error against the
    // bound (x from `left2`, `plot2` wide); the ulp distances in the margin between them.
    const int row = 22, left = 290, plot = 560, top = 60;
    const int left2 = left + plot + 190, plot2 = 300, width = left2 + plot2 + 60;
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
    s << "<text x='" << lx << "' y='38'>then: float backends against each other, max / p99 ulp; "
      << "bold = failed</text>\n";
    // The second panel's axis: log10 of error / bound, from 1e-6 to the decade above the largest
    // (at least 10, so the tolerance line at 1 is always inside).
    const double lo2 = -6;
    double worst_ratio = 0;
    for (const ModelCheck& c : checks)
        for (const PairReport& p : c.pairs)
            if (p.bounded && std::isfinite(p.max_over_bound))
                worst_ratio = std::max(worst_ratio, p.max_over_bound);
    const double hi2 = std::max(1.0, std::min(12.0, std::ceil(std::log10(worst_ratio * 1.0001))));
    auto x2 = [&](double ratio) {
        double l = ratio > 0 ? std::log10(ratio) : lo2;
        l = std::fmax(lo2, std::fmin(hi2, l));
        return left2 + (l - lo2) / (hi2 - lo2) * plot2;
    };
    s << "<text x='" << left2 << "' y='20' font-size='14'>worst error / its derived bound</text>"
      << "<text x='" << left2 << "' y='38'>every pair; above 1 it fails; = : identical floats "
      << "required</text>\n";
    for (int d = static_cast<int>(lo2); d <= static_cast<int>(hi2); ++d) {
        const double px = x2(std::pow(10.0, d));
        s << "<line x1='" << px << "' y1='" << top - 5 << "' x2='" << px << "' y2='" << height - 45
          << "' stroke='#ddd'/><text x='" << px << "' y='" << height - 30
          << "' text-anchor='middle'>1e" << d << "</text>\n";
    }
    s << "<line x1='" << x2(1) << "' y1='" << top - 12 << "' x2='" << x2(1) << "' y2='"
      << height - 45 << "' stroke='#d00' stroke-width='1.5' stroke-dasharray='6 3'/><text x='"
      << x2(1) + 3 << "' y='" << top - 4 << "' fill='#d00' font-size='10'>tolerance</text>\n";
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
            s << "<text x='" << left2 - 20 << "' y='" << y + 14
              << "' text-anchor='end' font-size='10'>" << right << "</text>\n";
        // The second panel: a bar per pair to its worst error / bound, or "=" where the pair had
        // to be identical (black when it was, bold red when not).
        const int pair_h = std::max(2, 15 / std::max<int>(1, static_cast<int>(c.pairs.size())));
        for (size_t k = 0; k < c.pairs.size(); ++k) {
            const PairReport& p = c.pairs[k];
            const int py = y + 3 + static_cast<int>(k) * (pair_h + 1);
            const bool vs_reference = !backendInfo(p.b).is_float;
            const char* col = vs_reference ? color(p.a) : "#555";
            if (!p.bounded) {
                s << "<text x='" << left2 + 2 << "' y='" << py + pair_h << "' font-size='10'"
                  << (p.pass() ? " fill='black'>" : " fill='#d00' font-weight='bold'>") << "= "
                  << backendName(p.a) << "–" << backendName(p.b) << "</text>\n";
                continue;
            }
            s << "<rect x='" << left2 << "' y='" << py << "' width='"
              << x2(p.max_over_bound) - left2 << "' height='" << pair_h << "' fill='" << col
              << "'/>\n";
            char v[32];
            std::snprintf(v, sizeof v, "%.3g", p.max_over_bound);
            s << "<text x='" << x2(p.max_over_bound) + 3 << "' y='" << py + pair_h
              << "' font-size='9' fill='" << col << "'" << (p.pass() ? "" : " font-weight='bold'")
              << ">" << v << "</text>\n";
        }
    }
    s << "<text x='" << left + plot / 2 << "' y='" << height - 10
      << "' text-anchor='middle'>relative error (log scale)</text>\n";
    s << "<text x='" << left2 + plot2 / 2 << "' y='" << height - 10
      << "' text-anchor='middle'>|a − b| / allowed (log scale; grey: vulkan–cpu)</text>\n";
    s << "</svg>\n";
    return s.str();
}

}  // namespace facet::rt
