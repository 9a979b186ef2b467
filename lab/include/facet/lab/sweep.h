// The lab's device sweeps: every term and model over many samples of the sweep stream
// (facet/sweep.h) on lavapipe, generated and reduced in the shader (VulkanContext::sweep), its
// NaN / Inf / negative counts and largest value, and its largest relative difference from the
// CPU float backend's results on the same samples (uploaded as the reference column). A sweep
// of a million samples costs lavapipe about what a thousand-sample buffer run costs in
// transfers, so the lab sweeps the interior of every domain a thousand times more densely than
// its stability regions (256 samples each) probe its edges.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/runtime/check.h"
#include "facet/runtime/sweep.h"

namespace facet::lab {

struct SweepRow {
    std::string function, kind;  // kind as in the stability matrix (D, G, F, model, ...)
    bool unguarded = false;      // an @unguarded form: its NaN are its purpose
    rt::SweepStats device;       // lavapipe, against the CPU's results
    rt::SweepStats cpu;          // the CPU's own counts over the same samples
    float floor = 0;             // the relative difference's absolute floor: 1e-6 × largest
    double seconds = 0;          // the device sweep's wall time
    /// NaN, Inf or negative values on either backend.
    bool unstable() const {
        return device.nan || device.inf || device.negative || cpu.nan || cpu.inf || cpu.negative;
    }
};

/// Sweeps every function of `code` (but visibility forms; only `only` if not empty) over
/// `count` samples of the stream of `seed`. False with *error when a kernel fails.
bool runDeviceSweeps(rt::VulkanContext& vk, const rt::UnitCode& code, const std::string& only,
                     size_t count, uint64_t seed, std::vector<SweepRow>* rows, std::string* error);

/// The report (Markdown) and its JSON.
std::string sweepMarkdown(const std::vector<SweepRow>& rows, size_t count, uint64_t seed);
std::string sweepJson(const std::vector<SweepRow>& rows, size_t count, uint64_t seed);

}  // namespace facet::lab
