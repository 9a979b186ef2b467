// Error bounds: the compiled running error analysis (the cpp-bounds target, linked in for the
// standard library) against the IR interpreter it replaced (evaluateWithBounds), on the same
// records with both float backends' tables: `standard` (no transcendentals) and
// `blinn_phong_schlick` (pow). Counter: items_per_second (records, both tables). The interpreter
// is the baseline: compare the rows. The compiled rows' arguments: threads, and whether tables
// a function does not read are computed once (1, as `facet check` runs it) or each (0). A
// function with transcendentals runs both tables in one pass either way (the values and the
// library calls of equal operand bounds once).
#include <benchmark/benchmark.h>

#include <map>

#include "bench_util.h"
#include "facet/runtime/check.h"

namespace {

struct Setup {
    std::unique_ptr<facet::Program> prog;
    facet::rt::UnitCode code;
    const facet::Function* fn = nullptr;
    facet::rt::SampleSet samples;
    std::vector<const facet::rt::UlpTable*> tables;
};

const Setup& setup(const char* model, size_t count) {
    static std::map<std::pair<std::string, size_t>, std::unique_ptr<Setup>> cache;
    auto& s = cache[{model, count}];
    if (s) return *s;
    s = std::make_unique<Setup>();
    s->prog = facet::loadProgram({});
    std::string err;
    facet::rt::prepareUnit(facet::unitsOf(*s->prog, true)[0], true, "", &s->code, &err);
    for (const facet::Function& f : s->code.f64)
        if (f.name == model) s->fn = &f;
    s->samples = facet::rt::generateSamples(s->fn->params, count, 1);
    s->tables = {&facet::rt::lavapipeUlps(), &facet::rt::glibcUlps()};
    return *s;
}

void BM_BoundsInterpreted(benchmark::State& state, const char* model) {
    const Setup& s = setup(model, facet::bench::sized(1 << 15));
    facet::rt::BoundsBatch out;
    for (auto _ : state) {
        facet::rt::interpretBoundsBatch(*s.fn, s.samples.data.data(), s.samples.stride,
                                        s.samples.count(), s.tables, &out);
        benchmark::DoNotOptimize(out.bound[0].data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * s.samples.count()));
}

void BM_BoundsCompiled(benchmark::State& state, const char* model) {
    const Setup& s = setup(model, facet::bench::sized(1 << 20));
    const FacetBoundsFn fn = s.code.bounds.find(*s.fn);
    facet::rt::BoundsBatch out;
    for (auto _ : state) {
        facet::rt::evaluateBoundsBatch(
            fn, s.samples.data.data(), s.samples.stride, s.samples.count(), s.tables, &out,
            static_cast<unsigned>(state.range(0)),
            state.range(1) == 0 || facet::rt::usesTranscendentals(*s.fn));
        benchmark::DoNotOptimize(out.bound[0].data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * s.samples.count()));
}

BENCHMARK_CAPTURE(BM_BoundsInterpreted, standard, "standard")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BoundsCompiled, standard, "standard")
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({2, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BoundsInterpreted, blinn_phong_schlick, "blinn_phong_schlick")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BoundsCompiled, blinn_phong_schlick, "blinn_phong_schlick")
    ->Args({1, 0})
    ->Args({2, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
