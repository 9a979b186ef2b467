// Accuracy against the exact reference (accuracy.h).
#include "facet/runtime/accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "facet/format.h"
#include "facet/layout.h"
#include "facet/runtime/exact.h"
#include "facet/runtime/parts.h"

namespace facet::rt {

bool AccuracyReport::fails() const {
    for (const AccuracyCell& c : cells)
        if (c.region == "all" && c.failing > 0) return true;
    return false;
}

const AccuracyCell* AccuracyReport::total(Backend b) const {
    for (const AccuracyCell& c : cells)
        if (c.backend == b && c.region == "all") return &c;
    return nullptr;
}

namespace {

uint64_t splitmix(uint64_t* s) {
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
double uniform(uint64_t* s) {
    return static_cast<double>(splitmix(s) >> 11) * 0x1p-53;
}

struct V3 {
    double x, y, z;
};
V3 add(V3 a, V3 b, double t) {
    return {a.x + t * b.x, a.y + t * b.y, a.z + t * b.z};
}
V3 unit(V3 a) {
    double l = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    return {a.x / l, a.y / l, a.z / l};
}
V3 crossV(V3 a, V3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

}  // namespace

SampleSet nearMirrorSamples(const std::vector<ParamSpec>& params, size_t n, uint64_t seed) {
    SampleSet s;
    s.columns = sampleColumns(params);
    const RecordLayout layout(params, true);
    s.stride = layout.floats;
    s.data.assign(n * s.stride, 0.0f);
    s.region.assign(n, static_cast<uint8_t>(Region::User));
    uint64_t st = seed * 0x2545f4914f6cdd1dull + 77;
    for (size_t i = 0; i < n; ++i) {
        float* r = s.data.data() + i * s.stride;
        // Parameters first: the tilt is a multiple of the smallest width.
        double width = 1;
        for (size_t p = 0; p < params.size(); ++p) {
            const ParamSpec& ps = params[p];
            for (uint32_t lane = 0; lane < ps.lanes(); ++lane) {
                double u = uniform(&st), v;
                if (ps.type == Type::Bool) {
                    v = u < 0.5 ? 0 : 1;
                } else if (ps.role == Role::Width || ps.role == Role::Roughness) {
                    double a = std::pow(10.0, -1 - 3 * u);  // alpha in [1e-4, 1e-1]
                    v = ps.role == Role::Roughness ? std::sqrt(a) : a;
                    if (ps.has_range) v = std::min(std::max(v, ps.lo), ps.hi);
                    width = std::min(width, ps.role == Role::Roughness ? v * v : v);
                } else {
                    v = sampleParamLane(ps, static_cast<int>(lane), u);
                }
                r[layout.offset[p] + lane] = static_cast<float>(v);
            }
        }
        // A random frame (N, T, B); H tilted from N by theta = t · width, t in [0, 3] (one in
        // eight exactly at the mirror); L and V at psi in [0, 80°] either side of H.
        V3 n0 = unit({uniform(&st) - 0.5, uniform(&st) - 0.5, uniform(&st) - 0.5});
        if (i % 8 == 0) n0 = {0, 0, 1};
        V3 helper = std::fabs(n0.x) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0};
        V3 t = unit(crossV(helper, n0)), b = crossV(n0, t);
        const double theta = (i % 8 == 1) ? 0 : 3 * width * uniform(&st);
        const double phi = 2 * M_PI * uniform(&st);
        V3 h = unit(
            add(add(n0, t, std::tan(theta) * std::cos(phi)), b, std::tan(theta) * std::sin(phi)));
        V3 ht = unit(crossV(h, i % 8 == 0 ? t : unit(crossV(h, add(t, b, uniform(&st))))));
        const double psi = 80.0 / 180.0 * M_PI * uniform(&st);
        V3 l = unit(add({h.x * std::cos(psi), h.y * std::cos(psi), h.z * std::cos(psi)}, ht,
                        std::sin(psi)));
        V3 v = unit(add({h.x * std::cos(psi), h.y * std::cos(psi), h.z * std::cos(psi)}, ht,
                        -std::sin(psi)));
        const V3 vecs[4] = {n0, l, v, t};
        for (int g = 0; g < 4; ++g) {
            r[3 * g] = static_cast<float>(vecs[g].x);
            r[3 * g + 1] = static_cast<float>(vecs[g].y);
            r[3 * g + 2] = static_cast<float>(vecs[g].z);
        }
    }
    return s;
}

AccuracyReport judgeAccuracy(const Function& f64, const SampleSet& samples,
                             const std::vector<std::string>& region_names,
                             const std::vector<std::pair<Backend, std::vector<double>>>& values,
                             const AccuracyOptions& options, FacetBatchF64 compiled) {
    AccuracyReport rep;
    rep.ran = true;
    rep.k = options.k;
    rep.fail_above = options.fail_above;
    rep.arithmetic = options.arithmetic;
    const size_t n = samples.count();
    rep.samples = n;
    const auto t0 = std::chrono::steady_clock::now();
    // Every sample alone, in blocks of kBlock taken by whichever core is free (an evaluator per
    // block: it holds its working numbers). Blocks, not halves: a sample's cost varies many times
    // over (about a tenth of the library's fall back to MPFR), and two halves left a core waiting
    // (the stage took about a third longer). The result does not depend on the split.
    constexpr size_t kBlock = 32;
    std::vector<ExactSample> exact(n);
    forEachIndex((n + kBlock - 1) / kBlock, [&](size_t b) {
        ExactEvaluator ex(f64, kExactBits, options.arithmetic);
        ex.setCompiledDouble(compiled);
        for (size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i)
            exact[i] = ex.sample(samples.record(i));
    });
    double largest = 0;
    for (const ExactSample& e : exact)
        for (double v : e.value)
            if (std::isfinite(v)) largest = std::max(largest, std::fabs(v));
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The relative error's floor, as the pairs': 1e-6 of the largest exact |value|.
    const double floor = std::max(1e-6 * largest, std::numeric_limits<double>::min());
    const size_t lanes = std::max<size_t>(1, std::min<size_t>(3, f64.outputs.size()));
    for (const auto& [backend, got] : values) {
        std::map<std::string, AccuracyCell> cells;
        std::map<std::string, std::vector<double>> rels;
        std::map<std::string, double> worst_score;
        for (size_t i = 0; i < n; ++i) {
            const std::string& reg = i < region_names.size() ? region_names[i] : "?";
            for (size_t c = 0; c < lanes; ++c) {
                const double e = exact[i].value[c];
                if (!std::isfinite(e)) continue;
                const double g = got[i * 3 + c];
                const double kappa = exact[i].kappa[c];
                const double rel = std::isfinite(g)
                                       ? std::fabs(g - e) / std::max(std::fabs(e), floor)
                                       : std::numeric_limits<double>::infinity();
                const double allowance =
                    options.k * std::max(kappa, 1.0) * kFloatUnitRoundoff;  // Inf if kappa is
                const double score = rel / allowance;
                for (const std::string& key : {std::string("all"), reg}) {
                    AccuracyCell& cell = cells[key];
                    cell.backend = backend;
                    cell.region = key;
                    ++cell.values;
                    rels[key].push_back(rel);
                    cell.max_rel = std::max(cell.max_rel, rel);
                    if (std::isfinite(kappa))
                        cell.max_kappa_u = std::max(cell.max_kappa_u, kappa * kFloatUnitRoundoff);
                    auto worstValue = [&] {
                        const float* r = samples.record(i);
                        return AccuracyCell::Worst{i,
                                                   static_cast<int>(c),
                                                   g,
                                                   e,
                                                   exact[i].as_given[c],
                                                   rel,
                                                   kappa * kFloatUnitRoundoff,
                                                   std::vector<float>(r, r + samples.stride)};
                    };
                    if (kappa * kFloatUnitRoundoff <= 1e-6 &&
                        (cell.worst_conditioned.inputs.empty() || rel > cell.max_rel_conditioned)) {
                        cell.max_rel_conditioned = rel;
                        cell.worst_conditioned = worstValue();
                    }
                    if (score > 1) {
                        ++cell.avoidable;
                        cell.max_avoidable = std::max(cell.max_avoidable, rel);
                        if (rel > options.fail_above) ++cell.failing;
                    }
                    auto it = worst_score.find(key);
                    if (it == worst_score.end() || score > it->second) {
                        worst_score[key] = score;
                        cell.worst = worstValue();
                    }
                }
            }
        }
        auto emit = [&](const std::string& key) {
            AccuracyCell cell = cells[key];
            std::vector<double>& r = rels[key];
            if (!r.empty()) {
                size_t at = std::min(r.size() - 1, static_cast<size_t>(0.99 * r.size()));
                std::nth_element(r.begin(), r.begin() + at, r.end());
                cell.p99_rel = r[at];
            }
            rep.cells.push_back(std::move(cell));
        };
        if (cells.count("all")) emit("all");
        for (const auto& kv : cells)
            if (kv.first != "all") emit(kv.first);
    }
    return rep;
}

namespace {

std::string jnum(double v) {
    if (!std::isfinite(v)) return v != v ? "\"nan\"" : v > 0 ? "\"inf\"" : "\"-inf\"";
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}
std::string record(const std::vector<float>& r) {
    std::string s;
    for (size_t i = 0; i < r.size(); ++i) {
        char b[24];
        std::snprintf(b, sizeof b, "%s%.9g", i ? "," : "", r[i]);
        s += b;
    }
    return s;
}

}  // namespace

std::string accuracyMarkdown(const std::vector<std::pair<std::string, AccuracyReport>>& reports) {
    std::string s =
        "| function | backend | region | values | max rel | p99 rel | max κ·u | avoidable | "
        "worst (got / exact, κ·u) | worst sample (n, l, v, t, parameters) |\n"
        "|---|---|---|---:|---:|---:|---:|---:|---|---|\n";
    for (const auto& [name, rep] : reports)
        for (const AccuracyCell& c : rep.cells)
            s += "| " + name + " | " + backendName(c.backend) + " | " + c.region + " | " +
                 std::to_string(c.values) + " | " + sigDigits(c.max_rel, 3) + " | " +
                 sigDigits(c.p99_rel, 3) + " | " + sigDigits(c.max_kappa_u, 3) + " | " +
                 (c.avoidable ? "**yes** (" + std::to_string(c.avoidable) + ")" : "no") + " | " +
                 sigDigits(c.worst.got, 3) + " / " + sigDigits(c.worst.exact, 3) + ", " +
                 sigDigits(c.worst.kappa_u, 3) + " | `" + record(c.worst.inputs) + "` |\n";
    return s;
}

namespace {

std::string worstJson(const AccuracyCell::Worst& w) {
    if (w.inputs.empty()) return "null";
    return "{\"sample\": " + std::to_string(w.sample) +
           ", \"channel\": " + std::to_string(w.channel) + ", \"got\": " + jnum(w.got) +
           ", \"exact\": " + jnum(w.exact) + ", \"as_given\": " + jnum(w.as_given) +
           ", \"rel\": " + jnum(w.rel) + ", \"kappa_u\": " + jnum(w.kappa_u) + ", \"inputs\": [" +
           record(w.inputs) + "]}";
}

}  // namespace

std::string accuracyJson(const std::vector<std::pair<std::string, AccuracyReport>>& reports) {
    std::string s = "{\n";
    for (size_t m = 0; m < reports.size(); ++m) {
        const AccuracyReport& rep = reports[m].second;
        s += "  \"" + reports[m].first + "\": {\"samples\": " + std::to_string(rep.samples) +
             ", \"seconds\": " + jnum(rep.seconds) + ", \"k\": " + jnum(rep.k) +
             ", \"fail_above\": " + jnum(rep.fail_above) +
             ", \"fails\": " + (rep.fails() ? "true" : "false") + ", \"cells\": [\n";
        for (size_t i = 0; i < rep.cells.size(); ++i) {
            const AccuracyCell& c = rep.cells[i];
            s += std::string("    {\"backend\": \"") + backendName(c.backend) +
                 "\", \"region\": \"" + c.region + "\", \"values\": " + std::to_string(c.values) +
                 ", \"max_rel\": " + jnum(c.max_rel) + ", \"p99_rel\": " + jnum(c.p99_rel) +
                 ", \"max_kappa_u\": " + jnum(c.max_kappa_u) +
                 ", \"max_rel_conditioned\": " + jnum(c.max_rel_conditioned) +
                 ", \"avoidable\": " + std::to_string(c.avoidable) +
                 ", \"max_avoidable_rel\": " + jnum(c.max_avoidable) +
                 ", \"failing\": " + std::to_string(c.failing) +
                 ", \"worst\": " + worstJson(c.worst) +
                 ", \"worst_conditioned\": " + worstJson(c.worst_conditioned) + "}" +
                 (i + 1 < rep.cells.size() ? ",\n" : "\n");
        }
        s += std::string("  ]}") + (m + 1 < reports.size() ? ",\n" : "\n");
    }
    return s + "}\n";
}

}  // namespace facet::rt
