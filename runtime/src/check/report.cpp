// Reports of `facet check`: the table, the worst samples, the JSON document.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/format.h"
#include "facet/runtime/check.h"

namespace facet::rt {

namespace {

std::string ulpText(const PairReport& p) {
    return std::to_string(p.max_ulp) + " / " + (p.p99_exact ? "" : "<=") +
           std::to_string(p.p99_ulp);
}

std::string pairLabel(const PairReport& p) {
    return std::string(backendInfo(p.a).label) + "-" + backendInfo(p.b).label;
}

bool toReference(const PairReport& p) {
    return !backendInfo(p.b).is_float;
}

}  // namespace

std::string formatCheckTable(const std::vector<ModelCheck>& checks) {
    // Columns from the pairs that ran: an ulp column (max / p99) per pair, and a relative-error
    // column per pair against the reference.
    std::vector<CheckPair> columns;
    for (const ModelCheck& c : checks)
        for (const PairReport& p : c.pairs) {
            bool have = false;
            for (const CheckPair& q : columns) have |= q.a == p.a && q.b == p.b;
            if (!have) columns.push_back({p.a, p.b});
        }
    std::ostringstream out;
    char cell[128];
    std::string head, sub;
    std::snprintf(cell, sizeof cell, "%-40s %9s %5s", "model", "samples", "exp?");
    head = cell;
    sub = std::string(head.size(), ' ');
    for (const CheckPair& q : columns) {
        PairReport p;
        p.a = q.a, p.b = q.b;
        std::snprintf(cell, sizeof cell, " %15s", (pairLabel(p) + " ulp").c_str());
        head += cell;
        std::snprintf(cell, sizeof cell, " %15s", "(max / p99)");
        sub += cell;
        if (toReference(p)) {
            std::snprintf(cell, sizeof cell, " %11s", (pairLabel(p) + " rel").c_str());
            head += cell;
            sub += std::string(12, ' ');
        }
    }
    std::snprintf(cell, sizeof cell, " %7s %s\n", "bad", "result");
    out << head << cell;
    while (!sub.empty() && sub.back() == ' ') sub.pop_back();
    out << sub << "\n";
    for (const ModelCheck& c : checks) {
        size_t bad = 0;
        for (const PairReport& p : c.pairs) bad += p.nonfinite_mismatch + p.over_tolerance;
        std::snprintf(cell, sizeof cell, "%-40s %9zu %5s", c.name.c_str(), c.samples,
                      c.transcendental ? "yes" : "no");
        std::string line = cell;
        for (const CheckPair& q : columns) {
            const PairReport* p = c.pair(q.a, q.b);
            std::snprintf(cell, sizeof cell, " %15s", p ? ulpText(*p).c_str() : "-");
            line += cell;
            if (!backendInfo(q.b).is_float) {
                std::snprintf(cell, sizeof cell, " %11s",
                              p ? sigDigits(p->max_rel, 3).c_str() : "-");
                line += cell;
            }
        }
        std::snprintf(cell, sizeof cell, " %7zu %s\n", bad, c.pass() ? "ok" : "FAIL");
        out << line << cell;
    }
    return out.str();
}

static std::string recordRow(const std::vector<float>& r) {
    std::string row;
    for (size_t c = 0; c < r.size(); ++c) row += (c ? "," : "") + sigDigits(r[c], 9);
    return row;
}

std::string formatWorstSamples(const ModelCheck& c) {
    std::ostringstream out;
    for (const PairReport& p : c.pairs) {
        if (p.pass() || p.worst.empty()) continue;
        const char *a = backendName(p.a), *b = backendName(p.b);
        out << "  " << c.name << ": " << a << " vs " << b << ": " << p.nonfinite_mismatch
            << " NaN/Inf mismatches, " << p.over_tolerance << " values over tolerance ("
            << p.tolerance << ")\n";
        out << "    worst samples (reproduce with facet eval; columns: ";
        for (size_t k = 0; k < c.columns.size(); ++k) out << (k ? "," : "") << c.columns[k];
        out << "):\n";
        static const char* ch = "rgb";
        for (const auto& w : p.worst) {
            out << "    sample " << w.sample << " [" << regionName(static_cast<Region>(w.region))
                << "] f." << ch[w.channel] << ": " << a << " " << sigDigits(w.a, 9) << ", " << b
                << " " << sigDigits(w.b, 9) << " ("
                << (w.ulp == UINT64_MAX ? std::string("NaN vs number")
                                        : std::to_string(w.ulp) + " ulp")
                << ", allowed " << sigDigits(w.allowed, 9) << ")\n      " << recordRow(w.inputs)
                << "\n";
        }
    }
    return out.str();
}

std::string sampleSourceText(const CheckOptions& o) {
    if (!o.samples_csv.empty()) return "from " + o.samples_csv;
    return std::string("generated, stream ") + sampleStreamName(o.sample_stream) + ", seed " +
           std::to_string(o.seed);
}

std::string checkReportJson(const std::vector<ModelCheck>& checks, const Checker& checker,
                            const std::string& cpu_command) {
    nlohmann::ordered_json j;
    j["tool"] = "facet " FACET_VERSION;
    j["cpu_compile"] = cpu_command;
    const CheckOptions& o = checker.options();
    if (o.samples_csv.empty())
        j["samples"] = {{"source", "generated"},
                        {"stream", sampleStreamName(o.sample_stream)},
                        {"seed", o.seed}};
    else
        j["samples"] = {{"source", o.samples_csv}};
    if (const VulkanContext* vk = checker.vulkan()) {
        j["vulkan"] = {{"device", vk->device().name},
                       {"driver", vk->device().driver},
                       {"api", vk->device().api_version},
                       {"start_seconds", checker.vulkanStartSeconds()}};
    }
    j["ulp_tables"] = nlohmann::ordered_json::array();
    for (const UlpTable* t : {&glibcUlps(), &lavapipeUlps()})
        j["ulp_tables"].push_back({{"name", t->name},
                                   {"exp", t->exp},
                                   {"exp2", t->exp2},
                                   {"log", t->log},
                                   {"log2", t->log2},
                                   {"pow", t->pow},
                                   {"flushes_subnormals", t->ftz}});
    auto pair = [&](const PairReport& p) {
        nlohmann::ordered_json o = {{"a", backendName(p.a)},
                                    {"b", backendName(p.b)},
                                    {"tolerance", p.tolerance},
                                    {"values", p.values},
                                    {"nonfinite_mismatch", p.nonfinite_mismatch},
                                    {"over_tolerance", p.over_tolerance},
                                    {"max_ulp", p.max_ulp},
                                    {"p99_ulp", p.p99_ulp},
                                    {"p99_exact", p.p99_exact},
                                    {"max_rel", p.max_rel},
                                    {"bounded", p.bounded},
                                    {"max_over_bound", p.max_over_bound},
                                    {"pass", p.pass()}};
        o["worst"] = nlohmann::ordered_json::array();
        for (const auto& w : p.worst) {
            std::vector<double> rec(w.inputs.begin(), w.inputs.end());
            o["worst"].push_back(
                {{"sample", w.sample},
                 {"channel", w.channel},
                 {"region", regionName(static_cast<Region>(w.region))},
                 {"a", std::isfinite(w.a) ? nlohmann::ordered_json(w.a)
                                          : nlohmann::ordered_json(sigDigits(w.a, 9))},
                 {"b", std::isfinite(w.b) ? nlohmann::ordered_json(w.b)
                                          : nlohmann::ordered_json(sigDigits(w.b, 9))},
                 {"ulp", w.ulp == UINT64_MAX ? -1 : static_cast<int64_t>(w.ulp)},
                 {"inputs", rec}});
        }
        return o;
    };
    j["models"] = nlohmann::ordered_json::array();
    for (const ModelCheck& c : checks) {
        nlohmann::ordered_json m = {
            {"name", c.name},
            {"kind", c.kind},
            {"samples", c.samples},
            {"transcendental", c.transcendental},
            {"pass", c.pass()},
            {"spirv_instructions",
             {{"unoptimized", c.spirv_unoptimized}, {"optimized", c.spirv_optimized}}},
            {"seconds",
             {{"samples", c.times.samples},
              {"glslang", c.times.glslang},
              {"pipeline", c.times.pipeline},
              {"vulkan_gpu", c.times.vulkan_gpu},
              {"bounds", c.times.bounds},
              {"compare", c.times.compare},
              {"accuracy", c.times.accuracy}}},
            {"columns", c.columns}};
        for (Backend b : c.backends)
            m["seconds"][std::string(backendName(b)) + "_run"] =
                c.times.run[static_cast<size_t>(b)];
        // Each pair under its key ("vulkan_cpu"), in check order.
        for (const PairReport& p : c.pairs) m[p.key()] = pair(p);
        if (c.accuracy.ran)  // against the exact reference (accuracy.h)
            m["accuracy"] =
                nlohmann::ordered_json::parse(accuracyJson({{c.name, c.accuracy}})).at(c.name);
        j["models"].push_back(m);
    }
    return j.dump(2) + "\n";
}

}  // namespace facet::rt
