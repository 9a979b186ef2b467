// lavapipe's exp, exp2, log, log2 and pow against correctly rounded results: the measured
// maxima are the error table the agreement tolerances use (judge.h, lavapipeUlps()). If a
// driver update makes them worse, this test fails and the table must be re-derived.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "facet/runtime/judge.h"
#include "facet/runtime/spirv.h"
#include "facet/runtime/vulkan.h"

namespace facet::rt {
namespace {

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

TEST(Transcendentals, LavapipeWithinItsTable) {
    std::string err;
    VulkanOptions opts;
    auto vk = VulkanContext::create(opts, &err);
    ASSERT_TRUE(vk) << err;
    SpirvModule mod;
    ASSERT_TRUE(compileGlsl(kShader, "transc.comp", true, &mod, &err)) << err;
    auto k = vk->createKernel(mod.words, &err);
    ASSERT_TRUE(k) << err;
    // a in [-80, 80] (exp's range for normal results, and beyond for underflow), b in (0, 8]
    // log-uniformly; pow(b, a) over the results that stay finite.
    const size_t n = 1 << 20;
    std::vector<float> in(n * 2), out(n * 5);
    uint64_t s = 12345;
    auto next = [&] {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<double>(s >> 11) / 9007199254740992.0;
    };
    for (size_t i = 0; i < n; ++i) {
        in[2 * i] = static_cast<float>(-80 + 160 * next());
        in[2 * i + 1] = static_cast<float>(std::exp2(-20 + 23 * next()));
    }
    ASSERT_TRUE(vk->run(*k, in.data(), 2, out.data(), 5, n, nullptr, &err)) << err;
    // exp, exp2: ulps of the result. log, log2: ulps where |result| >= 1, and the largest
    // absolute error anywhere (it is absolute near x = 1). pow: ulps beyond what its log2
    // term explains (judge.h's model of an exp2(y log2 x) implementation).
    const UlpTable& t = lavapipeUlps();
    uint64_t worst[5] = {0, 0, 0, 0, 0};
    double log_abs = 0, log2_abs = 0;
    size_t flushed = 0, pow_over = 0;
    for (size_t i = 0; i < n; ++i) {
        double a = in[2 * i], b = in[2 * i + 1];
        double exact[5] = {std::exp(a), std::exp2(a), std::log(b), std::log2(b), std::pow(b, a)};
        for (int f = 0; f < 5; ++f) {
            float want = static_cast<float>(exact[f]);
            if (!std::isfinite(want) || std::fabs(exact[f]) < 1.1754944e-38) {
                flushed += out[5 * i + f] == 0.0f && exact[f] != 0 && std::isfinite(want);
                continue;  // subnormal or overflowing results: the table's ftz term covers them
            }
            double err = std::fabs(out[5 * i + f] - exact[f]);
            if (f == 2) log_abs = std::max(log_abs, err);
            if (f == 3) log2_abs = std::max(log2_abs, err);
            if ((f == 2 || f == 3) && std::fabs(exact[f]) < 1) continue;
            if (f == 4) {
                double allowed =
                    t.pow * ulpOf(want) + std::fabs(exact[f]) * M_LN2 * std::fabs(a) * t.log2_abs;
                pow_over += err > allowed;
                continue;
            }
            worst[f] = std::max(worst[f], ulpDistance(out[5 * i + f], want));
        }
    }
    RecordProperty("exp_ulp", std::to_string(worst[0]));
    std::printf(
        "lavapipe max ulp: exp %llu, exp2 %llu, log %llu, log2 %llu; log abs %.3g, log2 abs %.3g; "
        "pow values over its bound: %zu; subnormal results flushed: %zu\n",
        (unsigned long long)worst[0], (unsigned long long)worst[1], (unsigned long long)worst[2],
        (unsigned long long)worst[3], log_abs, log2_abs, pow_over, flushed);
    EXPECT_LE(log_abs, t.log_abs);
    EXPECT_LE(log2_abs, t.log2_abs);
    EXPECT_EQ(pow_over, 0u);
    EXPECT_LE(worst[0], t.exp);
    EXPECT_LE(worst[1], t.exp2);
    EXPECT_LE(worst[2], t.log);
    EXPECT_LE(worst[3], t.log2);
}

TEST(Transcendentals, GlibcWithinItsTable) {
    // The CPU side of the same table: glibc's float functions against double, same inputs.
    uint64_t worst[5] = {0, 0, 0, 0, 0};
    uint64_t s = 777;
    auto next = [&] {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<double>(s >> 11) / 9007199254740992.0;
    };
    for (int i = 0; i < (1 << 20); ++i) {
        float a = static_cast<float>(-80 + 160 * next()),
              b = static_cast<float>(std::exp2(-20 + 23 * next()));
        float got[5] = {std::exp(a), std::exp2(a), std::log(b), std::log2(b), std::pow(b, a)};
        double exact[5] = {std::exp(double(a)), std::exp2(double(a)), std::log(double(b)),
                           std::log2(double(b)), std::pow(double(b), double(a))};
        for (int f = 0; f < 5; ++f) {
            float want = static_cast<float>(exact[f]);
            if (!std::isfinite(want) || std::fabs(exact[f]) < 1.1754944e-38) continue;
            worst[f] = std::max(worst[f], ulpDistance(got[f], want));
        }
    }
    const UlpTable& t = glibcUlps();
    EXPECT_LE(worst[0], t.exp);
    EXPECT_LE(worst[1], t.exp2);
    EXPECT_LE(worst[2], t.log);
    EXPECT_LE(worst[3], t.log2);
    EXPECT_LE(worst[4], t.pow);
}

}  // namespace
}  // namespace facet::rt
