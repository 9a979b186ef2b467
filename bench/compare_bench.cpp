// The comparison stage of `facet check`: PairAccumulator::add over one chunk of 2^20 samples
// (3 values each), as facet check gives it its values. Two pairs: a float backend against the
// double reference (every value differs by the float rounding; an allowance per value of 1e-6
// relative, as the error bounds give one) and two float backends that agree bit for bit (no
// allowances: the 0-ulp pair). No inputs or regions are kept (the worst lists take the sample
// numbers only). Counter: items_per_second (values). Threads: every core, as facet check splits a
// chunk.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "bench_util.h"
#include "facet/runtime/judge.h"

namespace {

using facet::rt::Backend;

// Smooth reference values in [0, 4] with some exact zeros (a shadowed sample), and a float
// evaluation's values beside them: the reference moved by up to +-8 float rounding errors
// (a hashed amount per value), rounded to float.
struct Values {
    std::vector<double> ref, flt, allowed;
    explicit Values(size_t n) : ref(n), flt(n), allowed(n) {
        for (size_t i = 0; i < n; ++i) {
            const double x = static_cast<double>(i);
            ref[i] = i % 97 == 0 ? 0.0 : 2 + 2 * std::sin(x * 1e-3) * std::cos(x * 7e-6);
            const double moved = static_cast<double>((i * 2654435761u) % 17) - 8;
            flt[i] = static_cast<double>(static_cast<float>(ref[i] * (1 + moved * 0x1p-24)));
            allowed[i] = 1e-6 * std::fabs(ref[i]);
        }
    }
};

void BM_CompareReference(benchmark::State& state) {
    const size_t n = facet::bench::sized(size_t{3} << 20);
    const Values v(n);
    for (auto _ : state) {
        facet::rt::PairAccumulator acc(Backend::Cpu, Backend::Reference, "");
        acc.add(0, n, v.flt.data(), v.ref.data(), v.allowed.data(), nullptr, nullptr, 0, nullptr);
        benchmark::DoNotOptimize(acc.finish().max_rel);
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}
BENCHMARK(BM_CompareReference)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_CompareExact(benchmark::State& state) {
    const size_t n = facet::bench::sized(size_t{3} << 20);
    const Values v(n);
    for (auto _ : state) {
        facet::rt::PairAccumulator acc(Backend::Vulkan, Backend::Cpu, "");
        acc.add(0, n, v.flt.data(), v.flt.data(), nullptr, nullptr, nullptr, 0, nullptr);
        benchmark::DoNotOptimize(acc.finish().max_ulp);
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}
BENCHMARK(BM_CompareExact)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
