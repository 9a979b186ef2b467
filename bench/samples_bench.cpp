// Sample generation: generateSampleRange, as `facet check` streams it, for `standard`'s
// parameters (1M samples a chunk, into the same set each time). Counter: items_per_second
// (samples). Threads: every core (the generator splits a range; the stream does not depend on the
// split).
#include <benchmark/benchmark.h>

#include "bench_util.h"
#include "facet/driver.h"
#include "facet/lower.h"
#include "facet/runtime/samples.h"

namespace {

void samples(benchmark::State& state, facet::rt::SampleStream stream) {
    auto prog = facet::loadProgram({});
    std::vector<facet::IrParam> params;
    for (const facet::Unit& u : facet::unitsOf(*prog, true))
        for (const facet::ModelDecl* m : u.models)
            if (m->name == "standard") params = facet::lowerModel(*m, facet::Precision::F32).params;
    const size_t n = facet::bench::sized(1 << 20);
    facet::rt::SampleSet s;  // reused, as facet check reuses its chunk's set: first touched
    facet::rt::generateSampleRange(params, n, 1, 0, n, &s, stream);  // here, outside the timing
    for (auto _ : state) {
        facet::rt::generateSampleRange(params, n, 1, 0, n, &s, stream);
        benchmark::DoNotOptimize(s.data.data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}
// Stream v2 (samples.h; `facet check --sample-stream v2`).
void BM_Samples(benchmark::State& state) {
    samples(state, facet::rt::SampleStream::V2);
}
// Stream v1, the default stream: the baseline of the same run.
void BM_SamplesV1(benchmark::State& state) {
    samples(state, facet::rt::SampleStream::V1);
}
BENCHMARK(BM_Samples)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SamplesV1)->UseRealTime()->Unit(benchmark::kMillisecond);
const bool kRatio =
    facet::bench::addRatio("sample generation, stream v2 / stream v1", "BM_Samples/real_time",
                           "BM_SamplesV1/real_time", "items_per_second");

}  // namespace
