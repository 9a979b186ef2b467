// Each float backend's transcendentals measured against correctly rounded results
// (transcendentals.h).
#include "facet/runtime/transcendentals.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/format.h"
#include "facet/runtime/spirv.h"
#include "facet/runtime/vulkan.h"
#include "facet_bounds.h"

namespace facet::rt {

namespace {

// The kernel interface of VulkanContext::run (vulkan.h): input and output buffers, the count
// and both strides as push constants.
const char* kShader = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer In { float x[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Out { float y[]; };
layout(push_constant) uniform P { uint count; uint in_stride; uint out_stride; } pc;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    float a = x[i * pc.in_stride], b = x[i * pc.in_stride + 1u];
    precise float e = exp(a);
    precise float e2 = exp2(a);
    precise float l = log(b);
    precise float l2 = log2(b);
    precise float p = pow(b, a);
    uint o = i * pc.out_stride;
    y[o] = e; y[o + 1u] = e2; y[o + 2u] = l; y[o + 3u] = l2; y[o + 4u] = p;
}
)";

constexpr double kSmallestNormal = 1.1754943508222875e-38;  // 2^-126

}  // namespace

std::vector<float> transcendentalInputs(size_t n, uint64_t seed) {
    std::vector<float> ab(2 * n);
    uint64_t s = seed;
    auto next = [&] {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<double>(s >> 11) / 9007199254740992.0;
    };
    for (size_t i = 0; i < n; ++i) {
        ab[2 * i] = static_cast<float>(-80 + 160 * next());
        ab[2 * i + 1] = static_cast<float>(std::exp2(-20 + 23 * next()));
    }
    return ab;
}

bool runTranscendentalsOnVulkan(VulkanContext& vk, const std::vector<float>& ab,
                                std::vector<float>* out, std::string* error) {
    SpirvModule mod;
    if (!compileGlsl(kShader, "transcendentals.comp", true, &mod, error)) return false;
    auto kernel = vk.createKernel(mod.words, error);
    if (!kernel) return false;
    const size_t n = ab.size() / 2;
    out->assign(n * 5, 0.0f);
    return vk.run(*kernel, ab.data(), 2, out->data(), 5, n, nullptr, error);
}

void runTranscendentalsOnCpu(const std::vector<float>& ab, std::vector<float>* out) {
    const size_t n = ab.size() / 2;
    out->assign(n * 5, 0.0f);
    for (size_t i = 0; i < n; ++i) {
        const float a = ab[2 * i], b = ab[2 * i + 1];
        float* o = out->data() + 5 * i;
        o[0] = std::exp(a), o[1] = std::exp2(a), o[2] = std::log(b), o[3] = std::log2(b);
        o[4] = std::pow(b, a);
    }
}

bool TranscendentalErrors::withinTable() const {
    const double ulps[5] = {table.exp, table.exp2, table.log, table.log2, table.pow};
    for (int f = 0; f < 4; ++f)
        if (static_cast<double>(max_ulp[f]) > ulps[f]) return false;
    // pow is judged by its bound (pow_over); log and log2 by their absolute error where the
    // table has one (without, their ulps above cover every value).
    return (table.log_abs == 0 || log_abs <= table.log_abs) &&
           (table.log2_abs == 0 || log2_abs <= table.log2_abs) && pow_over == 0 &&
           (table.ftz || flushed == 0);
}

TranscendentalErrors measureTranscendentals(Backend backend, const std::string& device,
                                            const UlpTable& table, const std::vector<float>& ab,
                                            const std::vector<float>& out) {
    TranscendentalErrors r;
    r.backend = backend;
    r.device = device;
    r.table = table;
    r.inputs = ab.size() / 2;
    for (size_t i = 0; i < r.inputs; ++i) {
        const double a = ab[2 * i], b = ab[2 * i + 1];
        const double exact[5] = {std::exp(a), std::exp2(a), std::log(b), std::log2(b),
                                 std::pow(b, a)};
        for (int f = 0; f < 5; ++f) {
            const float got = out[5 * i + f], want = static_cast<float>(exact[f]);
            if (!std::isfinite(want) || std::fabs(exact[f]) < kSmallestNormal) {
                r.flushed += got == 0.0f && want != 0.0f && std::isfinite(want);
                continue;
            }
            const double err = std::fabs(got - exact[f]);
            if (f == 2) r.log_abs = std::max(r.log_abs, err);
            if (f == 3) r.log2_abs = std::max(r.log2_abs, err);
            // A table without an absolute term for log (glibc's) claims its ulps everywhere.
            const double abs_term = f == 2 ? table.log_abs : table.log2_abs;
            if ((f == 2 || f == 3) && abs_term > 0 && std::fabs(exact[f]) < 1) continue;
            if (f == 4) {
                // Half an ulp of the correctly rounded result is the rounding itself.
                const double allowed =
                    (table.pow + 0.5) * ulpOf(want) + errb::powExtra(exact[f], a, table.log2_abs);
                r.pow_over += err > allowed;
            }
            r.max_ulp[f] = std::max(r.max_ulp[f], ulpDistance(got, want));
        }
    }
    return r;
}

namespace {}  // namespace

std::string transcendentalMarkdown(const std::vector<TranscendentalErrors>& backends,
                                   const std::vector<TranscendentalEffect>& effects) {
    std::ostringstream md;
    md << "## Each backend's transcendentals\n\n";
    if (backends.empty()) return md.str() + "No float backend ran.\n";
    md << "Measured here on " << backends.front().inputs
       << " inputs (a in [-80, 80], b in [2^-20, 8]) against the correctly rounded result: the "
          "largest error in ulps (log, log2 where |result| ≥ 1; nearer 1 their absolute "
          "error), beside the table the agreement bounds assume (judge.h). pow: values over "
          "its bound, pow ulps plus ln 2 · |a| · log2's absolute error.\n\n"
       << "| backend | device | exp | exp2 | log | log2 | pow | log abs | log2 abs | pow over "
          "bound | flushed | within table |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const TranscendentalErrors& e : backends) {
        const double t[5] = {e.table.exp, e.table.exp2, e.table.log, e.table.log2, e.table.pow};
        md << "| " << backendName(e.backend) << " | " << e.device;
        for (int f = 0; f < 5; ++f)
            md << " | " << e.max_ulp[f] << " (" << sigDigits(t[f], 3) << ")";
        md << " | " << sigDigits(e.log_abs, 3) << " (" << sigDigits(e.table.log_abs, 3) << ") | "
           << sigDigits(e.log2_abs, 3) << " (" << sigDigits(e.table.log2_abs, 3) << ") | "
           << e.pow_over << " | " << e.flushed << " | " << (e.withinTable() ? "yes" : "**no**")
           << " |\n";
    }
    md << "\n(In brackets: the table's value.)\n\n## Their effect on the models that call them\n\n";
    if (effects.empty()) return md.str() + "No model calls exp, log or pow.\n";
    md << "Each model's relative error against the exact value on each float backend, over "
          "every sample of the accuracy table: the largest where the inputs allow float "
          "accuracy (κ·u ≤ 1e-6; elsewhere the inputs' rounding dominates, and a result that "
          "underflows is off by 1 on every backend alike), and the 99th percentile. The ratio "
          "is what the driver costs beside the C library.\n\n| model | vulkan max rel (κ·u ≤ "
          "1e-6) | cpu max rel | ratio | vulkan p99 rel | cpu p99 rel |\n"
          "|---|---|---|---|---|---|\n";
    for (const TranscendentalEffect& m : effects)
        md << "| " << m.model << " | " << sigDigits(m.vulkan_max_rel, 3) << " | "
           << sigDigits(m.cpu_max_rel, 3) << " | "
           << (m.cpu_max_rel > 0 ? sigDigits(m.vulkan_max_rel / m.cpu_max_rel, 3) : "–") << " | "
           << sigDigits(m.vulkan_p99_rel, 3) << " | " << sigDigits(m.cpu_p99_rel, 3) << " |\n";
    return md.str();
}

std::string transcendentalJson(const std::vector<TranscendentalErrors>& backends,
                               const std::vector<TranscendentalEffect>& effects) {
    nlohmann::json j;
    j["backends"] = nlohmann::json::array();
    for (const TranscendentalErrors& e : backends) {
        nlohmann::json b;
        b["backend"] = backendName(e.backend);
        b["device"] = e.device;
        b["inputs"] = e.inputs;
        const double t[5] = {e.table.exp, e.table.exp2, e.table.log, e.table.log2, e.table.pow};
        for (int f = 0; f < 5; ++f) {
            b["max_ulp"][kTranscendentalNames[f]] = e.max_ulp[f];
            b["table_ulp"][kTranscendentalNames[f]] = t[f];
        }
        b["log_abs"] = e.log_abs, b["log2_abs"] = e.log2_abs;
        b["table_log_abs"] = e.table.log_abs, b["table_log2_abs"] = e.table.log2_abs;
        b["pow_over_bound"] = e.pow_over;
        b["flushed"] = e.flushed;
        b["within_table"] = e.withinTable();
        j["backends"].push_back(b);
    }
    j["models"] = nlohmann::json::array();
    for (const TranscendentalEffect& m : effects)
        j["models"].push_back({{"model", m.model},
                               {"vulkan_max_rel", m.vulkan_max_rel},
                               {"cpu_max_rel", m.cpu_max_rel},
                               {"vulkan_p99_rel", m.vulkan_p99_rel},
                               {"cpu_p99_rel", m.cpu_p99_rel}});
    return j.dump(1) + "\n";
}

}  // namespace facet::rt
