// Two comparisons' reports, field by field: for tests that expect one report from two ways of
// making it (a split over threads or chunks, a pair's figures taken from an equal pair's).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "../support/test_util.h"
#include "facet/runtime/check.h"

namespace facet::rt {

// A worst value may be NaN (a NaN against a number), the same on both sides: compared by bits.
using test::bitsOf;

/// The float `ulps` steps from float(x) in its bits (up for positive ulps on a positive x), as a
/// double: a float backend's value some roundings away from a reference.
inline double floatUlpsFrom(double x, int32_t ulps) {
    const float f = static_cast<float>(x);
    int32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    bits += ulps;
    float r;
    std::memcpy(&r, &bits, sizeof r);
    return static_cast<double>(r);
}

inline void expectSameReport(const PairReport& x, const PairReport& y, const std::string& what) {
    EXPECT_EQ(x.key(), y.key()) << what;
    EXPECT_EQ(x.tolerance, y.tolerance) << what;
    EXPECT_EQ(x.values, y.values) << what;
    EXPECT_EQ(x.nonfinite_mismatch, y.nonfinite_mismatch) << what;
    EXPECT_EQ(x.over_tolerance, y.over_tolerance) << what;
    EXPECT_EQ(x.unstable, y.unstable) << what;
    EXPECT_EQ(x.max_ulp, y.max_ulp) << what;
    EXPECT_EQ(x.p99_ulp, y.p99_ulp) << what;
    EXPECT_EQ(x.p99_exact, y.p99_exact) << what;
    EXPECT_EQ(x.max_rel, y.max_rel) << what;
    EXPECT_EQ(x.bounded, y.bounded) << what;
    EXPECT_EQ(x.max_over_bound, y.max_over_bound) << what;
    ASSERT_EQ(x.worst.size(), y.worst.size()) << what;
    for (size_t i = 0; i < x.worst.size(); ++i) {
        const PairReport::Worst &a = x.worst[i], &b = y.worst[i];
        const std::string at = what + " worst " + std::to_string(i);
        EXPECT_EQ(a.sample, b.sample) << at;
        EXPECT_EQ(a.channel, b.channel) << at;
        EXPECT_EQ(bitsOf(a.a), bitsOf(b.a)) << at;
        EXPECT_EQ(bitsOf(a.b), bitsOf(b.b)) << at;
        EXPECT_EQ(bitsOf(a.allowed), bitsOf(b.allowed)) << at;
        EXPECT_EQ(a.ulp, b.ulp) << at;
        EXPECT_EQ(a.inputs, b.inputs) << at;
        EXPECT_EQ(a.region, b.region) << at;
    }
}

/// Every pair of two checks of one function.
inline void expectSamePairs(const ModelCheck& x, const ModelCheck& y) {
    ASSERT_EQ(x.pairs.size(), y.pairs.size()) << x.name;
    for (size_t p = 0; p < x.pairs.size(); ++p)
        expectSameReport(x.pairs[p], y.pairs[p], x.name + " " + x.pairs[p].key());
}

}  // namespace facet::rt
