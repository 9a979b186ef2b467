// Shared pieces of the benchmark suite: the smoke switch and the sizes it shrinks, and the
// ratios printed after the run (each facet figure against its hand-written baseline).
#pragma once

#include <cstddef>
#include <string>

namespace facet::bench {

// True under `facet_benchmarks --smoke` (CI): every benchmark runs on a tiny input, once, to
// prove it still builds and runs; no figure from a smoke run means anything.
bool smoke();

// `full` elements normally, a few thousand under --smoke.
inline std::size_t sized(std::size_t full) {
    return smoke() ? (full < 4096 ? full : 4096) : full;
}

// A ratio printed in the summary at the end of the run: counter `counter` (a rate such as
// "items_per_second" or "bytes_per_second") of the benchmark named `figure` over the same
// counter of `baseline`, both from this run (the median of the repetitions when there are
// several, else the one run). Names are Google Benchmark's full names ("BM_X/4096/threads:2").
// Register at static initialization, beside the BENCHMARK()s.
bool addRatio(const std::string& label, const std::string& figure, const std::string& baseline,
              const std::string& counter);

}  // namespace facet::bench
