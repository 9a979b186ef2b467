// `facet bench`'s hand-written baseline of `standard` (bench/hand/standard_soa.h) over a sample
// set's columns, timed. Its own translation unit, compiled with the CPU backend's flags (-O3,
// the host's vector ISA unless FACET_CPU_ARCH=portable, no contraction, no errno), so that the
// baseline is the same loop bench/cpu_bench.cpp measures, not one the build's -O2 leaves scalar.
#pragma once

#include "facet/runtime/samples.h"
#include "timing.h"

namespace facet::rt {

bool timeHandStandardF32(const SampleSet& s, unsigned reps, unsigned threads, timing::Timing* t);
bool timeHandStandardF64(const SampleSet& s, unsigned reps, unsigned threads, timing::Timing* t);

}  // namespace facet::rt
