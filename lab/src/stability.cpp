// The stability matrix: every function over every region on every backend (stability.h).
#include "facet/lab/stability.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace facet::rt {

namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

bool wanted(const StabilityOptions& o, const std::string& name) {
    return o.only.empty() || std::find(o.only.begin(), o.only.end(), name) != o.only.end();
}

}  // namespace

std::string stabilityKind(const UnitCode& code, const Function& fn) {
    switch (fn.kind) {
        case Function::Kind::Model:
            return "model";
        case Function::Kind::Material:
            return "material";
        case Function::Kind::TermVis:
            return "G-vis";
        case Function::Kind::Term:
            break;
    }
    for (const TermDecl* t : code.unit.terms)
        if (t->name == fn.name) return termKindName(t->kind);
    return "term";
}

namespace {

/// True if a sample of `s` has a parameter lane outside the parameter's declared range (as
/// float: the bounds rounded to float, as the records are).
bool leavesDomain(const Function& fn, const SampleSet& s) {
    uint32_t at = 12;
    for (const IrParam& p : fn.params) {
        if (p.has_range && p.type != Type::Bool) {
            const float lo = static_cast<float>(p.lo), hi = static_cast<float>(p.hi);
            for (size_t k = 0; k < s.count(); ++k)
                for (uint32_t c = 0; c < p.lanes(); ++c) {
                    const float v = s.record(k)[at + c];
                    if (v < lo || v > hi) return true;
                }
        }
        at += p.lanes();
    }
    return false;
}

}  // namespace

std::vector<const StabilityCell*> StabilityMatrix::failures() const {
    std::vector<const StabilityCell*> out;
    for (const StabilityCell& c : cells)
        if (!c.clean() && !c.outside_domain) out.push_back(&c);
    return out;
}

std::vector<const StabilityCell*> StabilityMatrix::outsideDomain() const {
    std::vector<const StabilityCell*> out;
    for (const StabilityCell& c : cells)
        if (!c.clean() && c.outside_domain) out.push_back(&c);
    return out;
}

const StabilityCell* StabilityMatrix::find(const std::string& function, const std::string& region,
                                           const std::string& backend) const {
    for (const StabilityCell& c : cells)
        if (c.function == function && c.region == region && c.backend == backend) return &c;
    return nullptr;
}

bool runStability(Checker& checker, const UnitCode& code, const StabilityOptions& opts,
                  StabilityMatrix* out, std::string* error) {
    double t0 = now();
    out->cells.clear();
    out->backends.clear();
    out->samples_per_region = opts.samples_per_region;
    out->seed = opts.seed;
    out->device = checker.vulkan() ? checker.vulkan()->device().name : "";
    for (const std::string& b : opts.backends) {
        if (b == "vulkan" && !checker.vulkan()) continue;
        if (b != "vulkan" && b != "cpu" && b != "reference")
            return *error = "unknown backend '" + b + "' (vulkan, cpu or reference)", false;
        out->backends.push_back(b);
    }
    for (size_t i = 0; i < code.f32.size(); ++i) {
        const Function& fn = code.f32[i];
        if (!wanted(opts, fn.name)) continue;
        // All regions of the function in one sample set: one run per backend.
        std::vector<std::string> regions = stabilityRegions(fn);
        SampleSet all;
        std::vector<size_t> begin;
        std::vector<bool> outside;
        for (const std::string& r : regions) {
            SampleSet s = stabilitySamples(fn, r, opts.samples_per_region, opts.seed);
            outside.push_back(leavesDomain(fn, s));
            if (all.data.empty()) all.stride = s.stride, all.columns = s.columns;
            begin.push_back(all.count());
            all.data.insert(all.data.end(), s.data.begin(), s.data.end());
            all.region.insert(all.region.end(), s.region.begin(), s.region.end());
        }
        begin.push_back(all.count());
        std::vector<double> ref;
        if (!checker.eval(code, i, all, "reference", &ref, error))
            return *error = fn.name + ": " + *error, false;
        const size_t lanes = std::min<size_t>(3, std::max<size_t>(1, fn.outputs.size()));
        const std::string kind = stabilityKind(code, fn);
        std::vector<std::vector<StabilityCell>> grid(regions.size());  // [region][backend]
        for (const std::string& b : out->backends) {
            std::vector<double> got;
            if (b == "reference") {
                got = ref;
            } else if (!checker.eval(code, i, all, b, &got, error)) {
                return *error = fn.name + " on " + b + ": " + *error, false;
            }
            for (size_t r = 0; r < regions.size(); ++r) {
                StabilityCell c;
                c.function = fn.name;
                c.kind = kind;
                c.region = regions[r];
                c.backend = b;
                c.outside_domain = outside[r];
                c.unguarded = !fn.traits.unguarded_of.empty();
                c.samples = begin[r + 1] - begin[r];
                for (size_t k = begin[r]; k < begin[r + 1]; ++k) {
                    bool failed = false;
                    double failed_value = 0;
                    for (size_t ch = 0; ch < lanes; ++ch) {
                        double a = got[k * 3 + ch], e = ref[k * 3 + ch];
                        ++c.values;
                        bool bad = false;
                        if (std::isnan(a))
                            ++c.nan, bad = true;
                        else if (std::isinf(a))
                            ++c.inf, bad = true;
                        else if (a < 0)
                            ++c.negative, bad = true;
                        if (bad && !failed) failed = true, failed_value = a;
                        if (!std::isfinite(a) || !std::isfinite(e)) continue;
                        ++c.compared;
                        double d = std::abs(a - e);
                        double rel = e != 0 ? d / std::abs(e) : (a != 0 ? 1.0 : 0.0);
                        c.max_abs = std::max(c.max_abs, d);
                        c.max_rel = std::max(c.max_rel, rel);
                    }
                    if (failed && c.first_failure.empty()) {
                        c.first_failure.assign(all.record(k), all.record(k) + all.stride);
                        c.first_failure_value = failed_value;
                    }
                }
                grid[r].push_back(std::move(c));
            }
        }
        for (std::vector<StabilityCell>& row : grid)
            for (StabilityCell& c : row) out->cells.push_back(std::move(c));
    }
    out->seconds = now() - t0;
    return true;
}

}  // namespace facet::rt
