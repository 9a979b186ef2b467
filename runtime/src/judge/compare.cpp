#include <algorithm>
#include <cmath>

#include "facet/runtime/judge.h"

namespace facet::rt {

PairReport comparePair(const std::string& name_a, const std::string& name_b,
                       const std::vector<double>& a, const std::vector<double>& b,
                       const std::vector<double>& allowed_abs, const std::string& tolerance_words,
                       const std::vector<uint8_t>* unstable) {
    PairReport r;
    r.a = name_a;
    r.b = name_b;
    r.tolerance = tolerance_words;
    r.values = a.size();
    double largest = 0;
    for (double x : b)
        if (std::isfinite(x)) largest = std::max(largest, std::fabs(x));
    const double floor = std::max(1e-6 * largest, 1e-30);
    std::vector<uint64_t> ulps(a.size());
    std::vector<PairReport::Worst> fails;
    for (size_t i = 0; i < a.size(); ++i) {
        float fa = static_cast<float>(a[i]), fb = static_cast<float>(b[i]);
        bool finite_a = std::isfinite(a[i]), finite_b = std::isfinite(b[i]);
        uint64_t u = ulpDistance(fa, fb);
        ulps[i] = u == UINT64_MAX ? 0 : u;
        PairReport::Worst w{i / 3, static_cast<int>(i % 3), a[i], b[i], allowed_abs[i], u};
        if (finite_a != finite_b || (!finite_a && !(fa == fb || (fa != fa && fb != fb)))) {
            ++r.nonfinite_mismatch;
            fails.push_back(w);
            continue;
        }
        if (!finite_a) continue;
        double diff = std::fabs(a[i] - b[i]);
        if (unstable && (*unstable)[i]) {
            ++r.unstable;
            ulps[i] = 0;
        } else {
            r.max_ulp = std::max(r.max_ulp, ulps[i]);
            r.max_rel = std::max(r.max_rel, diff / std::max(std::fabs(b[i]), floor));
        }
        bool ok = allowed_abs[i] == 0 ? fa == fb || (fa == 0 && fb == 0) : diff <= allowed_abs[i];
        if (!ok) {
            ++r.over_tolerance;
            fails.push_back(w);
        }
    }
    if (!ulps.empty()) {
        std::vector<uint64_t> sorted = ulps;
        size_t k = std::min(sorted.size() - 1,
                            static_cast<size_t>(0.99 * static_cast<double>(sorted.size())));
        std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
        r.p99_ulp = sorted[k];
    }
    // Failures first (largest excess over the tolerance), then the largest distances.
    std::sort(
        fails.begin(), fails.end(), [](const PairReport::Worst& x, const PairReport::Worst& y) {
            double ex = std::fabs(x.a - x.b) - x.allowed, ey = std::fabs(y.a - y.b) - y.allowed;
            if (std::isnan(ex) != std::isnan(ey)) return std::isnan(ex);
            return ex > ey;
        });
    for (size_t i = 0; i < fails.size() && r.worst.size() < 5; ++i) r.worst.push_back(fails[i]);
    if (r.worst.size() < 5) {
        std::vector<size_t> idx(a.size());
        for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
        size_t want = std::min<size_t>(5 - r.worst.size(), idx.size());
        std::partial_sort(idx.begin(), idx.begin() + want, idx.end(), [&](size_t x, size_t y) {
            return ulps[x] != ulps[y] ? ulps[x] > ulps[y] : x < y;
        });
        for (size_t j = 0; j < want; ++j) {
            size_t i = idx[j];
            if (ulps[i] == 0) break;
            bool dup = false;
            for (const auto& w : r.worst)
                dup |= w.sample == i / 3 && w.channel == static_cast<int>(i % 3);
            if (!dup)
                r.worst.push_back(
                    {i / 3, static_cast<int>(i % 3), a[i], b[i], allowed_abs[i], ulps[i]});
        }
    }
    return r;
}

}  // namespace facet::rt
