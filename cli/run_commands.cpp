// facet eval, facet check, facet devices: the runners behind the command line.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "facet/driver.h"
#include "facet/files.h"
#include "facet/lab/lab.h"
#include "facet/lab/render.h"
#include "facet/lab/report.h"
#include "facet/program.h"
#include "facet/runtime/bench.h"
#include "facet/runtime/chart.h"
#include "facet/runtime/check.h"
#include "facet/runtime/scene.h"
#include "facet/runtime/spirv.h"
#include "facet/source.h"
#include "facet/suggest.h"
#include "progress.h"

namespace {

int usage(const std::string& msg) {
    std::cerr << "facet: " << msg << "\nrun 'facet --help' for usage\n";
    return 2;
}

/// The names of the models (and materials) of `units`, for "did you mean".
std::vector<std::string> modelNames(const std::vector<facet::Unit>& units) {
    std::vector<std::string> names;
    for (const facet::Unit& u : units) {
        for (const auto* m : u.models) names.push_back(m->name);
        for (const auto* m : u.materials) names.push_back(m->name);
    }
    return names;
}

int fail(const std::string& msg) {
    // A positioned message ("in.csv:2:7: error: ...") is printed as it is.
    const bool positioned = msg.find(": error: ") != std::string::npos;
    std::cerr << (positioned ? "" : "facet: error: ") << msg << "\n";
    return 1;
}

struct Args {
    std::vector<std::string> files;
    std::string model, samples, backend, out, json, device, seed, count, chart, per_region,
        sweep_count;
    std::string cpu_arch, threads, term, repetitions, family, scene, scene_shaders;
    std::string size, camera_distance, light, intensity, exposure, material, render;
    std::vector<std::string> names;   // every --model and --material, in order (render)
    std::vector<std::string> lights;  // every --light (render)
    std::vector<std::vector<std::string>> overlays;  // every --overlay A,B,... (lab, report)
    std::string overlay, speed_accuracy, lab_dir, sample_stream;
    bool no_vulkan = false, validation = false, interpreted_bounds = false, no_accuracy = false;
    bool quiet = false;  // no progress on stderr (there is none either when it is not a terminal)
    facet::rt::CsvOptions csv;  // --allow-nonfinite, --renormalize
};

/// Parses the options shared by eval and check; returns 0 or a usage exit status.
int parse(const std::vector<std::string>& args, const std::string& cmd, Args* a) {
    struct Opt {
        const char* name;
        std::string* value;
    };
    Opt opts[] = {{"--model", &a->model},
                  {"--samples", &a->samples},
                  {"--backend", &a->backend},
                  {"-o", &a->out},
                  {"--output", &a->out},
                  {"--json", &a->json},
                  {"--device", &a->device},
                  {"--seed", &a->seed},
                  {"--count", &a->count},
                  {"--chart", &a->chart},
                  {"--samples-per-region", &a->per_region},
                  {"--sweep-count", &a->sweep_count},
                  {"--cpu-arch", &a->cpu_arch},
                  {"--threads", &a->threads},
                  {"--term", &a->term},
                  {"--repetitions", &a->repetitions},
                  {"--family", &a->family},
                  {"--material", &a->material},
                  {"--size", &a->size},
                  {"--camera-distance", &a->camera_distance},
                  {"--light", &a->light},
                  {"--intensity", &a->intensity},
                  {"--exposure", &a->exposure},
                  {"--render", &a->render},
                  {"--scene", &a->scene},
                  {"--scene-shaders", &a->scene_shaders},
                  {"--overlay", &a->overlay},
                  {"--speed-accuracy", &a->speed_accuracy},
                  {"--lab", &a->lab_dir},
                  {"--sample-stream", &a->sample_stream}};
    // Which options each command takes: any other is a usage error, never silently ignored.
    static const std::map<std::string, std::set<std::string>> kApplies = {
        {"eval",
         {"--model", "--samples", "--backend", "-o", "--output", "--device", "--allow-nonfinite",
          "--renormalize", "--validation", "--cpu-arch", "--threads"}},
        {"check",
         {"--model", "--samples", "--json", "--device", "--seed", "--count", "--chart",
          "--no-vulkan", "--allow-nonfinite", "--renormalize", "--validation", "--cpu-arch",
          "--threads", "--interpreted-bounds", "--no-accuracy", "--quiet", "--scene",
          "--scene-shaders", "--sample-stream"}},
        {"lab",
         {"--model", "-o", "--output", "--no-vulkan", "--device", "--samples-per-region",
          "--sweep-count", "--quiet", "--overlay"}},
        {"bench",
         {"--model", "--term", "--backend", "--count", "--repetitions", "--threads", "--cpu-arch",
          "--seed", "--device", "--json", "--chart", "--quiet", "--scene", "--scene-shaders"}},
        {"chart",
         {"-o", "--output", "--family", "--count", "--repetitions", "--threads", "--cpu-arch",
          "--seed", "--device", "--no-vulkan", "--quiet"}},
        {"render",
         {"--model", "--material", "-o", "--output", "--size", "--camera-distance", "--light",
          "--intensity", "--exposure", "--no-vulkan", "--device"}},
        {"report",
         {"--model", "-o", "--output", "--render", "--count", "--samples-per-region", "--size",
          "--camera-distance", "--light", "--intensity", "--exposure", "--no-vulkan", "--device",
          "--overlay", "--speed-accuracy", "--lab"}},
    };
    const std::set<std::string>& applies = kApplies.at(cmd);
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& s = args[i];
        if (s.size() > 1 && s[0] == '-' && !applies.count(s)) {
            bool known = false;
            for (const auto& [other, set] : kApplies) known = known || set.count(s);
            if (known) return usage("option '" + s + "' does not apply to '" + cmd + "'");
            return usage("unknown option '" + s + "' for '" + cmd + "'" +
                         facet::didYouMean(s, {applies.begin(), applies.end()}));
        }
        bool matched = false;
        for (const Opt& o : opts)
            if (s == o.name) {
                if (i + 1 >= args.size()) return usage("'" + s + "' needs a value");
                *o.value = args[++i];
                matched = true;
                if (s == "--model" || s == "--material") a->names.push_back(*o.value);
                if (s == "--light") a->lights.push_back(*o.value);
                if (s == "--overlay") {
                    std::vector<std::string> names;
                    std::stringstream in(*o.value);
                    for (std::string n; std::getline(in, n, ',');)
                        if (!n.empty()) names.push_back(n);
                    if (names.empty()) return usage("--overlay needs model names: A,B,...");
                    a->overlays.push_back(std::move(names));
                }
            }
        if (matched) continue;
        if (s == "--no-vulkan")
            a->no_vulkan = true;
        else if (s == "--allow-nonfinite")
            a->csv.allow_nonfinite = true;
        else if (s == "--renormalize")
            a->csv.renormalize = true;
        else if (s == "--validation")
            a->validation = true;
        else if (s == "--interpreted-bounds")
            a->interpreted_bounds = true;
        else if (s == "--no-accuracy")  // check: skip the exact reference (docs/ACCURACY.md)
            a->no_accuracy = true;
        else if (s == "--quiet")
            a->quiet = true;
        else if (s.size() > 1 && s[0] == '-')
            return usage("unknown option '" + s + "' for '" + cmd + "'");
        else
            a->files.push_back(s);
    }
    if (a->files.size() > 1) return usage("'" + cmd + "' takes at most one FILE");
    return 0;
}

bool parseCount(const std::string& s, size_t* out) {
    if (s.empty()) return true;
    char* end = nullptr;
    errno = 0;
    unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    if (*end != 0 || v == 0 || s[0] == '-' || errno == ERANGE || v > SIZE_MAX) return false;
    *out = static_cast<size_t>(v);
    return true;
}

/// 0 if `count` samples of `stride` floats, checked in chunks of `chunk`, fit in the memory
/// available (rt::estimateCheckMemory) and within rt::kMaxCheckCount; else a usage message and
/// exit status 2.
int countFits(size_t count, uint32_t stride, size_t chunk) {
    if (count > facet::rt::kMaxCheckCount)
        return usage("--count " + std::to_string(count) +
                     " is more than facet check runs (at most " +
                     std::to_string(facet::rt::kMaxCheckCount) + " samples per model)");
    const size_t need = facet::rt::estimateCheckMemory(count, stride, chunk);
    const size_t have = facet::rt::availableMemory();
    if (need <= have) return 0;
    auto gib = [](size_t b) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1f GiB", static_cast<double>(b) / (1ull << 30));
        return std::string(buf);
    };
    return usage("--count " + std::to_string(count) + " needs about " +
                 (need == SIZE_MAX ? std::string("more memory than can be addressed")
                                   : gib(need) + " of memory") +
                 ", more than the " + gib(have) + " available; use a smaller --count");
}

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

/// --cpu-arch and --threads: 0, or a usage exit status.
int parseCpu(const Args& a, facet::rt::CpuArch* arch, unsigned* threads) {
    *arch = facet::rt::defaultCpuArch();
    if (!a.cpu_arch.empty() && !facet::rt::parseCpuArch(a.cpu_arch, arch))
        return usage("--cpu-arch needs native or portable, found '" + a.cpu_arch + "'");
    size_t t = 0;
    if (!a.threads.empty() && (!parseCount(a.threads, &t) || t > 4096))
        return usage("--threads needs a number of threads from 1 to 4096, found '" + a.threads +
                     "'");
    *threads = static_cast<unsigned>(t);
    return 0;
}

}  // namespace

int cmdDevices() {
    std::vector<facet::rt::DeviceInfo> devs;
    std::string err;
    if (!facet::rt::VulkanContext::listDevices(&devs, &err)) return fail(err);
    for (const auto& d : devs)
        std::cout << d.index << ": " << d.name << " (" << d.type << ", " << d.driver << ")\n";
    return 0;
}

int cmdEval(const std::vector<std::string>& args) {
    Args a;
    if (int rc = parse(args, "eval", &a)) return rc;
    if (a.model.empty() || a.samples.empty() || a.backend.empty() || a.out.empty())
        return usage(
            "'eval' needs --model NAME, --samples IN.csv, --backend vulkan|cpu|reference and -o "
            "OUT.csv");
    facet::rt::Backend backend;
    if (!facet::rt::parseBackend(a.backend, &backend))
        return usage("unknown backend '" + a.backend + "' (" + facet::rt::backendNameList() + ")");
    facet::rt::CheckOptions opts;
    facet::rt::CpuArch arch;
    if (int rc = parseCpu(a, &arch, &opts.cpu_threads)) return rc;
    auto prog = facet::loadProgram(a.files);
    std::vector<facet::Unit> units = facet::unitsOf(*prog, a.files.empty());
    opts.use_vulkan = backend == facet::rt::Backend::Vulkan;
    opts.vulkan.device = a.device;
    std::string err;
    {
        // Only the model asked for: lowered and compiled alone.
        facet::rt::UnitCode code;
        if (!facet::rt::prepareUnits(units, a.files.empty(), "", &code, &err, false, a.model, arch))
            return fail(err);
        for (size_t i = 0; i < code.f32.size(); ++i) {
            if (code.f32[i].name != a.model) continue;
            facet::rt::SampleSet s;
            if (!facet::rt::readSamplesCsv(a.samples, facet::rt::paramSpecs(code.f32[i]),
                                           facet::rt::needsTangent(code.f32[i]), &s, &err, a.csv))
                return fail(err);
            auto checker = facet::rt::Checker::create(opts, &err);
            if (!checker) return fail(err);
            std::vector<double> f;
            if (!checker->eval(code, i, s, backend, &f, &err)) return fail(err);
            std::string csv = facet::rt::formatResultsCsv(
                s, f.data(), facet::rt::backendInfo(backend).is_float ? 9 : 17);
            if (!facet::writeFileAtomic(a.out, csv, &err)) return fail(err);
            std::cout << "facet: " << s.count() << " samples of " << a.model << " on " << a.backend
                      << " -> " << a.out << "\n";
            return 0;
        }
    }
    return fail("no model or material '" + a.model + "'" +
                (a.files.empty() ? " in the standard library" : " in " + a.files[0]) +
                facet::didYouMean(a.model, modelNames(units)));
}

/// The scene's plan for check and bench --scene; 0 or an exit status.
int sceneOf(const Args& a, const facet::Program& prog, facet::rt::ScenePlan* plan,
            facet::rt::SceneShaders* shaders) {
    if (a.scene.empty()) return usage("--scene-shaders needs --scene NAME");
    if (!a.model.empty()) return usage("--model and --scene exclude each other");
    if (!a.scene_shaders.empty() && !facet::rt::parseSceneShaders(a.scene_shaders, shaders))
        return usage("--scene-shaders takes per-material or per-model, found '" + a.scene_shaders +
                     "'");
    std::string err;
    if (!facet::rt::planScene(prog, a.scene, facet::rt::SceneOptions{}, plan, &err))
        return fail(err);
    return 0;
}

/// `facet check --scene NAME`: the chosen variants on every backend against the full models,
/// inside the scene's budget (docs/SCENES.md); exit 1 otherwise.
int checkScene(const Args& a, facet::rt::CheckOptions opts, facet::rt::CpuArch arch) {
    if (!a.samples.empty()) return usage("--samples and --scene exclude each other");
    if (a.count.empty()) opts.count = 1 << 16;
    auto prog = facet::loadProgram(a.files);
    facet::rt::ScenePlan plan;
    facet::rt::SceneShaders shaders = facet::rt::SceneShaders::PerMaterial;
    if (int rc = sceneOf(a, *prog, &plan, &shaders)) return rc;
    std::vector<facet::rt::SceneCheckRow> rows;
    std::string err;
    if (!facet::rt::checkScene(plan, shaders, opts, &rows, &err, arch))
        return fail(err +
                    (opts.use_vulkan ? "\n(run with --no-vulkan to check the CPU alone)" : ""));
    bool pass = plan.within();
    std::printf("scene %s: budget %g relative, floor %g; %zu samples per material\n",
                plan.scene->name.c_str(), plan.tolerance, plan.floor, opts.count);
    std::printf("%-24s %-8s %-12s %-6s %-9s %s\n", "material", "backend", "error", "pass",
                "unstable", "worst");
    for (const auto& r : rows) {
        std::printf("%-24s %-8s %-12.4g %-6s %-9zu %s\n", r.entry.c_str(), r.backend.c_str(),
                    r.error, r.pass ? "yes" : "NO", r.unstable, r.worst.c_str());
        pass &= r.pass;
    }
    for (const auto& e : plan.entries)
        if (!e.candidates[e.chosen].within) std::printf("%s: %s\n", e.name.c_str(), e.why.c_str());
    std::printf("%s\n", pass ? "scene: every chosen variant inside the budget"
                             : "scene: FAILED (a variant outside the budget)");
    return pass ? 0 : 1;
}

int cmdCheck(const std::vector<std::string>& args) {
    Args a;
    if (int rc = parse(args, "check", &a)) return rc;
    facet::rt::CheckOptions opts;
    facet::rt::CpuArch arch;
    if (int rc = parseCpu(a, &arch, &opts.cpu_threads)) return rc;
    if (!parseCount(a.count, &opts.count))
        return usage("--count needs a positive integer of at most " + std::to_string(SIZE_MAX) +
                     ", found '" + a.count + "'");
    if (a.samples.empty())
        if (int rc = countFits(opts.count, facet::RecordLayout::kGeometry + 16, opts.chunk))
            return rc;
    size_t seed = 1;
    if (!parseCount(a.seed.empty() ? "1" : a.seed, &seed))
        return usage("--seed needs a positive integer");
    opts.seed = seed;
    if (!a.sample_stream.empty() &&
        !facet::rt::parseSampleStream(a.sample_stream, &opts.sample_stream))
        return usage("--sample-stream takes v1 or v2, found '" + a.sample_stream + "'");
    if (!a.sample_stream.empty() && !a.samples.empty())
        return usage("--sample-stream and --samples exclude each other");
    opts.samples_csv = a.samples;
    opts.csv = a.csv;
    opts.use_vulkan = !a.no_vulkan;
    opts.vulkan.device = a.device;
    opts.vulkan.validation = a.validation;
    opts.interpreted_bounds = a.interpreted_bounds;
    opts.accuracy.enabled = !a.no_accuracy;

    if (!a.scene.empty() || !a.scene_shaders.empty()) return checkScene(a, opts, arch);

    double t0 = now();
    auto prog = facet::loadProgram(a.files);
    std::vector<facet::Unit> units = facet::unitsOf(*prog, a.files.empty());
    const double load_s = now() - t0;
    std::string err;
    auto checker = facet::rt::Checker::create(opts, &err);
    if (!checker) return fail(err + "\n(run with --no-vulkan to check the CPU variants alone)");
    // The file and its imports as one unit: one C++ source, one compiled library; with
    // --model, only that model is lowered and compiled. Models are checked one at a time, in
    // chunks; only their summaries are kept.
    std::vector<facet::rt::ModelCheck> checks;
    facet::rt::UnitCode code;
    if (!facet::rt::prepareUnits(units, a.files.empty(), "", &code, &err, false, a.model, arch))
        return fail(err);
    const double compile_s = code.compile.seconds;
    const bool builtin = code.cpu == &facet::rt::CpuLibrary::builtin();
    const bool cache_hit = builtin || code.compile.cache_hit;
    checker->compileShaders(code);  // every shader at once, on every core
    facet::cli::Progress progress(a.quiet);
    for (size_t i = 0; i < code.f32.size(); ++i) {
        progress.show("check: " + std::to_string(i + 1) + "/" + std::to_string(code.f32.size()) +
                      " " + code.f32[i].name + " (" + std::to_string(opts.count) + " samples)");
        facet::rt::ModelCheck c;
        if (!checker->check(code, i, &c, &err)) return progress.clear(), fail(c.name + ": " + err);
        checks.push_back(std::move(c));
    }
    progress.clear();
    if (checks.empty())
        return fail(a.model.empty() ? "nothing to check: no model or material"
                                    : "no model or material '" + a.model + "'" +
                                          facet::didYouMean(a.model, modelNames(units)));
    std::cout << facet::rt::formatCheckTable(checks);
    std::cout << facet::rt::formatAccuracyTable(checks);
    bool all = true;
    for (const auto& c : checks) {
        all = all && c.pass();
        std::cout << facet::rt::formatWorstSamples(c);
    }
    if (checker->vulkan())
        std::cout << "vulkan: " << checker->vulkan()->device().name << " ("
                  << checker->vulkan()->device().driver << "), start-up "
                  << checker->vulkanStartSeconds() << " s\n";
    if (a.validation && checker->vulkan()) {
        size_t n = checker->vulkan()->validationMessageCount();
        std::cout << "validation layer: " << n << " messages\n";
        for (const std::string& m : checker->vulkan()->validationMessages())
            std::cout << "  " << m << "\n";
        if (n) all = false;
    }
    facet::rt::CheckTimes sum;
    for (const auto& c : checks) {
        sum.samples += c.times.samples, sum.glslang += c.times.glslang,
            sum.pipeline += c.times.pipeline, sum.vulkan_gpu += c.times.vulkan_gpu;
        sum.bounds += c.times.bounds, sum.compare += c.times.compare;
        sum.accuracy += c.times.accuracy;
        for (size_t b = 0; b < facet::rt::kBackendCount; ++b) sum.run[b] += c.times.run[b];
    }
    std::string runs;
    for (const facet::rt::BackendInfo& b : facet::rt::kBackends) {
        if (b.id == facet::rt::Backend::Vulkan && !checker->vulkan()) continue;
        char part[96];
        std::snprintf(part, sizeof part, ", %s run %.3f", b.name,
                      sum.run[static_cast<size_t>(b.id)]);
        runs += part;
        if (b.id == facet::rt::Backend::Vulkan) {
            std::snprintf(part, sizeof part, " (gpu %.3f)", sum.vulkan_gpu);
            runs += part;
        }
    }
    std::printf(
        "times (s): load %.3f, vulkan start-up %.3f, glslang+spirv-val+spirv-opt %.3f, vulkan "
        "pipeline %.3f, c++ build %.3f%s, samples %.3f%s, error bounds %.3f, compare %.3f, "
        "accuracy "
        "%.3f\n",
        load_s, checker->vulkanStartSeconds(), sum.glslang, sum.pipeline, compile_s,
        builtin ? " (built in)" : (cache_hit ? " (cached)" : ""), sum.samples, runs.c_str(),
        sum.bounds, sum.compare, sum.accuracy);
    std::cout << "cpu: " << code.compile.command;
    if (!builtin)
        std::cout << (cache_hit ? " (cached)"
                                : " (compiled in " + std::to_string(compile_s) + " s)");
    std::cout << "; " << facet::rt::cpuThreads(opts.cpu_threads) << " threads\n";
    std::cout << "samples: " << facet::rt::sampleSourceText(opts) << "\n";
    if (!a.json.empty()) {
        std::string json = facet::rt::checkReportJson(checks, *checker, code.compile.command);
        if (!facet::writeFileAtomic(a.json, json, &err)) return fail(err);
        std::cout << "report: " << a.json << "\n";
    }
    if (!a.chart.empty()) {
        if (!facet::writeFileAtomic(a.chart, facet::rt::checkChartSvg(checks), &err))
            return fail(err);
        std::cout << "chart: " << a.chart << "\n";
    }
    std::cout << (all ? "all backends agree" : "backends DISAGREE") << " (" << checks.size()
              << " models, " << now() - t0 << " s)\n";
    return all ? 0 : 1;
}

int cmdLab(const std::vector<std::string>& args) {
    Args a;
    if (int rc = parse(args, "lab", &a)) return rc;
    if (a.out.empty()) return usage("'lab' needs an output folder: -o DIR");
    facet::lab::LabOptions o;
    if (!a.per_region.empty() && !parseCount(a.per_region, &o.samples_per_region))
        return usage("--samples-per-region needs a positive integer, found '" + a.per_region + "'");
    if (!a.sweep_count.empty() &&
        (!parseCount(a.sweep_count, &o.sweep_count) || o.sweep_count > (size_t{1} << 32)))
        return usage("--sweep-count needs an integer from 1 to 2^32, found '" + a.sweep_count +
                     "'");
    o.files = a.files;
    o.model = a.model;
    o.out_dir = a.out;
    o.use_vulkan = !a.no_vulkan;
    o.device = a.device;
    o.overlays = a.overlays;
    // The lab's lines are its findings (stdout); --quiet keeps only the summary.
    if (!a.quiet)
        o.progress = [](const std::string& line) { std::cout << line << "\n" << std::flush; };
    facet::lab::LabReport r;
    std::string err;
    if (!facet::lab::runLab(o, &r, &err)) return fail(err);
    std::cout << "lab: " << r.cells << " stability cells, " << r.seconds << " s\n";
    return r.pass() ? 0 : 1;
}

int cmdBench(const std::vector<std::string>& args) {
    Args a;
    if (int rc = parse(args, "bench", &a)) return rc;
    facet::rt::BenchOptions o;
    if (int rc = parseCpu(a, &o.cpu_arch, &o.threads)) return rc;
    if (!a.model.empty() && !a.term.empty()) return usage("--model and --term exclude each other");
    if (!parseCount(a.count, &o.count) || o.count > facet::rt::kMaxCheckCount)
        return usage("--count needs a positive integer of at most " +
                     std::to_string(facet::rt::kMaxCheckCount) + ", found '" + a.count + "'");
    size_t reps = o.repetitions;
    if (!parseCount(a.repetitions, &reps) || reps > 1000)
        return usage("--repetitions needs a number from 1 to 1000, found '" + a.repetitions + "'");
    o.repetitions = static_cast<unsigned>(reps);
    if (!a.backend.empty()) {
        for (size_t b = 0; b <= a.backend.size();) {
            const size_t e = std::min(a.backend.find(',', b), a.backend.size());
            facet::rt::Backend id;
            const std::string name = a.backend.substr(b, e - b);
            if (!facet::rt::parseBackend(name, &id))
                return usage("unknown backend '" + name + "' (" + facet::rt::backendNameList() +
                             ")");
            if (std::find(o.backends.begin(), o.backends.end(), id) == o.backends.end())
                o.backends.push_back(id);
            b = e + 1;
        }
    }
    size_t seed = 1;
    if (!parseCount(a.seed.empty() ? "1" : a.seed, &seed))
        return usage("--seed needs a positive integer");
    o.seed = seed;
    o.files = a.files;
    o.model = a.model;
    o.term = a.term;
    o.device = a.device;
    facet::rt::BenchReport r;
    std::string err;
    facet::cli::Progress progress(a.quiet);
    o.progress = [&progress](const std::string& line) { progress.show(line); };
    if (!a.scene.empty() || !a.scene_shaders.empty()) {
        // Each chosen variant beside its full model (NAME__full), on the same samples.
        if (!a.term.empty()) return usage("--term and --scene exclude each other");
        auto prog = facet::loadProgram(a.files);
        facet::rt::ScenePlan plan;
        facet::rt::SceneShaders shaders = facet::rt::SceneShaders::PerMaterial;
        if (int rc = sceneOf(a, *prog, &plan, &shaders)) return rc;
        facet::rt::UnitCode code;
        code.unit.name = "scene_" + plan.scene->name;
        code.f32 = facet::rt::sceneFunctions(plan, shaders, facet::Precision::F32, true);
        code.f64 = facet::rt::sceneFunctions(plan, shaders, facet::Precision::F64, true);
        if (!facet::rt::compileUnitCode(&code, "", &err, o.cpu_arch, false)) return fail(err);
        std::vector<size_t> wanted;
        for (size_t i = 0; i < code.f32.size(); ++i) wanted.push_back(i);
        const bool ok = facet::rt::runBenchOn(o, code, wanted, &r, &err);
        progress.clear();
        if (!ok) return fail(err);
    } else {
        const bool ok = facet::rt::runBench(o, &r, &err);
        progress.clear();
        if (!ok) return fail(err);
    }
    std::cout << facet::rt::formatBenchTable(r);
    if (!a.json.empty()) {
        if (!facet::writeFileAtomic(a.json, facet::rt::benchJson(r), &err)) return fail(err);
        std::cout << "report: " << a.json << "\n";
    }
    if (!a.chart.empty()) {
        if (!facet::writeFileAtomic(a.chart, facet::rt::benchChartSvg(r), &err)) return fail(err);
        std::cout << "chart: " << a.chart << "\n";
    }
    return 0;
}

namespace {

// SVG to PNG through librsvg's rsvg-convert (Debian's librsvg2-bin); "" with *why when it cannot.
std::string svgToPng(const std::string& svg, std::string* why) {
    const std::string base = "/tmp/facet-chart." + std::to_string(getpid());
    const std::string in = base + ".svg", out = base + ".png";
    std::string err;
    if (!facet::writeFileAtomic(in, svg, &err)) return *why = err, "";
    const char* argv[] = {"rsvg-convert", "--format", "png",  "--output",
                          out.c_str(),    in.c_str(), nullptr};
    pid_t pid = 0;
    int st = 0;
    if (posix_spawnp(&pid, "rsvg-convert", nullptr, nullptr, const_cast<char* const*>(argv),
                     environ) != 0) {
        std::remove(in.c_str());
        return *why = "rsvg-convert not found (apt-get install librsvg2-bin)", "";
    }
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
    }
    std::remove(in.c_str());
    std::string png;
    const bool ok = WIFEXITED(st) && WEXITSTATUS(st) == 0 &&
                    facet::readRegularFile(out, size_t(1) << 26, &png, &err);
    std::remove(out.c_str());
    if (!ok) return *why = "rsvg-convert failed", "";
    return png;
}

/// A finite number; false for anything else (trailing text included).
bool parseNumber(const std::string& s, double* out) {
    if (s.empty()) return false;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (*end != 0 || errno == ERANGE || !std::isfinite(v)) return false;
    *out = v;
    return true;
}

/// The view options of render and report: 0 or a usage exit status.
int parseView(const Args& a, facet::lab::RenderView* view) {
    facet::lab::RenderView& v = *view;
    size_t size = static_cast<size_t>(v.size);
    if (!a.size.empty() && (!parseCount(a.size, &size) || size > 4096))
        return usage("--size needs a number of pixels from 1 to 4096, found '" + a.size + "'");
    v.size = static_cast<int>(size);
    if (!a.camera_distance.empty() &&
        (!parseNumber(a.camera_distance, &v.camera_distance) || !(v.camera_distance > 1)))
        return usage("--camera-distance needs a number above 1 (sphere radii), found '" +
                     a.camera_distance + "'");
    if (!a.lights.empty()) v.lights.clear();
    if (a.lights.size() > 16) return usage("at most 16 --light options");
    for (const std::string& text : a.lights) {
        // x,y,z: three numbers, not all zero.
        std::array<double, 3> l{};
        size_t b = 0;
        bool ok = true;
        for (int k = 0; k < 3 && ok; ++k) {
            const size_t e = k < 2 ? text.find(',', b) : text.size();
            ok = e != std::string::npos && parseNumber(text.substr(b, e - b), &l[k]);
            b = e + 1;
        }
        if (!ok || (l[0] == 0 && l[1] == 0 && l[2] == 0))
            return usage(
                "--light needs a direction toward the light as x,y,z (not all 0), "
                "found '" +
                text + "'");
        v.lights.push_back(l);
    }
    if (!a.intensity.empty() && (!parseNumber(a.intensity, &v.intensity) || v.intensity < 0))
        return usage("--intensity needs a number >= 0 (irradiance, W/m^2), found '" + a.intensity +
                     "'");
    if (!a.exposure.empty() &&
        (!parseNumber(a.exposure, &v.exposure) || std::fabs(v.exposure) > 64))
        return usage("--exposure needs a number of stops in [-64, 64], found '" + a.exposure + "'");
    return 0;
}

}  // namespace

int cmdChart(const std::vector<std::string>& args) {
    Args a;
    if (int rc = parse(args, "chart", &a)) return rc;
    if (a.out.empty()) return usage("'chart' needs -o DIR");
    facet::rt::ChartOptions o;
    if (int rc = parseCpu(a, &o.cpu_arch, &o.threads)) return rc;
    if (!parseCount(a.count, &o.count) || o.count > (size_t(1) << 26))
        return usage("--count needs a positive integer of at most 67108864, found '" + a.count +
                     "'");
    size_t reps = o.repetitions;
    if (!parseCount(a.repetitions, &reps) || reps > 1000)
        return usage("--repetitions needs a number from 1 to 1000, found '" + a.repetitions + "'");
    o.repetitions = static_cast<unsigned>(reps);
    size_t seed = 1;
    if (!parseCount(a.seed.empty() ? "1" : a.seed, &seed))
        return usage("--seed needs a positive integer");
    o.seed = seed;
    o.files = a.files;
    o.device = a.device;
    o.use_vulkan = !a.no_vulkan;
    o.only_family = a.family;
    facet::rt::ChartReport r;
    std::string err;
    facet::cli::Progress progress(a.quiet);
    o.progress = [&progress](const std::string& line) { progress.show(line); };
    const bool ok = facet::rt::runChart(o, &r, &err);
    progress.clear();
    if (!ok) return fail(err);
    std::cout << facet::rt::formatChartTable(r);
    std::vector<facet::FileContents> files = {{"chart.json", facet::rt::chartJson(r)}};
    std::string png_why;
    for (const facet::rt::ChartFamily& f : r.families) {
        const std::string svg = facet::rt::chartSvg(r, f);
        files.push_back({f.id + ".svg", svg});
        if (png_why.empty()) {
            std::string png = svgToPng(svg, &png_why);
            if (!png.empty()) files.push_back({f.id + ".png", png});
        }
    }
    if (!png_why.empty()) std::cerr << "facet: warning: no PNG charts: " << png_why << "\n";
    if (!facet::writeFileSetAtomic(a.out, files, &err)) return fail(err);
    std::cout << "chart: " << a.out << "/chart.json and " << r.families.size() << " families (SVG"
              << (png_why.empty() ? ", PNG" : "") << ")\n";
    return 0;
}

int cmdRender(const std::vector<std::string>& args) {
    Args a;
    if (int rc = parse(args, "render", &a)) return rc;
    if (a.out.empty()) return usage("'render' needs an output folder: -o DIR");
    facet::lab::RenderOptions o;
    if (int rc = parseView(a, &o.view)) return rc;
    for (const std::string& n : a.names)
        for (size_t b = 0; b <= n.size();) {
            const size_t e = std::min(n.find(',', b), n.size());
            if (e > b) o.only.push_back(n.substr(b, e - b));
            b = e + 1;
        }
    o.files = a.files;
    o.out_dir = a.out;
    o.use_vulkan = !a.no_vulkan;
    o.device = a.device;
    o.progress = [](const std::string& line) { std::cout << line << "\n" << std::flush; };
    facet::lab::RenderReport r;
    std::string err;
    if (!facet::lab::runRender(o, &r, &err)) return fail(err);
    std::cout << "render: " << r.images.size() << " spheres (" << r.seconds << " s) -> " << a.out
              << "/index.html\n";
    return r.pass() ? 0 : 1;
}

int cmdReport(const std::vector<std::string>& args) {
    Args a;
    if (int rc = parse(args, "report", &a)) return rc;
    if (a.out.empty()) return usage("'report' needs an output folder: -o DIR");
    facet::lab::ReportOptions o;
    if (int rc = parseView(a, &o.view)) return rc;
    if (!parseCount(a.count, &o.count) || o.count > facet::rt::kMaxCheckCount)
        return usage("--count needs a positive integer of at most " +
                     std::to_string(facet::rt::kMaxCheckCount) + ", found '" + a.count + "'");
    if (int rc = countFits(o.count, facet::RecordLayout::kGeometry + 16, 1 << 20)) return rc;
    if (!a.per_region.empty() && !parseCount(a.per_region, &o.samples_per_region))
        return usage("--samples-per-region needs a positive integer, found '" + a.per_region + "'");
    o.files = a.files;
    if (!a.render.empty()) o.render_files = {a.render};
    o.model = a.model;
    o.out_dir = a.out;
    o.use_vulkan = !a.no_vulkan;
    o.device = a.device;
    o.overlays = a.overlays;
    o.speed_accuracy_dir = a.speed_accuracy;
    o.lab_dir = a.lab_dir;
    o.progress = [](const std::string& line) { std::cout << line << "\n" << std::flush; };
    facet::lab::ReportSummary r;
    std::string err;
    if (!facet::lab::runReport(o, &r, &err)) return fail(err);
    std::cout << "report: " << r.pictures << " pictures (" << r.seconds << " s) -> " << a.out
              << "/index.html\n";
    return r.pass() ? 0 : 1;
}
