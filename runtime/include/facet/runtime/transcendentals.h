// Each float backend's own exp, exp2, log, log2 and pow, measured on this machine against
// correctly rounded results: what a driver's transcendentals cost (issue 9; docs/ACCURACY.md).
// The agreement bounds assume the tables of judge.h (glibcUlps, lavapipeUlps); this measures
// what the backend does, beside its table, so a user sees both.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "facet/runtime/backend.h"
#include "facet/runtime/judge.h"

namespace facet::rt {

class VulkanContext;

/// The five functions, in the order of a result record.
inline constexpr const char* kTranscendentalNames[5] = {"exp", "exp2", "log", "log2", "pow"};

/// `n` input pairs (a, b), 2n floats, deterministic for a seed: a uniform in [-80, 80] (exp's
/// range of normal results and past it, into underflow), b log-uniform in [2^-20, 2^3].
std::vector<float> transcendentalInputs(size_t n, uint64_t seed);

/// exp(a), exp2(a), log(b), log2(b), pow(b, a) for each pair: 5 floats a pair, in the order of
/// kTranscendentalNames. On Vulkan: a compute shader with `precise` results, the builtins the
/// emitted GLSL calls. On the CPU: the float overloads of <cmath> the emitted C++ calls
/// (glibc's expf, ..., powf), in this process.
bool runTranscendentalsOnVulkan(VulkanContext& vk, const std::vector<float>& ab,
                                std::vector<float>* out, std::string* error);
void runTranscendentalsOnCpu(const std::vector<float>& ab, std::vector<float>* out);

/// One backend's errors against the correctly rounded result (the double result rounded once
/// to float; double's own error is far below half a float ulp), over the values whose result is
/// a normal float (subnormal and overflowing results are the table's ftz term).
struct TranscendentalErrors {
    Backend backend = Backend::Cpu;
    std::string device;  // the Vulkan device's name, or the C library's
    UlpTable table{};    // what the bounds assume for this backend
    size_t inputs = 0;
    /// The largest distance in ulps per function. log and log2, for a table with an absolute
    /// term for them: where |result| >= 1 only (nearer x = 1 their error is absolute:
    /// log_abs, log2_abs).
    uint64_t max_ulp[5] = {0, 0, 0, 0, 0};
    double log_abs = 0, log2_abs = 0;  // the largest absolute error of log and log2
    /// pow values over the table's bound for them: pow ulps of the result plus the relative
    /// ln 2 · |y| · log2_abs an exp2(y · log2 x) implementation inherits.
    size_t pow_over = 0;
    size_t flushed = 0;  // subnormal results returned as 0
    /// True if every measured error is within `table`.
    bool withinTable() const;
};

TranscendentalErrors measureTranscendentals(Backend backend, const std::string& device,
                                            const UlpTable& table, const std::vector<float>& ab,
                                            const std::vector<float>& out);

/// A model's accuracy on each float backend (from its AccuracyReport): the effect of the
/// transcendentals above on a model that calls them.
struct TranscendentalEffect {
    std::string model;
    /// AccuracyCell::max_rel_conditioned (where the inputs allow float accuracy) and p99_rel.
    double vulkan_max_rel = 0, cpu_max_rel = 0;
    double vulkan_p99_rel = 0, cpu_p99_rel = 0;
};

/// The measured table (a row per backend: ulps per function beside the table's, log's absolute
/// errors, pow's values over its bound) and the effect per model, in Markdown and JSON.
std::string transcendentalMarkdown(const std::vector<TranscendentalErrors>& backends,
                                   const std::vector<TranscendentalEffect>& effects);
std::string transcendentalJson(const std::vector<TranscendentalErrors>& backends,
                               const std::vector<TranscendentalEffect>& effects);

}  // namespace facet::rt
