#include "facet/runtime/check.h"

#include <chrono>
#include <cmath>

#include "facet/emit.h"
#include "facet/runtime/spirv.h"

namespace facet::rt {

namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

}  // namespace

std::vector<ParamSpec> paramSpecs(const Function& fn) {
    return fn.params;
}

bool needsTangent(const Function& fn) {
    return RecordLayout::of(fn).reads_tangent;
}

bool prepareUnit(const Unit& u, bool builtin, const std::string& cache_dir, UnitCode* out,
                 std::string* error, bool with_terms) {
    out->unit = u;
    auto keep = [&](std::vector<Function> fns) {
        std::vector<Function> r;
        for (Function& f : fns)
            if (with_terms || f.kind == Function::Kind::Model || f.kind == Function::Kind::Material)
                r.push_back(std::move(f));
        return r;
    };
    out->f32 = keep(functionsOf(u, Precision::F32));
    out->f64 = keep(functionsOf(u, Precision::F64));
    if (builtin) {
        out->cpu = &CpuLibrary::builtin();
        return true;
    }
    CpuSources src;
    src.unit = u.name;
    src.symbol = abiSymbol(u.name);
    for (OutputFile& f : emitUnits({u}, EmitOptions{{"cpp", "cpp-double"}}))
        src.files.push_back({f.path, f.contents});
    out->owned = compileCpuLibrary(src, cache_dir.empty() ? defaultCacheDir() : cache_dir,
                                   &out->compile, error);
    out->cpu = out->owned.get();
    return out->cpu != nullptr;
}

std::unique_ptr<Checker> Checker::create(const CheckOptions& options, std::string* error) {
    std::unique_ptr<Checker> c(new Checker());
    c->opts_ = options;
    if (options.use_vulkan) {
        double t0 = now();
        c->vk_ = VulkanContext::create(options.vulkan, error);
        c->vk_start_s_ = now() - t0;
        if (!c->vk_) return nullptr;
    }
    return c;
}

Checker::~Checker() = default;

bool Checker::runVulkan(const Function& fn, const SampleSet& s, std::vector<float>* out,
                        ModelCheck* info, std::string* error) {
    double t0 = now();
    SpirvModule mod;
    if (!compileGlsl(emitGlslCompute(fn), fn.name + ".comp", true, &mod, error)) return false;
    double tk = now();
    std::unique_ptr<Kernel> k = vk_->createKernel(mod.words, error);
    if (!k) return false;
    double t1 = now();
    out->assign(s.count() * 3, 0.0f);
    RunStats stats;
    if (!vk_->run(*k, s.data.data(), s.stride, out->data(), 3, s.count(), &stats, error))
        return false;
    if (info) {
        info->spirv_unoptimized = mod.instructions_unoptimized;
        info->spirv_optimized = mod.instructions;
        info->times.glslang = tk - t0;
        info->times.pipeline = t1 - tk;
        info->times.vulkan_run = now() - t1;
        info->times.vulkan_gpu = stats.gpu_ns * 1e-9;
    }
    return true;
}

static const CpuModel* cpuModel(const UnitCode& code, size_t index, std::string* error) {
    const CpuModel* m = code.cpu->find(code.f32[index].name);
    if (!m) *error = "no compiled CPU code for '" + code.f32[index].name + "'";
    return m;
}

bool Checker::eval(const UnitCode& code, size_t index, const SampleSet& samples,
                   const std::string& backend, std::vector<double>* out, std::string* error) {
    const Function& fn = code.f32[index];
    if (backend == "vulkan") {
        if (!vk_) return *error = "Vulkan is not open", false;
        std::vector<float> f;
        if (!runVulkan(fn, samples, &f, nullptr, error)) return false;
        out->assign(f.begin(), f.end());
        return true;
    }
    const CpuModel* m = cpuModel(code, index, error);
    if (!m) return false;
    if (backend == "cpu") {
        std::vector<float> f;
        runCpuF32(*m, samples, &f);
        out->assign(f.begin(), f.end());
        return true;
    }
    if (backend == "reference") {
        runCpuF64(*m, samples, out);
        return true;
    }
    *error = "unknown backend '" + backend + "' (vulkan, cpu or reference)";
    return false;
}

bool Checker::check(const UnitCode& code, size_t index, ModelCheck* out, std::string* error) {
    const Function& fn = code.f32[index];
    const Function& ref = code.f64[index];
    out->name = fn.name;
    out->kind = fn.kind == Function::Kind::Model ? "model" : "material";
    out->transcendental = usesTranscendentals(fn);
    double t0 = now();
    if (!opts_.samples_csv.empty()) {
        if (!readSamplesCsv(opts_.samples_csv, paramSpecs(fn), needsTangent(fn), &out->sample_set,
                            error, opts_.csv))
            return false;
    } else {
        out->sample_set = generateSamples(paramSpecs(fn), opts_.count, opts_.seed);
    }
    const SampleSet& s = out->sample_set;
    out->samples = s.count();
    out->times.samples = now() - t0;

    const CpuModel* m = cpuModel(code, index, error);
    if (!m) return false;
    std::vector<float> cpu;
    std::vector<double> refv;
    double t1 = now();
    runCpuF32(*m, s, &cpu);
    double t2 = now();
    runCpuF64(*m, s, &refv);
    double t3 = now();
    out->times.cpu_run = t2 - t1;
    out->times.reference_run = t3 - t2;

    // Per-value tolerances from first-order error bounds (judge.h).
    const UlpTable* tables[2] = {&glibcUlps(), &lavapipeUlps()};
    std::vector<double> allow_cpu_ref(s.count() * 3), allow_vk_ref(s.count() * 3),
        allow_vk_cpu(s.count() * 3, 0.0);
    std::vector<uint8_t> unstable_cpu(s.count() * 3), unstable_vk(s.count() * 3),
        unstable_both(s.count() * 3);
    LaneBounds b;
    for (size_t i = 0; i < s.count(); ++i) {
        evaluateWithBounds(ref, s.record(i), tables, &b);
        for (int c = 0; c < 3; ++c) {
            unstable_cpu[i * 3 + c] = b.unstable[0];
            unstable_vk[i * 3 + c] = b.unstable[1];
            unstable_both[i * 3 + c] = b.unstable[0] || b.unstable[1];
            // Doubled: the bound is first order; the neglected terms are O(n² u²), n < 300 ops.
            allow_cpu_ref[i * 3 + c] = std::max(2 * b.bound[0][c], 1e-300);
            allow_vk_ref[i * 3 + c] = std::max(2 * b.bound[1][c], 1e-300);
            // Two float evaluations that differ only in their transcendentals: each is within
            // its own bound of the exact value.
            if (out->transcendental)
                allow_vk_cpu[i * 3 + c] = std::max(2 * (b.bound[0][c] + b.bound[1][c]), 1e-300);
        }
    }
    out->times.bounds = now() - t3;
    std::vector<double> cpud(cpu.begin(), cpu.end());
    if (opts_.test_perturb)
        opts_.test_perturb("cpu", &cpud), opts_.test_perturb("reference", &refv);
    const char* bound_words =
        "2 x first-order running error bound of the float evaluation (half an ulp per + - * / "
        "sqrt, "
        "table ulps per transcendental, constants' float representation error)";
    out->cpu_reference =
        comparePair("cpu", "reference", cpud, refv, allow_cpu_ref, bound_words, &unstable_cpu);
    out->has_vulkan = vk_ != nullptr;
    if (vk_) {
        std::vector<float> vk;
        if (!runVulkan(fn, s, &vk, out, error)) return false;
        std::vector<double> vkd(vk.begin(), vk.end());
        if (opts_.test_perturb) opts_.test_perturb("vulkan", &vkd);
        out->vulkan_cpu = comparePair(
            "vulkan", "cpu", vkd, cpud, allow_vk_cpu,
            out->transcendental
                ? "sum of both targets' doubled running error bounds (transcendentals differ)"
                : "0 ulp: only + - * / sqrt, select, min, max, all exactly rounded on both",
            out->transcendental ? &unstable_both : nullptr);
        out->vulkan_reference =
            comparePair("vulkan", "reference", vkd, refv, allow_vk_ref,
                        "2 x first-order running error bound with lavapipe's transcendental ulps",
                        &unstable_vk);
    }
    return true;
}

}  // namespace facet::rt
