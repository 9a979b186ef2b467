// The benchmark executable's entry point: Google Benchmark's own flags, plus --smoke.
#include <benchmark/benchmark.h>

#include <cstring>
#include <vector>

#include "bench_util.h"

namespace facet::bench {
namespace {
bool g_smoke = false;
}
bool smoke() {
    return g_smoke;
}
}  // namespace facet::bench

int main(int argc, char** argv) {
    std::vector<char*> args;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--smoke") == 0)
            facet::bench::g_smoke = true;
        else
            args.push_back(argv[i]);
    }
    int n = static_cast<int>(args.size());
    benchmark::Initialize(&n, args.data());
    if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
