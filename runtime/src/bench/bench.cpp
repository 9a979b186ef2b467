#include "facet/runtime/bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "facet/escape.h"
#include "facet/program.h"
#include "facet/runtime/check.h"
#include "facet/runtime/spirv.h"
#include "facet/runtime/sweep.h"
#include "facet/runtime/vulkan.h"
#include "hand_standard.h"
#include "timing.h"

namespace facet::rt {

namespace {

using timing::timeRuns;
using timing::Timing;

// The hand-written baseline of a function on a backend, if there is one: bench/hand/.
// `standard` is the standard library's model of that name (a user's model of the same name is
// not what the baseline computes).
bool hasBaseline(const Function& fn, bool stdlib, Backend b) {
    return stdlib && fn.kind == Function::Kind::Model && fn.name == "standard" &&
           RecordLayout::of(fn).floats == 17 && b != Backend::Vulkan;
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

}  // namespace

namespace {
bool benchFunctions(const BenchOptions& o, const UnitCode& code, const std::vector<size_t>& wanted,
                    bool stdlib, BenchReport* r, std::string* error);
}  // namespace

bool runBench(const BenchOptions& o, BenchReport* r, std::string* error) {
    if (!o.model.empty() && !o.term.empty())
        return *error = "--model and --term exclude each other", false;
    auto prog = loadProgram(o.files);
    const bool stdlib = o.files.empty();
    UnitCode code;
    const bool terms = !o.term.empty();
    if (!prepareUnits(unitsOf(*prog, stdlib), stdlib, "", &code, error, terms,
                      terms ? o.term : o.model, o.cpu_arch))
        return false;
    std::vector<size_t> wanted;
    for (size_t i = 0; i < code.f32.size(); ++i) {
        const bool is_term =
            code.f32[i].kind == Function::Kind::Term || code.f32[i].kind == Function::Kind::TermVis;
        if (is_term == terms) wanted.push_back(i);
    }
    if (wanted.empty())
        return *error = terms             ? "no term '" + o.term + "'"
                        : o.model.empty() ? "nothing to measure: no model or material"
                                          : "no model or material '" + o.model + "'",
               false;
    return benchFunctions(o, code, wanted, stdlib, r, error);
}

bool runBenchOn(const BenchOptions& o, const UnitCode& code, const std::vector<size_t>& wanted,
                BenchReport* r, std::string* error) {
    return benchFunctions(o, code, wanted, false, r, error);
}

namespace {

bool benchFunctions(const BenchOptions& o, const UnitCode& code, const std::vector<size_t>& wanted,
                    bool stdlib, BenchReport* r, std::string* error) {
    std::vector<Backend> backends = o.backends;
    const bool asked_vulkan =
        std::find(backends.begin(), backends.end(), Backend::Vulkan) != backends.end();
    std::unique_ptr<VulkanContext> vk;
    if (backends.empty() || asked_vulkan) {
        VulkanOptions vo;
        vo.device = o.device;
        std::string vk_error;
        vk = VulkanContext::create(vo, &vk_error);
        if (!vk && asked_vulkan) return *error = vk_error, false;
    }
    if (backends.empty())
        for (const BackendInfo& b : kBackends)
            if (b.id != Backend::Vulkan || vk) backends.push_back(b.id);

    r->count = o.count;
    r->repetitions = o.repetitions;
    r->threads = cpuThreads(o.threads);
    r->cpu_flags = code.compile.command;
    r->vulkan_device = vk ? vk->device().name : "";
    r->backends = backends;
    r->rows.clear();
    const unsigned reps = std::max(1u, o.repetitions);
    for (size_t k = 0; k < wanted.size(); ++k) {
        const Function& fn = code.f32[wanted[k]];
        if (o.progress)
            o.progress("bench: " + std::to_string(k + 1) + "/" + std::to_string(wanted.size()) +
                       " " + fn.name);
        const SampleSet s = generateSamples(paramSpecs(fn), o.count, o.seed);
        const CpuModel* cpu = code.cpu->find(fn.name);
        std::unique_ptr<Kernel> kernel, sweep;
        for (Backend b : backends) {
            BenchRow row;
            row.name = fn.name;
            row.kind = fn.kind == Function::Kind::Model      ? "model"
                       : fn.kind == Function::Kind::Material ? "material"
                                                             : "term";
            if (fn.kind == Function::Kind::TermVis) row.name += " (vis)";
            row.backend = b;
            Timing t;
            bool ok = false;
            if (b == Backend::Vulkan) {
                if (!kernel) {
                    SpirvModule mod;
                    if (!compileJob(computeShaderJob(fn), &mod, error)) return false;
                    if (!(kernel = vk->createKernel(mod.words, error, deviceRecordOf(fn))) ||
                        !(sweep = createSweepKernel(*vk, fn, error)))
                        return false;
                }
                Timing ts;
                if (!timing::timeSweep(*vk, *sweep, o.seed, s.count(), reps, &ts, error))
                    return false;
                row.sweep_median_s = ts.median;
                row.sweep_meval_per_s = ts.median > 0 ? s.count() / ts.median * 1e-6 : 0;
                std::vector<float> out(s.count() * 3);
                ok = timeRuns(
                    reps,
                    [&] {
                        return vk->run(*kernel, s.data.data(), s.stride, out.data(), 3, s.count(),
                                       nullptr, error);
                    },
                    &t);
                if (!ok) return false;
            } else {
                if (!cpu) return *error = "no compiled CPU code for '" + fn.name + "'", false;
                std::vector<float> f;
                std::vector<double> d;
                ok = timeRuns(
                    reps,
                    [&] {
                        if (b == Backend::Cpu)
                            runCpuF32(*cpu, s, &f, o.threads);
                        else
                            runCpuF64(*cpu, s, &d, o.threads);
                        return true;
                    },
                    &t);
            }
            row.median_s = t.median, row.min_s = t.min, row.max_s = t.max;
            const double n = static_cast<double>(s.count());
            row.meval_per_s = t.median > 0 ? n / t.median * 1e-6 : 0;
            row.ns_per_eval = t.median / n * 1e9;
            if (row.sweep_meval_per_s > 0 && row.meval_per_s > 0)
                row.sweep_ratio = row.sweep_meval_per_s / row.meval_per_s;
            if (hasBaseline(fn, stdlib, b)) {
                Timing h;
                const bool hok = b == Backend::Cpu ? timeHandStandardF32(s, reps, r->threads, &h)
                                                   : timeHandStandardF64(s, reps, r->threads, &h);
                if (hok && t.median > 0) {
                    row.baseline = b == Backend::Cpu
                                       ? "hand SoA loop, float (bench/hand/standard_soa.h)"
                                       : "hand SoA loop, double (bench/hand/standard_soa.h)";
                    row.baseline_median_s = h.median;
                    row.ratio = h.median / t.median;
                }
            }
            r->rows.push_back(row);
        }
    }
    return true;
}

}  // namespace

std::string formatBenchTable(const BenchReport& r) {
    std::string out =
        "function                                      backend    M eval/s    ns/eval"
        "   vs hand-written baseline   device sweep M eval/s\n";
    for (const BenchRow& row : r.rows) {
        char line[320];
        const std::string sweep =
            row.sweep_meval_per_s > 0
                ? fmt("%.2f", row.sweep_meval_per_s) + " (" + fmt("%.2fx", row.sweep_ratio) + ")"
                : "-";
        std::snprintf(line, sizeof line, "%-45s %-9s %9.2f %10.2f   %-26s %s\n", row.name.c_str(),
                      backendName(row.backend), row.meval_per_s, row.ns_per_eval,
                      row.baseline.empty() ? "-" : fmt("%.3fx", row.ratio).c_str(), sweep.c_str());
        out += line;
    }
    out += "(" + std::to_string(r.count) + " samples, median of " + std::to_string(r.repetitions) +
           " runs; cpu: " + r.cpu_flags + ", " + std::to_string(r.threads) + " threads" +
           (r.vulkan_device.empty() ? "" : "; vulkan: " + r.vulkan_device) + ")\n";
    return out;
}

std::string benchJson(const BenchReport& r) {
    using nlohmann::json;
    auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    json j;
    j["count"] = r.count;
    j["repetitions"] = r.repetitions;
    j["threads"] = r.threads;
    j["cpu"] = r.cpu_flags;
    j["vulkan_device"] = r.vulkan_device.empty() ? json(nullptr) : json(r.vulkan_device);
    j["backends"] = json::array();
    for (Backend b : r.backends) j["backends"].push_back(backendName(b));
    j["rows"] = json::array();
    for (const BenchRow& row : r.rows) {
        json x;
        x["name"] = row.name;
        x["kind"] = row.kind;
        x["backend"] = backendName(row.backend);
        x["median_s"] = num(row.median_s);
        x["min_s"] = num(row.min_s);
        x["max_s"] = num(row.max_s);
        x["meval_per_s"] = num(row.meval_per_s);
        x["ns_per_eval"] = num(row.ns_per_eval);
        if (row.baseline.empty()) {
            x["baseline"] = nullptr;
        } else {
            x["baseline"] = {{"name", row.baseline},
                             {"median_s", num(row.baseline_median_s)},
                             {"ratio", num(row.ratio)}};
        }
        if (row.sweep_meval_per_s > 0)
            x["device_sweep"] = {{"median_s", num(row.sweep_median_s)},
                                 {"meval_per_s", num(row.sweep_meval_per_s)},
                                 {"ratio", num(row.sweep_ratio)},
                                 {"stream_version", kSweepVersion}};
        else
            x["device_sweep"] = nullptr;
        j["rows"].push_back(x);
    }
    return j.dump(2) + "\n";
}

std::string benchChartSvg(const BenchReport& r) {
    const int bar_h = 14, gap = 4, left = 330, width = 420;
    double top = 0;
    for (const BenchRow& row : r.rows) top = std::max(top, row.ns_per_eval);
    if (!(top > 0)) top = 1;
    const int h = 40 + static_cast<int>(r.rows.size()) * (bar_h + gap) + 20;
    const char* colour[] = {"#4e79a7", "#f28e2b", "#59a14f"};
    std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                      std::to_string(left + width + 90) + "\" height=\"" + std::to_string(h) +
                      "\" font-family=\"sans-serif\" font-size=\"11\">\n";
    out += "<text x=\"8\" y=\"18\" font-size=\"13\">facet bench: ns per evaluation (median of " +
           std::to_string(r.repetitions) + " runs of " + std::to_string(r.count) +
           " samples)</text>\n";
    int y = 34;
    for (const BenchRow& row : r.rows) {
        const int w = static_cast<int>(width * row.ns_per_eval / top + 0.5);
        out += "<text x=\"" + std::to_string(left - 6) + "\" y=\"" + std::to_string(y + 11) +
               "\" text-anchor=\"end\">" + xmlEscape(row.name) + " (" + backendName(row.backend) +
               ")</text>\n";
        out += "<rect x=\"" + std::to_string(left) + "\" y=\"" + std::to_string(y) + "\" width=\"" +
               std::to_string(std::max(w, 1)) + "\" height=\"" + std::to_string(bar_h) +
               "\" fill=\"" + colour[static_cast<size_t>(row.backend) % 3] + "\"/>\n";
        out += "<text x=\"" + std::to_string(left + std::max(w, 1) + 4) + "\" y=\"" +
               std::to_string(y + 11) + "\">" + fmt("%.2f", row.ns_per_eval) + "</text>\n";
        y += bar_h + gap;
    }
    return out + "</svg>\n";
}

}  // namespace facet::rt
