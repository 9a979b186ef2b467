// facet check in chunks: the sample stream is the same in pieces as whole, a chunked check
// reports what one pass reports, and the streamed statistics (p99 from a histogram, max_rel
// with a floor known only at the end, the worst values) match a direct computation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "../support/test_util.h"
#include "facet/runtime/check.h"
#include "pair_reports.h"

namespace facet::rt {
namespace {

std::vector<ParamSpec> someParams() {
    ParamSpec a, r, b;
    a.name = "albedo", a.type = Type::Rgb, a.has_range = true, a.lo = 0, a.hi = 1;
    r.name = "roughness", r.has_range = true, r.lo = 0.01, r.hi = 10;  // log-uniform
    r.default_value[0] = 0.5;
    b.name = "two_sided", b.type = Type::Bool;
    return {a, r, b};
}

TEST(Stream, SampleRangesAreSlicesOfTheWholeStream) {
    const std::vector<ParamSpec> params = someParams();
    for (size_t count : {1u, 7u, 100u, 1001u, 4099u}) {
        const SampleSet whole = generateSamples(params, count, 11);
        for (size_t chunk : {1u, 3u, 64u, 1000u}) {
            std::vector<float> data;
            std::vector<uint8_t> region;
            for (size_t first = 0; first < count; first += chunk) {
                SampleSet s = generateSampleRange(params, count, 11, first, chunk);
                EXPECT_EQ(s.stride, whole.stride);
                EXPECT_EQ(s.count(), std::min(chunk, count - first));
                data.insert(data.end(), s.data.begin(), s.data.end());
                region.insert(region.end(), s.region.begin(), s.region.end());
            }
            ASSERT_EQ(data.size(), whole.data.size()) << count << " / " << chunk;
            // Bit for bit (memcmp: NaN-safe, -0 distinct from 0).
            EXPECT_EQ(std::memcmp(data.data(), whole.data.data(), data.size() * sizeof(float)), 0)
                << count << " in chunks of " << chunk;
            EXPECT_EQ(region, whole.region) << count << " in chunks of " << chunk;
        }
    }
    // Past the end: clipped.
    EXPECT_EQ(generateSampleRange(params, 10, 1, 8, 5).count(), 2u);
    EXPECT_EQ(generateSampleRange(params, 10, 1, 12, 5).count(), 0u);
}

TEST(Stream, P99IsExactBelowTheHistogramsLimitAndAnUpperBoundAbove) {
    // 1000 values with distances 0..999 (a permutation, so order does not matter): the 0-based
    // k-th smallest with k = floor(0.99 * 1000) = 990 is 990.
    std::vector<double> a, b, allowed;
    for (uint64_t i = 0; i < 1000; ++i) {
        uint64_t d = (i * 337) % 1000;
        a.push_back(floatUlpsFrom(1, static_cast<int32_t>(d)));
        b.push_back(1.0);
        allowed.push_back(1.0);
    }
    PairAccumulator acc(Backend::Cpu, Backend::Reference, "");
    for (size_t first = 0; first < a.size(); first += 99)  // chunks of 33 samples
        acc.add(first / 3, std::min<size_t>(99, a.size() - first), a.data() + first,
                b.data() + first, allowed.data() + first, nullptr, nullptr, 0, nullptr);
    PairReport r = acc.finish();
    EXPECT_EQ(r.values, 1000u);
    EXPECT_EQ(r.p99_ulp, 990u);
    EXPECT_TRUE(r.p99_exact);
    EXPECT_EQ(r.max_ulp, 999u);

    // Distances 100000 + i for i in [0, 200): all past kExactUlps = 65536, in [2^16, 2^17):
    // the p99 (100000 + 198) is reported as the bucket's top edge, 2^17 - 1, and marked.
    PairAccumulator big(Backend::Cpu, Backend::Reference, "");
    std::vector<double> a2, b2(200, 1.0), al2(200, 1.0);
    for (uint64_t i = 0; i < 200; ++i)
        a2.push_back(floatUlpsFrom(1, static_cast<int32_t>(100000 + i)));
    big.add(0, 200, a2.data(), b2.data(), al2.data(), nullptr, nullptr, 0, nullptr);
    PairReport rb = big.finish();
    EXPECT_FALSE(rb.p99_exact);
    EXPECT_EQ(rb.p99_ulp, (uint64_t{1} << 17) - 1);
    EXPECT_GE(rb.p99_ulp, 100000u + 198u);
    EXPECT_EQ(rb.max_ulp, 100199u);
}

TEST(Stream, MaxRelUsesTheFloorOfTheWholeStream) {
    // b = 1e-9 with a 1e-10 difference in the first chunk, b = 1 in the second. The floor is
    // 1e-6 × 1 = 1e-6, so the first value's relative error is 1e-10 / 1e-6 = 1e-4 (not
    // 1e-10 / 1e-9 = 0.1, what a floor from the first chunk alone, 1e-15, would give).
    std::vector<double> a = {1e-9 + 1e-10, 1e-9, 1e-9, 1.0, 1.0, 1.0};
    std::vector<double> b = {1e-9, 1e-9, 1e-9, 1.0, 1.0, 1.0};
    std::vector<double> allowed(6, 1.0);
    PairAccumulator acc(Backend::Vulkan, Backend::Reference, "");
    acc.add(0, 3, a.data(), b.data(), allowed.data(), nullptr, nullptr, 0, nullptr);
    acc.add(1, 3, a.data() + 3, b.data() + 3, allowed.data() + 3, nullptr, nullptr, 0, nullptr);
    EXPECT_NEAR(acc.finish().max_rel, 1e-10 / 1e-6, 1e-12);
}

TEST(Stream, MaxRelKeepsALaterLargerDifferenceOfASmallerRatio) {
    // A: |a - b| = 1e-6 at b = 1e-5 (ratio 0.1), then B: 1e-4 at b = 1e-2 (ratio 0.01), then
    // b = 1e3, equal, which sets the floor to 1e-6 x 1e3 = 1e-3. By the definition, A gives
    // 1e-6 / max(1e-5, 1e-3) = 1e-3 and B 1e-4 / max(1e-2, 1e-3) = 1e-2: B's, though its ratio
    // was the smaller when it came (a point is dropped only where one with at least its
    // difference and its ratio was seen).
    std::vector<double> b = {1e-5, 1e-2, 1e3}, a = {1e-5 + 1e-6, 1e-2 + 1e-4, 1e3};
    std::vector<double> allowed(3, 1.0);
    PairAccumulator acc(Backend::Cpu, Backend::Reference, "");
    acc.add(0, 3, a.data(), b.data(), allowed.data(), nullptr, nullptr, 0, nullptr);
    EXPECT_NEAR(acc.finish().max_rel, 1e-2, 1e-12);
}

TEST(Stream, MaxRelIsTheWholeStreamsInOnePassWhateverTheOrder) {
    // |b| over 30 decades, differences over 20, with the stream's largest |b| placed first,
    // last or nowhere special: the streamed max_rel (one pass, the floor known only at the end)
    // equals the definition computed directly here over the whole stream, bit for bit.
    std::mt19937_64 g(5);
    std::uniform_real_distribution<double> u(0, 1);
    for (int order = 0; order < 3; ++order) {
        std::vector<double> a, b;
        for (int i = 0; i < 3000; ++i) {
            const double bi = (u(g) < 0.5 ? -1 : 1) * std::pow(10.0, -24 + 30 * u(g));
            b.push_back(i % 97 == 0 ? 0.0 : bi);
            a.push_back(b.back() + std::fabs(bi) * std::pow(10.0, -12 + 20 * u(g)));
        }
        auto big = std::max_element(b.begin(), b.end(),
                                    [](double x, double y) { return std::fabs(x) < std::fabs(y); });
        const size_t at = static_cast<size_t>(big - b.begin());
        const size_t to = order == 0 ? 0 : order == 1 ? b.size() - 1 : at;
        std::swap(b[at], b[to]), std::swap(a[at], a[to]);
        double largest = 0;
        for (double x : b) largest = std::max(largest, std::fabs(x));
        const double floor = std::max(1e-6 * largest, 1e-30);
        double want = 0;
        for (size_t i = 0; i < a.size(); ++i)
            want = std::max(want, std::fabs(a[i] - b[i]) / std::max(std::fabs(b[i]), floor));
        std::vector<double> allowed(a.size(), 1e300);
        PairAccumulator acc(Backend::Cpu, Backend::Reference, "");
        for (size_t first = 0; first < a.size(); first += 300)
            acc.add(first / 3, 300, a.data() + first, b.data() + first, allowed.data() + first,
                    nullptr, nullptr, 0, nullptr);
        EXPECT_EQ(acc.finish().max_rel, want) << "order " << order;
        EXPECT_EQ(comparePair(Backend::Cpu, Backend::Reference, a, b, allowed, "").max_rel, want);
    }
}

TEST(Stream, ErrorAgainstBoundIsTheLargestQuotientOverTheBoundedValues) {
    // Values (diff, allowed): (0.5, 1) -> 0.5, (3, 2) -> 1.5 (over: fails), (0, 0) identical
    // (not bounded), (1e-3, 1e-2) -> 0.1, one per chunk of one sample: the pair's worst error
    // against its bound is 1.5, whatever chunk it came in.
    std::vector<double> b = {1, 1, 1, 2, 2, 2}, a = {1.5, 4, 1, 2.001, 2, 2};
    std::vector<double> allowed = {1, 2, 0, 1e-2, 1e300, 1e300};
    PairAccumulator acc(Backend::Cpu, Backend::Reference, "");
    acc.add(0, 3, a.data(), b.data(), allowed.data(), nullptr, nullptr, 0, nullptr);
    acc.add(1, 3, a.data() + 3, b.data() + 3, allowed.data() + 3, nullptr, nullptr, 0, nullptr);
    const PairReport r = acc.finish();
    EXPECT_TRUE(r.bounded);
    EXPECT_EQ(r.max_over_bound, 1.5);
    EXPECT_EQ(r.over_tolerance, 1u);
    // Every allowance 0 (a 0-ulp pair): nothing is bounded, the quotient stays 0.
    std::vector<double> zero(6, 0);
    const PairReport e = comparePair(Backend::Vulkan, Backend::Cpu, b, b, zero, "");
    EXPECT_FALSE(e.bounded);
    EXPECT_EQ(e.max_over_bound, 0);
}

TEST(Stream, QuotientsARoundingApartAreToldApart) {
    // The comparison skips a division where a product shows the quotient cannot exceed the
    // maximum so far; quotients a rounding or two above it must still count. Error against the
    // bound: differences d_k = 0.5 + k ulp(0.5) (b = 0, so |a - b| = d_k exactly) against an
    // allowance of 3: the figure is fl(d_max / 3), the last one's, computed here directly.
    std::vector<double> a, b, allowed;
    double d = 0.5;
    for (int k = 0; k < 30; ++k, d = std::nextafter(d, 1.0)) {
        a.push_back(d), b.push_back(0), allowed.push_back(3);
    }
    EXPECT_EQ(comparePair(Backend::Cpu, Backend::Reference, a, b, allowed, "").max_over_bound,
              a.back() / 3);
    // The relative error: first |a - b| = 2^-20 at b = 1 (ratio 2^-20), then a smaller
    // difference 2^-21 + 2^-52 at b = 0.5, whose ratio 2^-20 + 2^-51 is larger by 2^-31
    // relative (the floor, 1e-6 x 1, is below both |b|): max_rel is that ratio, exactly.
    const std::vector<double> rb = {1, 0.5, 0.5}, ra = {1 + 0x1p-20, 0.5 + 0x1p-21 + 0x1p-52, 0.5};
    const double want = (0x1p-21 + 0x1p-52) / 0.5;
    ASSERT_GT(want, 0x1p-20);
    EXPECT_EQ(comparePair(Backend::Cpu, Backend::Reference, ra, rb, std::vector<double>(3, 1.0), "")
                  .max_rel,
              want);
}

TEST(Stream, ValuesEqualOnBothSidesAreRecordedAsTheGeneralCaseWould) {
    // 3000 values, a = b bit for bit, allowance 0, but: b = 1e10 at 500 (the stream's largest
    // finite |b|: the floor is 1e-6 x 1e10), a = b = +Inf at 800 (not finite: not in the floor),
    // allowances of the least subnormal at 1200 (bounded), -0 at 1500 (a tolerance >= 0), -1 at
    // 1700 and NaN at 1900 (no tolerance: each value over it), a = b + 1 with b = 1 at 2500
    // (allowance 1e300: max_rel 1 / 1e4, 2^23 ulp), and values 10, 20, 30 unstable. Expected
    // from the definitions (PairReport), which the shortcut for a value both sides give bit for
    // bit (addSerial) must keep: its conditions are what these values probe.
    const size_t n = 3000;
    std::vector<double> b(n), allowed(n, 0.0);
    for (size_t i = 0; i < n; ++i) b[i] = 1 + static_cast<double>(i) * 1e-3;
    b[500] = 1e10, b[800] = INFINITY, b[2500] = 1;
    std::vector<double> a = b;
    a[2500] = 2, allowed[2500] = 1e300;
    allowed[1200] = 5e-324, allowed[1500] = -0.0, allowed[1700] = -1, allowed[1900] = NAN;
    std::vector<uint8_t> unstable(n, 0);
    unstable[10] = unstable[20] = unstable[30] = 1;
    PairAccumulator acc(Backend::Cpu, Backend::Reference, "");
    acc.add(0, n, a.data(), b.data(), allowed.data(), unstable.data(), nullptr, 0, nullptr);
    const PairReport r = acc.finish();
    EXPECT_EQ(r.values, n);
    EXPECT_EQ(r.nonfinite_mismatch, 0u);
    EXPECT_EQ(r.over_tolerance, 2u);
    EXPECT_EQ(r.unstable, 3u);
    EXPECT_TRUE(r.bounded);
    EXPECT_EQ(r.max_ulp, uint64_t{1} << 23);
    EXPECT_DOUBLE_EQ(r.max_rel, 1 / (1e-6 * 1e10));
    // b against itself, every allowance 0 but the least subnormal's at 1200: bounded with it,
    // not without it.
    for (double tiny : {5e-324, 0.0}) {
        std::vector<double> zero(n, 0.0);
        zero[1200] = tiny;
        PairAccumulator e(Backend::Vulkan, Backend::Cpu, "");
        e.add(0, n, b.data(), b.data(), zero.data(), nullptr, nullptr, 0, nullptr);
        EXPECT_EQ(e.finish().bounded, tiny > 0) << tiny;
    }
}

TEST(Stream, NonFiniteValuesMatchOnlyTheSameNonFiniteValue) {
    // Inf and -Inf, Inf and NaN, a number and NaN: each a mismatch; Inf and Inf, -Inf and -Inf,
    // NaN and NaN (any sign): a match; three samples of three lanes. Allowances are huge, so only
    // non-finiteness decides.
    const double inf = INFINITY, nan = NAN;
    std::vector<double> a = {inf, inf, 1, inf, -inf, nan, -nan, 2, 2},
                        b = {-inf, nan, nan, inf, -inf, nan, nan, 2, 2};
    std::vector<double> allowed(a.size(), 1e300);
    const PairReport r = comparePair(Backend::Cpu, Backend::Reference, a, b, allowed, "");
    EXPECT_EQ(r.nonfinite_mismatch, 3u);
    EXPECT_EQ(r.over_tolerance, 0u);
}

TEST(UlpDistance, CountsTheFloatsBetweenTwoValuesAcrossZero) {
    // Derived from the binary32 format, not from the implementation: [0, 1) holds 2^23
    // subnormals (zero included) and 126 normal binades (exponents -126 .. -1) of 2^23 floats
    // each, 127 * 2^23 in all; -1 lies as many floats below -0 as 1 above +0, and +0 and -0 are
    // one value. Small cases are counted with nextafter.
    const uint64_t below_one = 127ull << 23;
    EXPECT_EQ(ulpDistance(1.0f, 0.0f), below_one);
    EXPECT_EQ(ulpDistance(1.0f, -1.0f), 2 * below_one);
    EXPECT_EQ(ulpDistance(-1.0f, 1.0f), 2 * below_one);
    EXPECT_EQ(ulpDistance(0.0f, -0.0f), 0u);
    const float tiny = std::nextafter(0.0f, 1.0f);
    EXPECT_EQ(std::nextafter(std::nextafter(tiny, -1.0f), -1.0f), -tiny);  // two steps
    EXPECT_EQ(ulpDistance(tiny, -tiny), 2u);
    EXPECT_EQ(ulpDistance(-2.0f, std::nextafter(-2.0f, -4.0f)), 1u);
    EXPECT_EQ(ulpDistance(NAN, NAN), 0u);
    EXPECT_EQ(ulpDistance(NAN, 1.0f), UINT64_MAX);
    // The pair statistics see it: a sign flip is the largest distance, not a match.
    std::vector<double> a = {0.5, 1, 1}, b = {-0.5, 1, 1}, allowed(3, 1e300);
    const PairReport r = comparePair(Backend::Cpu, Backend::Reference, a, b, allowed, "");
    EXPECT_EQ(r.max_ulp, 2 * (126ull << 23));  // [0, 0.5): one binade fewer
}

TEST(Stream, WorstValuesKeepTheirSamplesInputs) {
    // Three samples of stride 2; the second sample's g channel fails, the third's b channel is
    // the farthest apart of the rest.
    std::vector<float> records = {1, 2, 3, 4, 5, 6};
    std::vector<uint8_t> regions = {0, 4, 2};
    std::vector<double> b(9, 1.0), a = b, allowed(9, 1e-3);
    a[4] = 1.5;                     // sample 1, channel g: over tolerance
    a[8] = floatUlpsFrom(1, 1000);  // sample 2, channel b: within tolerance, 1000 ulps
    a[0] = floatUlpsFrom(1, 3);     // sample 0, channel r: 3 ulps
    PairAccumulator acc(Backend::Vulkan, Backend::Cpu, "");
    acc.add(0, 3, a.data(), b.data(), allowed.data(), nullptr, records.data(), 2, regions.data());
    acc.add(1, 6, a.data() + 3, b.data() + 3, allowed.data() + 3, nullptr, records.data() + 2, 2,
            regions.data() + 1);
    PairReport r = acc.finish();
    EXPECT_EQ(r.over_tolerance, 1u);
    ASSERT_EQ(r.worst.size(), 3u);
    EXPECT_EQ(r.worst[0].sample, 1u);
    EXPECT_EQ(r.worst[0].channel, 1);
    EXPECT_EQ(r.worst[0].inputs, (std::vector<float>{3, 4}));
    EXPECT_EQ(r.worst[0].region, 4);
    EXPECT_EQ(r.worst[1].sample, 2u);
    EXPECT_EQ(r.worst[1].ulp, 1000u);
    EXPECT_EQ(r.worst[1].inputs, (std::vector<float>{5, 6}));
    EXPECT_EQ(r.worst[2].sample, 0u);
    EXPECT_EQ(r.worst[2].ulp, 3u);
}

TEST(Stream, AnySplitOverThreadsReportsWhatOneThreadReports) {
    // 150000 samples in two chunks (60000: one part; 90000: parts from sample 105000 on with 2
    // or more threads): random ulp distances below 50, unstable values, |b| over 12 decades;
    // planted: a NaN against a number (sample 120000) and the largest excess and relative error
    // (140000), both in the later part, and ties of 60 ulps across the part boundary (104995,
    // 105002, 105009, 105016), of which the report has room for two. Every field of the
    // report, the worst lists' order among ties included, is the one-thread report's.
    const size_t samples = 150000, n = samples * 3;
    std::vector<double> a(n), b(n), allowed(n);
    std::vector<uint8_t> unstable(n), regions(samples);
    std::vector<float> records(samples * 2);
    std::mt19937_64 g(17);
    for (size_t i = 0; i < n; ++i) {
        const uint64_t r = g();
        b[i] = std::ldexp(1.0 + static_cast<double>(r % 1000) / 1000, -static_cast<int>(r % 40));
        const uint32_t ulps = (r >> 20) % 7 == 0 ? static_cast<uint32_t>((r >> 24) % 50) : 0;
        a[i] = floatUlpsFrom(b[i], static_cast<int32_t>(ulps));
        allowed[i] = ulps == 0 && (r >> 30) % 5 == 0 ? 0.0 : 1e-3 * b[i];  // 0: must be equal
        unstable[i] = (r >> 50) % 13 == 0;
    }
    for (size_t s : {104995u, 105002u, 105009u, 105016u}) {
        b[s * 3 + 1] = 1, a[s * 3 + 1] = floatUlpsFrom(1, 60), unstable[s * 3 + 1] = 0;
        allowed[s * 3 + 1] = 1;
    }
    a[120000 * 3 + 2] = std::nan("");
    b[140000 * 3] = 1, a[140000 * 3] = 4, allowed[140000 * 3] = 1e-3, unstable[140000 * 3] = 0;
    for (size_t s = 0; s < samples; ++s) {
        regions[s] = static_cast<uint8_t>(s % 9);
        records[s * 2] = static_cast<float>(s), records[s * 2 + 1] = -static_cast<float>(s);
    }
    auto report = [&](unsigned threads) {
        PairAccumulator acc(Backend::Vulkan, Backend::Reference, "");
        const size_t cut = 60000;
        acc.add(0, cut * 3, a.data(), b.data(), allowed.data(), unstable.data(), records.data(), 2,
                regions.data(), threads);
        acc.add(cut, n - cut * 3, a.data() + cut * 3, b.data() + cut * 3, allowed.data() + cut * 3,
                unstable.data() + cut * 3, records.data() + cut * 2, 2, regions.data() + cut,
                threads);
        return acc.finish();
    };
    const PairReport one = report(1);
    EXPECT_EQ(one.over_tolerance, 1u);
    EXPECT_EQ(one.nonfinite_mismatch, 1u);
    EXPECT_EQ(one.max_rel, 3.0);
    // The failures, then the largest distances after 140000 (listed there already).
    const std::vector<size_t> want = {120000, 140000, 104995, 105002};
    ASSERT_EQ(one.worst.size(), want.size());
    for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(one.worst[i].sample, want[i]);
    EXPECT_EQ(one.worst[3].inputs, (std::vector<float>{105002.0f, -105002.0f}));
    for (unsigned threads : {2u, 3u, 7u})
        expectSameReport(report(threads), one, std::to_string(threads) + " threads");
}

TEST(Stream, AChunkedCheckReportsWhatOnePassReports) {
    auto prog = loadProgram({});
    std::string err;
    UnitCode code;
    ASSERT_TRUE(prepareUnits(unitsOf(*prog, true), true, "", &code, &err)) << err;
    CheckOptions whole;
    whole.count = 5000;
    whole.chunk = 1 << 20;
    CheckOptions pieces = whole;
    pieces.chunk = 777;  // not a divisor of 5000, nor a multiple of 3
    CheckOptions one_kept = pieces;
    one_kept.kept_samples = 4000;  // below the count: one chunk's records kept, not every one
    auto w = Checker::create(whole, &err);
    ASSERT_TRUE(w) << err;
    auto p = Checker::create(pieces, &err);
    ASSERT_TRUE(p) << err;
    auto q = Checker::create(one_kept, &err);
    ASSERT_TRUE(q) << err;
    // One model from + - * / sqrt, one with transcendentals (unstable branches, both
    // tolerances), then two materials, which have the same parameters (none): the second takes
    // the first's records.
    for (const char* name : {"standard", "cook_torrance_beckmann", "gold", "silver"}) {
        size_t i = 0;
        while (i < code.f32.size() && code.f32[i].name != name) ++i;
        ASSERT_LT(i, code.f32.size()) << name;
        ModelCheck a, b, c;
        ASSERT_TRUE(w->check(code, i, &a, &err)) << err;
        ASSERT_TRUE(p->check(code, i, &b, &err)) << err;
        ASSERT_TRUE(q->check(code, i, &c, &err)) << err;
        ASSERT_EQ(a.pairs.size(), 3u) << name;
        ASSERT_EQ(b.pairs.size(), a.pairs.size()) << name;
        ASSERT_EQ(c.pairs.size(), a.pairs.size()) << name;
        for (size_t k = 0; k < a.pairs.size(); ++k) {
            EXPECT_EQ(a.pairs[k].a, b.pairs[k].a);
            EXPECT_EQ(a.pairs[k].b, b.pairs[k].b);
            expectSameReport(a.pairs[k], b.pairs[k], std::string(name) + " " + a.pairs[k].key());
            expectSameReport(a.pairs[k], c.pairs[k],
                             std::string(name) + " " + a.pairs[k].key() + ", one chunk kept");
        }
    }
}

TEST(Stream, BackendNamesAndPairsComeFromOnePlace) {
    Backend b;
    for (const BackendInfo& i : kBackends) {
        ASSERT_TRUE(parseBackend(i.name, &b));
        EXPECT_EQ(b, i.id);
        EXPECT_STREQ(backendName(i.id), i.name);
    }
    EXPECT_FALSE(parseBackend("metal", &b));
    EXPECT_EQ(backendNameList(), "vulkan, cpu or reference");
    // Both float backends against each other, then each against the reference.
    std::vector<CheckPair> all = checkPairs({Backend::Vulkan, Backend::Cpu, Backend::Reference});
    ASSERT_EQ(all.size(), 3u);
    EXPECT_TRUE(all[0].a == Backend::Vulkan && all[0].b == Backend::Cpu);
    EXPECT_TRUE(all[1].a == Backend::Vulkan && all[1].b == Backend::Reference);
    EXPECT_TRUE(all[2].a == Backend::Cpu && all[2].b == Backend::Reference);
    std::vector<CheckPair> cpu = checkPairs({Backend::Cpu, Backend::Reference});
    ASSERT_EQ(cpu.size(), 1u);
    EXPECT_TRUE(cpu[0].a == Backend::Cpu && cpu[0].b == Backend::Reference);
}

}  // namespace
}  // namespace facet::rt
