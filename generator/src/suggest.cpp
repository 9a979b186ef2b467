#include "facet/suggest.h"

#include <algorithm>
#include <cctype>

namespace facet {

namespace {

// Optimal string alignment distance (Damerau-Levenshtein without repeated edits of one span).
size_t editDistance(const std::string& a, const std::string& b) {
    const size_t n = a.size(), m = b.size();
    std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1, 0));
    for (size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (size_t j = 0; j <= m; ++j) d[0][j] = j;
    auto lower = [](char c) { return std::tolower(static_cast<unsigned char>(c)); };
    for (size_t i = 1; i <= n; ++i)
        for (size_t j = 1; j <= m; ++j) {
            const size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
                lower(a[i - 2]) == lower(b[j - 1]))
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

}  // namespace

std::string nearestName(const std::string& name, const std::vector<std::string>& candidates) {
    const size_t limit = name.size() <= 4 ? 1 : name.size() <= 8 ? 2 : 3;
    std::string best;
    size_t best_d = limit + 1;
    for (const std::string& c : candidates) {
        if (c == name) continue;
        const size_t d = editDistance(name, c);
        if (d < best_d) {
            best_d = d;
            best = c;
        }
    }
    return best;
}

std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates) {
    const std::string n = nearestName(name, candidates);
    return n.empty() ? "" : " (did you mean '" + n + "'?)";
}

}  // namespace facet
