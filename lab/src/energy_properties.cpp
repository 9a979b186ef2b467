// Reciprocity f(L, V) = f(V, L) and non-negativity of every function of a unit, in double, on
// deterministic samples.
#include <algorithm>
#include <cmath>

#include "facet/lab/energy.h"

namespace facet::energy {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Directions over the upper hemisphere: cos(theta) on a grid from 1e-3 (grazing) to 1, phi in
// steps of 40 degrees (not a divisor of 90: no sample pair is accidentally mirror-symmetric).
std::vector<Vec3> directions() {
    const double cosines[] = {1e-3, 0.01, 0.05, 0.15, 0.3, 0.5, 0.7, 0.85, 0.95, 1.0};
    std::vector<Vec3> d;
    for (double c : cosines) {
        const double s = std::sqrt(std::max(0.0, 1 - c * c));
        for (int k = 0; k < (c == 1.0 ? 1 : 9); ++k) {
            const double phi = (40.0 * k + 10) * kPi / 180;
            d.push_back({s * std::cos(phi), s * std::sin(phi), c});
        }
    }
    return d;
}

// Points of a parameter's declared domain: [lo, hi] log-spaced where lo > 0 and hi / lo >= 100
// (exponents), else lo + {0.1, 0.5, 1} (hi - lo) and lo itself where lo > 0 (alpha = 0 is a
// degenerate mirror the stability matrix covers; here the formulas are judged where defined).
std::vector<double> paramPoints(const IrParam& p) {
    if (!p.has_range) return {p.default_value[0]};
    const double lo = p.lo, hi = p.hi;
    if (lo > 0 && hi / lo >= 100) return {lo, std::sqrt(lo * hi), hi};
    std::vector<double> v;
    if (lo > 0) v.push_back(lo);
    for (double t : {0.1, 0.5, 1.0}) v.push_back(lo + t * (hi - lo));
    return v;
}

const char* kindName(const Function& fn) {
    switch (fn.kind) {
        case Function::Kind::Model:
            return "model";
        case Function::Kind::Material:
            return "material";
        case Function::Kind::Term:
            return "term";
        case Function::Kind::TermVis:
            return "term vis";
    }
    return "?";
}

}  // namespace

std::vector<FunctionProperties> functionProperties(const Library& lib) {
    const std::vector<Vec3> dirs = directions();
    const size_t nd = dirs.size();
    std::vector<Vec3> L, V;
    for (size_t i = 0; i < nd; ++i)
        for (size_t j = 0; j < nd; ++j) L.push_back(dirs[i]), V.push_back(dirs[j]);
    const size_t pairs = L.size();

    std::vector<FunctionProperties> out;
    for (const Function& fn : lib.functions()) {
        FunctionProperties r;
        r.name = fn.name;
        r.kind = kindName(fn);
        // Every combination of the parameters' points (each parameter's lanes equal).
        std::vector<std::vector<double>> sets = {{}};
        for (const IrParam& p : fn.params) {
            std::vector<std::vector<double>> next;
            for (const auto& s : sets)
                for (double v : paramPoints(p)) {
                    auto t = s;
                    for (uint32_t l = 0; l < p.lanes(); ++l) t.push_back(v);
                    next.push_back(std::move(t));
                }
            sets = std::move(next);
        }
        std::vector<double> a(3 * pairs), b(3 * pairs);
        std::vector<double> all_a, all_b;
        std::vector<size_t> pair_of;
        for (const auto& s : sets) {
            Brdf f;
            f.name = fn.name;
            f.factors = {Factor{&fn, s}};
            evaluateBrdf(lib, f, pairs, L.data(), V.data(), a.data());
            evaluateBrdf(lib, f, pairs, V.data(), L.data(), b.data());
            all_a.insert(all_a.end(), a.begin(), a.end());
            all_b.insert(all_b.end(), b.begin(), b.end());
        }
        r.samples = sets.size() * pairs;
        double scale = 0;
        bool first = true;
        for (size_t i = 0; i < all_a.size(); ++i)
            for (double x : {all_a[i], all_b[i]}) {
                if (std::isnan(x)) {
                    ++r.nan;
                    continue;
                }
                if (std::isinf(x)) {
                    ++r.inf;
                    continue;
                }
                if (x < 0) ++r.negative;
                if (first || x < r.min_value) r.min_value = x;
                first = false;
                scale = std::max(scale, std::fabs(x));
            }
        const double floor = std::max(1e-12 * scale, 1e-300);
        for (size_t i = 0; i < all_a.size(); ++i) {
            const double x = all_a[i], y = all_b[i];
            if (!std::isfinite(x) || !std::isfinite(y)) continue;
            const double rel = std::fabs(x - y) / std::max({std::fabs(x), std::fabs(y), floor});
            if (rel > r.max_rel_asymmetry) {
                r.max_rel_asymmetry = rel;
                const size_t p = (i / 3) % pairs;
                r.worst_l = L[p], r.worst_v = V[p];
            }
        }
        r.reciprocal = r.max_rel_asymmetry <= 1e-9;
        out.push_back(r);
    }
    return out;
}

}  // namespace facet::energy
