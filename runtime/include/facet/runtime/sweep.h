// Sweeps: a model over the sweep stream (facet/sweep.h), its results reduced to a few figures.
// The device generates and reduces a sweep itself (VulkanContext::sweep, vulkan.h); this is the
// CPU's side: the same stream as records, and the same reduction, so that either can be checked
// against the other bit for bit (tests/check/sweep_test.cpp) and the buffer path measured
// against the device's (bench/vulkan_bench.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "facet/runtime/samples.h"
#include "facet/sweep.h"

namespace facet::rt {

/// Samples [first, first + n) of the sweep stream of `params` for `seed` into *out (region
/// Stratified), on every core: each sample depends on its index alone. first + n <= 2^32.
void generateSweepRange(const std::vector<ParamSpec>& params, uint64_t seed, size_t first, size_t n,
                        SampleSet* out);

/// What a sweep reduces to. Counts are of samples; a sample's relative error is its largest
/// lane's |f - r| / max(|r|, floor) in float, over lanes where f and the reference r are finite.
struct SweepStats {
    uint64_t count = 0;                 // samples evaluated
    uint64_t nan = 0;                   // samples with a NaN lane
    uint64_t inf = 0;                   // samples with an infinite lane
    uint64_t negative = 0;              // samples with a negative lane
    float max_value = 0;                // the largest finite |f| of any lane
    float max_error = -1;               // the largest relative error; -1 when nothing was compared
    uint64_t worst_index = UINT64_MAX;  // the sweep index of its sample (the lowest of ties)
    uint32_t version = kSweepVersion;   // the stream's
};

/// Reduces n results f (3 floats each) of samples first ... first + n - 1, against the
/// reference column `reference` (3 floats each, or null for none), as the device does.
SweepStats reduceSweep(const float* f, const float* reference, size_t first, size_t n,
                       float abs_floor);

/// Adds `part` (a later or earlier range of the same sweep) into *total: counts add, maxima
/// take the larger, ties of the error to the lower index.
void mergeSweep(SweepStats* total, const SweepStats& part);

}  // namespace facet::rt
