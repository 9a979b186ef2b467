// The hand-written baseline of bench/ computes the model it stands for: bench/hand/
// standard_soa.h, written by hand from the formulas of `standard`'s terms, against facet's
// double reference of `standard` on the generated samples (every region, grazing ones too).
// A baseline that computed something else would make every ratio against it meaningless.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "facet/runtime/check.h"
#include "hand/standard_soa.h"

namespace facet::rt {
namespace {

template <typename T>
std::vector<T> handOn(const SampleSet& s) {
    const size_t n = s.count();
    std::vector<std::vector<T>> c(s.stride, std::vector<T>(n));
    for (size_t i = 0; i < n; ++i)
        for (size_t k = 0; k < s.stride; ++k) c[k][i] = static_cast<T>(s.record(i)[k]);
    std::vector<T> r(n), g(n), b(n), out(n * 3);
    hand::standardSoa<T>(n, c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(),
                         c[5].data(), c[6].data(), c[7].data(), c[8].data(), c[12].data(),
                         c[13].data(), c[14].data(), c[15].data(), c[16].data(), r.data(), g.data(),
                         b.data());
    for (size_t i = 0; i < n; ++i) out[i * 3] = r[i], out[i * 3 + 1] = g[i], out[i * 3 + 2] = b[i];
    return out;
}

// Largest |a - b| / max(|b|, floor) over the values, floor = 1e-6 x the largest |b| (check's
// absolute floor), and the samples where exactly one side is zero (the horizon rule).
template <typename T>
double maxRelative(const std::vector<T>& a, const std::vector<double>& b, size_t* horizon) {
    double top = 0;
    for (double v : b) top = std::max(top, std::fabs(v));
    const double floor = 1e-6 * top;
    double worst = 0;
    *horizon = 0;
    for (size_t i = 0; i < b.size(); ++i) {
        if ((a[i] == 0) != (b[i] == 0)) {
            ++*horizon;
            continue;
        }
        worst = std::max(worst, std::fabs(double(a[i]) - b[i]) / std::max(std::fabs(b[i]), floor));
    }
    return worst;
}

TEST(HandBaseline, StandardSoaComputesTheStandardModel) {
    auto prog = loadProgram({});
    UnitCode code;
    std::string err;
    ASSERT_TRUE(prepareUnits(unitsOf(*prog, true), true, "", &code, &err, false, "standard"))
        << err;
    ASSERT_EQ(RecordLayout::of(code.f32.at(0)).floats,
              17u);  // N L V T, base_color, metallic, roughness
    const SampleSet s = generateSamples(paramSpecs(code.f32[0]), 50000, 3);
    std::vector<double> ref;
    runCpuF64(*code.cpu->find("standard"), s, &ref);
    size_t horizon = 0;
    // In double the two differ by a few ulps of double times the formula's condition, and, since
    // the accuracy rewrites, by the inputs' own rounding: the samples are float unit vectors
    // (|v|^2 = 1 +- 1e-7), on which facet's rewritten forms (|N x H|^2, |L + V| / 2) and the
    // hand loop's transcription of them are different functions, apart by up to ~1e-7 / alpha^2
    // near the GGX peak (alpha^2 >= 0.045^4 = 4.1e-6, so a few 1e-2 at worst). Measured: 3.7e-4.
    // 1e-2 still catches a wrong term (the planted (1 - LoH)^4 gives 0.44).
    EXPECT_LT(maxRelative(handOn<double>(s), ref, &horizon), 1e-2);
    EXPECT_EQ(horizon, 0u);
    // In float, against facet's float variant on the stratified samples (the edge regions put
    // float's rounding at the horizon and at L = -V, where each order of operations gives its
    // own value). Near the GGX peak at the smallest roughness, d = (1 - c^2) + c^2 a2 with
    // a2 >= 0.045^4 = 4.1e-6 loses up to 18 of float's 24 bits, so one ulp of NoH computed in
    // another order moves D by up to 2^-23 * 2 / 4.1e-6 = 0.06 relative: the largest error is
    // bounded by that (0.1 leaves room), the typical one (p99) is a few tens of float ulps.
    std::vector<float> cpu;
    runCpuF32(*code.cpu->find("standard"), s, &cpu);
    const std::vector<float> hand_f = handOn<float>(s);
    std::vector<float> a;
    std::vector<double> b;
    for (size_t i = 0; i < s.count(); ++i) {
        if (s.region[i] != static_cast<uint8_t>(Region::Stratified)) continue;
        for (int c = 0; c < 3; ++c) a.push_back(hand_f[i * 3 + c]), b.push_back(cpu[i * 3 + c]);
    }
    ASSERT_GT(a.size(), s.count() * 3 / 2);
    EXPECT_LT(maxRelative(a, b, &horizon), 0.1);
    EXPECT_EQ(horizon, 0u);
    std::vector<double> rel;
    for (size_t i = 0; i < a.size(); ++i)
        rel.push_back(b[i] == 0 ? 0 : std::fabs(a[i] - b[i]) / std::fabs(b[i]));
    std::sort(rel.begin(), rel.end());
    const double p99 = rel[rel.size() * 99 / 100];
    EXPECT_LT(p99, 64 * 1.2e-7) << "p99 relative error";  // 64 float ulps (2^-23 = 1.2e-7)
    std::printf("hand vs facet float: max %.3g, p99 %.3g relative\n", rel.back(), p99);
}

}  // namespace
}  // namespace facet::rt
