// The whole standard library to SPIR-V in process (the spirv target of `facet emit --target
// all`: every model's and material's compute and fragment shader, glslang + validation +
// spirv-opt's performance passes + validation), on 1 thread and on one per core, against the
// baseline of the same work done by processes: 30 x (`glslangValidator -V` + `spirv-opt -O`)
// over 30 of the library's shaders (its compute and fragment shaders), one pair after the other (as
// a build script runs them). Counters: seconds of each, shaders, and the ratios
//   library_vs_30_pairs  30 pairs' time / the whole library's time (issue 8's figure)
//   per_shader           one pair's time / one shader's time in process
// Under --smoke only two pairs run.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.h"
#include "facet/driver.h"
#include "facet/emit.h"
#include "facet/runtime/spirv.h"
#include "facet/target.h"

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

double libraryOnce(const std::vector<facet::Unit>& units, unsigned threads, size_t* shaders) {
    facet::rt::setSpirvCompileThreads(threads);
    Clock::time_point t = Clock::now();
    std::vector<facet::OutputFile> out = facet::emitUnits(units, facet::EmitOptions{{"spirv"}});
    const double s = secondsSince(t);
    facet::rt::setSpirvCompileThreads(0);
    *shaders = 0;
    for (const facet::OutputFile& f : out)
        *shaders += f.path.size() > 4 && f.path.compare(f.path.size() - 4, 4, ".spv") == 0;
    benchmark::DoNotOptimize(out.data());
    return s;
}

void BM_SpirvLibrary(benchmark::State& state) {
    facet::rt::registerSpirvTarget();
    // Every shader compiled by glslang: none taken from the build's prebuilt table (spirv.h),
    // until the benchmark returns.
    struct Restore {
        bool was;
        ~Restore() { facet::rt::usePrebuiltModules(was); }
    } restore{facet::rt::usePrebuiltModules(false)};
    auto prog = facet::loadProgram({});
    const std::vector<facet::Unit> units = facet::unitsOf(*prog, true);
    size_t shaders = 0;
    libraryOnce(units, 1, &shaders);  // glslang's process-wide tables, built once (not timed)

    // The baseline's inputs: 30 compute shaders of the library, as files.
    std::vector<facet::Function> fns = facet::functionsOf(units[0], facet::Precision::F32);
    char dir_template[] = "/tmp/facet_spirv_bench_XXXXXX";
    const std::string dir = mkdtemp(dir_template) ? dir_template : "/tmp";
    std::vector<std::string> files;
    for (const facet::Function& fn : fns) {
        if (fn.kind != facet::Function::Kind::Model && fn.kind != facet::Function::Kind::Material)
            continue;
        for (const char* stage : {"comp", "frag"}) {
            if (files.size() == (facet::bench::smoke() ? 2u : 30u)) break;
            files.push_back(dir + "/" + std::to_string(files.size()) + "." + stage);
            std::ofstream(files.back())
                << (stage[0] == 'c' ? facet::emitGlslCompute(fn) : facet::emitGlslFragment(fn));
        }
    }

    std::vector<double> one, all, pairs;
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    for (auto _ : state) {
        one.push_back(libraryOnce(units, 1, &shaders));
        all.push_back(libraryOnce(units, cores, &shaders));
        Clock::time_point t = Clock::now();
        for (const std::string& f : files) {
            const std::string cmd = "glslangValidator -V --target-env vulkan1.1 -o " + f + ".spv " +
                                    f + " >/dev/null && spirv-opt -O " + f + ".spv -o " + f +
                                    ".opt.spv";
            if (std::system(cmd.c_str()) != 0) return state.SkipWithError("a process pair failed");
        }
        pairs.push_back(secondsSince(t));
    }
    for (const std::string& f : files) {
        std::remove(f.c_str());
        std::remove((f + ".spv").c_str());
        std::remove((f + ".opt.spv").c_str());
    }
    rmdir(dir.c_str());
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    const double t1 = median(one), tn = median(all), tp = median(pairs);
    state.counters["shaders"] = static_cast<double>(shaders);
    state.counters["threads"] = cores;
    state.counters["library_1_thread_s"] = t1;
    state.counters["library_all_threads_s"] = tn;
    state.counters["pairs_s"] = tp;
    state.counters["pairs"] = static_cast<double>(files.size());
    state.counters["library_vs_30_pairs"] = tp / tn * (30.0 / files.size());
    state.counters["per_shader"] = (tp / files.size()) / (tn / shaders);
    state.counters["threads_speedup"] = t1 / tn;
}
BENCHMARK(BM_SpirvLibrary)->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
