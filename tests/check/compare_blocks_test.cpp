// The comparison's blocks of plain values (runtime/src/judge/compare.cpp, plainBlock and
// equalBlock) against the comparison value by value, its definition. Built into
// facet_check_tests (the host's target_clones) and, with compare.cpp, alone for each instruction
// set the clones dispatch to (tests/check/CMakeLists.txt).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "pair_reports.h"

namespace facet::rt {
namespace {

TEST(CompareBlocks, ReportWhatValueByValueReports) {
    // PairAccumulator::addSerial takes a block of 64 values at once where every one is plain
    // (compare.cpp, plainBlock and equalBlock), else value by value (addValue, the definition).
    // A stream of runs of each kind of value, with the exceptions that end a block's plainness
    // sprinkled in: runs of equal values (a 0-ulp pair, allowances 0 and not), runs of values a
    // few ulps apart over 30 decades of |b| (the small list and the relative front), distances
    // up to 4 and past kExactUlps, unstable values, failures, NaN and Inf on one side, NaN
    // allowances, -0 against 0, and rare new largest distances and relative errors. After every
    // chunk (of irregular length), and on 1 and 3 threads, every field of the report is the one
    // value by value gives.
    const size_t samples = 120000, n = samples * 3;
    std::vector<double> a(n), b(n), allowed(n);
    std::vector<uint8_t> unstable(n), regions(samples);
    std::vector<float> records(samples);
    std::mt19937_64 g(29);
    size_t i = 0;
    while (i < n) {
        const uint64_t run = g();
        const size_t len = std::min<size_t>(n - i, 1 + run % 900);
        const int kind = static_cast<int>((run >> 10) % 4);  // equal, apart, unstable, mixed
        for (size_t k = 0; k < len; ++k, ++i) {
            const uint64_t r = g();
            const double mag = std::ldexp(1.0 + static_cast<double>(r % 4096) / 4096,
                                          -static_cast<int>((r >> 12) % 100));
            b[i] = (r >> 19) % 5 == 0 ? -mag : mag;
            const int32_t ulps = static_cast<int32_t>((r >> 22) % 4);
            a[i] = kind == 0 ? b[i] : floatUlpsFrom(b[i], (r >> 24) % 2 ? ulps : -ulps);
            allowed[i] = kind == 0 && (r >> 26) % 2 ? 0.0 : 8e-7 * std::fabs(b[i]);
            unstable[i] = kind == 2 || (kind == 3 && (r >> 28) % 3 == 0);
            // The exceptions, about one in 400 values, by quarter of the stream: distances that
            // grow (a new largest distance each) in the first half; distances past the
            // histogram in the second; relative errors that grow (a new front point each) in
            // the middle half; in the last quarter, after a planted relative error that
            // dominates the rest, distances the histogram must grow to hold, and the failures
            // (before them the worst values are the largest distances, not failures).
            const uint64_t rare = (r >> 32) % 4000;
            const size_t quarter = i * 4 / n;
            const double t = static_cast<double>(i) / static_cast<double>(n);
            const double wide = 1e-3 * std::fabs(b[i]);  // an allowance for what follows
            if (rare == 3) a[i] = -0.0, b[i] = 0.0;
            if (rare == 4 && quarter < 2)
                a[i] = floatUlpsFrom(b[i], 4 + static_cast<int32_t>(i / 300)), allowed[i] = wide;
            if (rare == 5 && quarter >= 2)
                a[i] = floatUlpsFrom(b[i], 70000 + static_cast<int32_t>(i));
            if (rare == 7 && (quarter == 1 || quarter == 2))
                a[i] = floatUlpsFrom(b[i], 8 + static_cast<int32_t>(8 * t)), allowed[i] = wide;
            if (rare == 9) {  // unstable, far apart, near 0: in no relative error or histogram
                b[i] = 1e-20, a[i] = static_cast<double>(1e-6f), allowed[i] = 1, unstable[i] = 1;
            }
            if (quarter < 3) continue;
            if (rare == 10)
                a[i] = floatUlpsFrom(b[i], 2000 + static_cast<int32_t>(i % 5000)),
                allowed[i] = wide;
            if (rare == 0) a[i] = std::nan("");
            if (rare == 1) b[i] = INFINITY, a[i] = (r >> 44) % 2 ? INFINITY : 1.0;
            if (rare == 2) allowed[i] = std::nan("");
            if (rare == 6) allowed[i] = 0.25 * std::fabs(a[i] - b[i]);  // a failure
            if (rare == 8) allowed[i] = 0.0;  // values apart with no allowance: a failure
        }
    }
    // The relative error that dominates the last quarter's: 100000 ulps of 4 (past the exact
    // histogram, which it leaves as it was).
    const size_t big = n / 4 * 3;
    b[big] = 4, a[big] = floatUlpsFrom(4, 100000), allowed[big] = 1, unstable[big] = 0;
    for (size_t s = 0; s < samples; ++s) {
        regions[s] = static_cast<uint8_t>(s % 7);
        records[s] = static_cast<float>(s);
    }
    auto reports = [&](bool blocks, unsigned threads) {
        PairAccumulator acc(Backend::Cpu, Backend::Reference, "");
        acc.useBlocks(blocks);
        struct After {
            PairReport report;
            std::vector<uint64_t> histogram;
        };
        std::vector<After> out;
        std::mt19937_64 cuts(3);
        for (size_t first = 0; first < samples;) {
            const size_t m = std::min<size_t>(samples - first, 1 + cuts() % 6000);
            acc.add(first, m * 3, a.data() + first * 3, b.data() + first * 3,
                    allowed.data() + first * 3, unstable.data() + first * 3, records.data() + first,
                    1, regions.data() + first, threads);
            out.push_back({acc.finish(), acc.ulpHistogram()});
            first += m;
        }
        return out;
    };
    const auto want = reports(false, 1);
    ASSERT_GT(want.size(), 20u);
    // What the stream is meant to hold, so that no kind of value is missing from it.
    const PairReport& all = want.back().report;
    EXPECT_GT(all.nonfinite_mismatch, 0u);
    EXPECT_GT(all.over_tolerance, all.nonfinite_mismatch);
    EXPECT_GT(all.unstable, n / 10);
    EXPECT_GE(all.max_ulp, PairAccumulator::kExactUlps);
    for (unsigned threads : {1u, 3u}) {
        const auto got = reports(true, threads);
        ASSERT_EQ(got.size(), want.size());
        for (size_t c = 0; c < got.size(); ++c) {
            const std::string at =
                "after chunk " + std::to_string(c) + ", " + std::to_string(threads) + " threads";
            expectSameReport(got[c].report, want[c].report, at);
            EXPECT_EQ(got[c].histogram, want[c].histogram) << at;
        }
    }
}

}  // namespace
}  // namespace facet::rt
