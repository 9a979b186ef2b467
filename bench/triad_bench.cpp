// The memory-bandwidth roofline: a STREAM-style triad a[i] = b[i] + s * c[i] over float arrays
// far larger than the caches, written by hand. A streaming facet kernel is judged against it
// (bytes moved per second, same run). Counters: bytes_per_second (3 arrays of 4 B per element).
#include <benchmark/benchmark.h>

#include <cstddef>
#include <thread>
#include <vector>

#include "bench_util.h"

namespace {

void triad(float* __restrict a, const float* __restrict b, const float* __restrict c, float s,
           std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
}

void BM_Triad(benchmark::State& state) {
    const std::size_t n = facet::bench::sized(std::size_t{1} << 25);  // 3 x 128 MiB
    const unsigned threads = static_cast<unsigned>(state.range(0));
    std::vector<float> a(n, 0.0f), b(n, 1.0f), c(n, 2.0f);
    for (auto _ : state) {
        std::vector<std::thread> pool;
        const std::size_t per = (n + threads - 1) / threads;
        for (unsigned t = 0; t < threads; ++t) {
            const std::size_t lo = t * per, hi = lo + per < n ? lo + per : n;
            pool.emplace_back(
                [&, lo, hi] { triad(a.data() + lo, b.data() + lo, c.data() + lo, 3.0f, hi - lo); });
        }
        for (auto& th : pool) th.join();
        benchmark::DoNotOptimize(a.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n) *
                            12);
}
BENCHMARK(BM_Triad)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
