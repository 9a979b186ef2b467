// Shared pieces of the benchmark suite: the smoke switch and the sizes it shrinks.
#pragma once

#include <cstddef>

namespace facet::bench {

// True under `facet_benchmarks --smoke` (CI): every benchmark runs on a tiny input, once, to
// prove it still builds and runs; no figure from a smoke run means anything.
bool smoke();

// `full` elements normally, a few thousand under --smoke.
inline std::size_t sized(std::size_t full) {
    return smoke() ? (full < 4096 ? full : 4096) : full;
}

}  // namespace facet::bench
