// Reports of `facet check`: the table, the worst samples, the JSON document.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/runtime/check.h"

namespace facet::rt {

namespace {

std::string g9(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string g3(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

std::string ulpText(const PairReport& p) {
    return std::to_string(p.max_ulp) + " / " + std::to_string(p.p99_ulp);
}

}  // namespace

std::string formatCheckTable(const std::vector<ModelCheck>& checks) {
    std::ostringstream out;
    char line[512];
    std::snprintf(line, sizeof line, "%-40s %9s %5s %14s %14s %11s %11s %7s %s\n", "model",
                  "samples", "exp?", "vk-cpu ulp", "cpu-ref ulp", "cpu-ref rel", "vk-ref rel",
                  "bad", "result");
    out << line;
    out << "                                                           (max / p99)    (max / "
           "p99)\n";
    for (const ModelCheck& c : checks) {
        size_t bad = c.cpu_reference.nonfinite_mismatch + c.cpu_reference.over_tolerance;
        if (c.has_vulkan)
            bad += c.vulkan_cpu.nonfinite_mismatch + c.vulkan_cpu.over_tolerance +
                   c.vulkan_reference.nonfinite_mismatch + c.vulkan_reference.over_tolerance;
        std::snprintf(line, sizeof line, "%-40s %9zu %5s %14s %14s %11.3g %11s %7zu %s\n",
                      c.name.c_str(), c.samples, c.transcendental ? "yes" : "no",
                      c.has_vulkan ? ulpText(c.vulkan_cpu).c_str() : "-",
                      ulpText(c.cpu_reference).c_str(), c.cpu_reference.max_rel,
                      c.has_vulkan ? g3(c.vulkan_reference.max_rel).c_str() : "-", bad,
                      c.pass() ? "ok" : "FAIL");
        out << line;
    }
    return out.str();
}

static std::string recordRow(const SampleSet& s, size_t i) {
    std::string row;
    const float* r = s.record(i);
    for (uint32_t c = 0; c < s.stride; ++c) row += (c ? "," : "") + g9(r[c]);
    return row;
}

std::string formatWorstSamples(const ModelCheck& c) {
    std::ostringstream out;
    auto section = [&](const PairReport& p) {
        if (p.pass() || p.worst.empty()) return;
        out << "  " << c.name << ": " << p.a << " vs " << p.b << ": " << p.nonfinite_mismatch
            << " NaN/Inf mismatches, " << p.over_tolerance << " values over tolerance ("
            << p.tolerance << ")\n";
        out << "    worst samples (reproduce with facet eval; columns: ";
        for (size_t k = 0; k < c.sample_set.columns.size(); ++k)
            out << (k ? "," : "") << c.sample_set.columns[k];
        out << "):\n";
        static const char* ch = "rgb";
        for (const auto& w : p.worst) {
            out << "    sample " << w.sample << " ["
                << regionName(static_cast<Region>(
                       c.sample_set.region.empty() ? 0 : c.sample_set.region[w.sample]))
                << "] f." << ch[w.channel] << ": " << p.a << " " << g9(w.a) << ", " << p.b << " "
                << g9(w.b) << " ("
                << (w.ulp == UINT64_MAX ? std::string("NaN vs number")
                                        : std::to_string(w.ulp) + " ulp")
                << ", allowed " << g9(w.allowed) << ")\n      " << recordRow(c.sample_set, w.sample)
                << "\n";
        }
    };
    section(c.cpu_reference);
    if (c.has_vulkan) {
        section(c.vulkan_cpu);
        section(c.vulkan_reference);
    }
    return out.str();
}

std::string checkReportJson(const std::vector<ModelCheck>& checks, const Checker& checker,
                            const std::string& cpu_command) {
    nlohmann::ordered_json j;
    j["tool"] = "facet " FACET_VERSION;
    j["cpu_compile"] = cpu_command;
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
    auto pair = [&](const ModelCheck& c, const PairReport& p) {
        nlohmann::ordered_json o = {{"a", p.a},
                                    {"b", p.b},
                                    {"tolerance", p.tolerance},
                                    {"values", p.values},
                                    {"nonfinite_mismatch", p.nonfinite_mismatch},
                                    {"over_tolerance", p.over_tolerance},
                                    {"max_ulp", p.max_ulp},
                                    {"p99_ulp", p.p99_ulp},
                                    {"max_rel", p.max_rel},
                                    {"pass", p.pass()}};
        o["worst"] = nlohmann::ordered_json::array();
        for (const auto& w : p.worst) {
            std::vector<double> rec(c.sample_set.record(w.sample),
                                    c.sample_set.record(w.sample) + c.sample_set.stride);
            o["worst"].push_back({{"sample", w.sample},
                                  {"channel", w.channel},
                                  {"a", std::isfinite(w.a) ? nlohmann::ordered_json(w.a)
                                                           : nlohmann::ordered_json(g9(w.a))},
                                  {"b", std::isfinite(w.b) ? nlohmann::ordered_json(w.b)
                                                           : nlohmann::ordered_json(g9(w.b))},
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
              {"vulkan_run", c.times.vulkan_run},
              {"vulkan_gpu", c.times.vulkan_gpu},
              {"cpu_run", c.times.cpu_run},
              {"reference_run", c.times.reference_run},
              {"bounds", c.times.bounds}}},
            {"columns", c.sample_set.columns}};
        m["cpu_reference"] = pair(c, c.cpu_reference);
        if (c.has_vulkan) {
            m["vulkan_cpu"] = pair(c, c.vulkan_cpu);
            m["vulkan_reference"] = pair(c, c.vulkan_reference);
        }
        j["models"].push_back(m);
    }
    return j.dump(2) + "\n";
}

}  // namespace facet::rt
