// lavapipe's and glibc's exp, exp2, log, log2 and pow against correctly rounded results
// (runtime transcendentals.h, the table `facet lab` writes): the measured maxima are within the
// error tables the agreement tolerances use (judge.h, lavapipeUlps(), glibcUlps()). If a driver
// update makes them worse, this test fails and the table must be re-derived. The measurement
// itself is checked first, on results with errors planted by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "facet/runtime/judge.h"
#include "facet/runtime/transcendentals.h"
#include "facet/runtime/vulkan.h"

namespace facet::rt {
namespace {

/// The correctly rounded results of the five functions (double, rounded once).
std::vector<float> roundedResults(const std::vector<float>& ab) {
    std::vector<float> out(ab.size() / 2 * 5);
    for (size_t i = 0; i < ab.size() / 2; ++i) {
        const double a = ab[2 * i], b = ab[2 * i + 1];
        const double r[5] = {std::exp(a), std::exp2(a), std::log(b), std::log2(b), std::pow(b, a)};
        for (int f = 0; f < 5; ++f) out[5 * i + f] = static_cast<float>(r[f]);
    }
    return out;
}

float ulpsAway(float x, int k) {
    for (int i = 0; i < k; ++i) x = std::nextafter(x, INFINITY);
    return x;
}

TEST(Transcendentals, MeasurementFindsPlantedErrors) {
    // Hand-chosen pairs: (a, b) = (1, 4): exp 2.718..., log 1.386 (|log| >= 1), pow 4;
    // (0.5, 1.0001): log(b) ~ 1e-4, where the error is absolute; (-100, 2): exp underflows.
    const std::vector<float> ab = {1, 4, 0.5f, 1.0001f, -100, 2};
    std::vector<float> out = roundedResults(ab);
    const UlpTable& lp = lavapipeUlps();
    TranscendentalErrors exact = measureTranscendentals(Backend::Cpu, "", lp, ab, out);
    for (int f = 0; f < 5; ++f) EXPECT_EQ(exact.max_ulp[f], 0u) << kTranscendentalNames[f];
    EXPECT_EQ(exact.flushed, 0u);  // exp(-100) = 3.7e-44: a subnormal float, not 0
    EXPECT_TRUE(exact.withinTable());
    out[10] = 0;                     // exp(-100) flushed to zero
    out[0] = ulpsAway(out[0], 3);    // exp(1): 3 ulps
    out[2] = ulpsAway(out[2], 5);    // log(4): 5 ulps, |result| >= 1
    out[7] += 1e-6f;                 // log(1.0001): 1e-6 absolute, ~1e-2 relative
    out[4] = ulpsAway(out[4], 200);  // pow(4, 1): 200 ulps, over lavapipe's 128 (log2 term 0)
    TranscendentalErrors r = measureTranscendentals(Backend::Vulkan, "x", lp, ab, out);
    EXPECT_EQ(r.max_ulp[0], 3u);
    EXPECT_EQ(r.max_ulp[2], 5u);
    EXPECT_EQ(r.max_ulp[4], 200u);
    EXPECT_NEAR(r.log_abs, 1e-6, 1e-8);
    EXPECT_EQ(r.pow_over, 1u);
    EXPECT_EQ(r.flushed, 1u);
    EXPECT_FALSE(r.withinTable());
    // glibc's table has no absolute term: log(1.0001)'s 1e-6 is then ~10^5 ulps.
    TranscendentalErrors g = measureTranscendentals(Backend::Cpu, "", glibcUlps(), ab, out);
    EXPECT_GT(g.max_ulp[2], 10000u);
    EXPECT_FALSE(g.withinTable());
}

TEST(Transcendentals, LavapipeWithinItsTable) {
    std::string err;
    VulkanOptions opts;
    auto vk = VulkanContext::create(opts, &err);
    ASSERT_TRUE(vk) << err;
    const std::vector<float> ab = transcendentalInputs(1 << 20, 12345);
    std::vector<float> out;
    ASSERT_TRUE(runTranscendentalsOnVulkan(*vk, ab, &out, &err)) << err;
    const TranscendentalErrors r =
        measureTranscendentals(Backend::Vulkan, vk->device().name, lavapipeUlps(), ab, out);
    RecordProperty("exp_ulp", std::to_string(r.max_ulp[0]));
    std::printf("%s", transcendentalMarkdown({r}, {}).c_str());
    const UlpTable& t = lavapipeUlps();
    EXPECT_LE(r.log_abs, t.log_abs);
    EXPECT_LE(r.log2_abs, t.log2_abs);
    EXPECT_EQ(r.pow_over, 0u);
    EXPECT_LE(r.max_ulp[0], t.exp);
    EXPECT_LE(r.max_ulp[1], t.exp2);
    EXPECT_LE(r.max_ulp[2], t.log);
    EXPECT_LE(r.max_ulp[3], t.log2);
    EXPECT_TRUE(r.withinTable());
}

TEST(Transcendentals, GlibcWithinItsTable) {
    // The CPU side of the same table: glibc's float functions, the same measurement.
    const std::vector<float> ab = transcendentalInputs(1 << 20, 777);
    std::vector<float> out;
    runTranscendentalsOnCpu(ab, &out);
    const TranscendentalErrors r =
        measureTranscendentals(Backend::Cpu, "glibc", glibcUlps(), ab, out);
    const UlpTable& t = glibcUlps();
    EXPECT_LE(r.max_ulp[0], t.exp);
    EXPECT_LE(r.max_ulp[1], t.exp2);
    EXPECT_LE(r.max_ulp[2], t.log);
    EXPECT_LE(r.max_ulp[3], t.log2);
    EXPECT_LE(r.max_ulp[4], t.pow);
    EXPECT_EQ(r.flushed, 0u);
    EXPECT_TRUE(r.withinTable());
}

}  // namespace
}  // namespace facet::rt
