// The CPU backend against its hand-written baseline: the `standard` model (GGX
// metallic-roughness) as a hand-written SoA loop (hand/standard_soa.h) and as facet's emitted
// batch through the CPU runner, on the same generated samples, on 1 and 2 threads, in cache
// (2^16 samples) and streaming from memory (2^22 samples, ~300 MB of records). The runner is
// measured twice: on columns (runCpuColumnsF32, the baseline's inputs) and on the sample
// records in place (runCpuF32, what `facet check` runs). Counters: items_per_second (model
// evaluations) and bytes_per_second (bytes the loop must read and write: 14 used columns + 3
// results for the column loops, whole 17-float records + 3 results for the record runner),
// compared in the summary with the triad (triad_bench.cpp).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.h"
#include "facet/program.h"
#include "facet/runtime/check.h"
#include "hand/standard_soa.h"

namespace {

using facet::rt::SampleSet;

struct Inputs {
    facet::rt::UnitCode code;
    const facet::rt::CpuModel* model = nullptr;
    SampleSet records;
    std::vector<std::vector<float>> cols;  // record_floats columns
    std::vector<float> out_cols[3];
    std::vector<float> out_records;
};

// The standard model's inputs of n generated samples (the check's generator, seed 1), as records
// and as columns; built once per size.
Inputs& inputs(std::size_t n) {
    static std::map<std::size_t, std::unique_ptr<Inputs>> cache;
    auto& slot = cache[n];
    if (slot) return *slot;
    slot = std::make_unique<Inputs>();
    Inputs& in = *slot;
    static auto prog = facet::loadProgram({});
    std::string err;
    if (!facet::rt::prepareUnits(facet::unitsOf(*prog, true), true, "", &in.code, &err, false,
                                 "standard") ||
        in.code.f32.empty() || !(in.model = in.code.cpu->find("standard"))) {
        std::fprintf(stderr, "cpu_bench: cannot prepare standard: %s\n", err.c_str());
        std::abort();
    }
    in.records = facet::rt::generateSamples(facet::rt::paramSpecs(in.code.f32[0]), n, 1);
    const std::size_t stride = in.records.stride;
    in.cols.assign(stride, std::vector<float>(n));
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < stride; ++c) in.cols[c][i] = in.records.record(i)[c];
    for (auto& o : in.out_cols) o.assign(n, 0.0f);
    in.out_records.assign(n * 3, 0.0f);
    return in;
}

// fn(first, len) over [0, n) on `threads` threads, split by index as the runner splits.
template <typename Fn>
void split(std::size_t n, unsigned threads, Fn fn) {
    std::vector<std::thread> pool;
    const std::size_t per = (n + threads - 1) / threads;
    for (unsigned t = 1; t < threads; ++t) {
        const std::size_t lo = t * per;
        if (lo < n) pool.emplace_back([=] { fn(lo, std::min(per, n - lo)); });
    }
    fn(0, std::min(per, n));
    for (auto& th : pool) th.join();
}

void setCounters(benchmark::State& state, std::size_t n, std::size_t bytes_per_sample) {
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * n * bytes_per_sample));
}

constexpr std::size_t kColumnBytes = (14 + 3) * 4;  // N L V, base_color, metallic, roughness
constexpr std::size_t kRecordBytes = (17 + 3) * 4;  // the whole record (T too)

void BM_StandardHand(benchmark::State& state) {
    const std::size_t n = facet::bench::sized(static_cast<std::size_t>(state.range(0)));
    const unsigned threads = static_cast<unsigned>(state.range(1));
    Inputs& in = inputs(n);
    auto c = [&](int k, std::size_t at) { return in.cols[k].data() + at; };
    for (auto _ : state) {
        split(n, threads, [&](std::size_t lo, std::size_t len) {
            facet::hand::standardSoa<float>(
                len, c(0, lo), c(1, lo), c(2, lo), c(3, lo), c(4, lo), c(5, lo), c(6, lo), c(7, lo),
                c(8, lo), c(12, lo), c(13, lo), c(14, lo), c(15, lo), c(16, lo),
                in.out_cols[0].data() + lo, in.out_cols[1].data() + lo, in.out_cols[2].data() + lo);
        });
        benchmark::ClobberMemory();
    }
    setCounters(state, n, kColumnBytes);
}

void BM_StandardFacetColumns(benchmark::State& state) {
    const std::size_t n = facet::bench::sized(static_cast<std::size_t>(state.range(0)));
    const unsigned threads = static_cast<unsigned>(state.range(1));
    Inputs& in = inputs(n);
    std::vector<const float*> cols;
    for (auto& c : in.cols) cols.push_back(c.data());
    float* out[3] = {in.out_cols[0].data(), in.out_cols[1].data(), in.out_cols[2].data()};
    for (auto _ : state) {
        facet::rt::runCpuColumnsF32(*in.model, n, cols.data(), out, threads);
        benchmark::ClobberMemory();
    }
    setCounters(state, n, kColumnBytes);
}

void BM_StandardFacetRecords(benchmark::State& state) {
    const std::size_t n = facet::bench::sized(static_cast<std::size_t>(state.range(0)));
    const unsigned threads = static_cast<unsigned>(state.range(1));
    Inputs& in = inputs(n);
    for (auto _ : state) {
        facet::rt::runCpuF32(*in.model, in.records, &in.out_records, threads);
        benchmark::ClobberMemory();
    }
    setCounters(state, n, kRecordBytes);
}

constexpr int64_t kCache = 1 << 16, kStream = 1 << 22;

void sizes(benchmark::internal::Benchmark* b) {
    b->ArgNames({"n", "threads"});
    for (int64_t n : {kCache, kStream})
        for (int64_t t : {1, 2}) b->Args({n, t});
    b->UseRealTime()->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_StandardHand)->Apply(sizes);
BENCHMARK(BM_StandardFacetColumns)->Apply(sizes);
BENCHMARK(BM_StandardFacetRecords)->Apply(sizes);

std::string name(const char* bm, int64_t n, int threads) {
    return std::string(bm) + "/n:" + std::to_string(n) + "/threads:" + std::to_string(threads) +
           "/real_time";
}

const bool registered = [] {
    using facet::bench::addRatio;
    for (int t : {1, 2}) {
        const std::string th = std::to_string(t) + (t == 1 ? " thread" : " threads");
        addRatio("cpu batch (columns) / hand SoA loop, in cache, " + th,
                 name("BM_StandardFacetColumns", kCache, t), name("BM_StandardHand", kCache, t),
                 "items_per_second");
        addRatio("cpu runner (records, as check) / hand SoA loop, in cache, " + th,
                 name("BM_StandardFacetRecords", kCache, t), name("BM_StandardHand", kCache, t),
                 "items_per_second");
    }
    for (const char* bm : {"BM_StandardFacetRecords", "BM_StandardFacetColumns", "BM_StandardHand"})
        addRatio(std::string(bm + 3) + " streaming, 2 threads / triad roofline (bytes/s)",
                 name(bm, kStream, 2), "BM_Triad/2/real_time", "bytes_per_second");
    return true;
}();

}  // namespace
