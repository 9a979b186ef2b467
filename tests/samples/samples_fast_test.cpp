// The fast sample generator (threaded, keys and constants computed once) against the generator
// as it was (generate_reference.cpp, kept verbatim as the oracle): the same records and regions,
// bit for bit, for every standard model's parameters, several seeds and counts, and ranges that
// start and end anywhere (the threads split a range at arbitrary indices).
#include <gtest/gtest.h>

#include <cstring>

#include "facet/driver.h"
#include "facet/layout.h"
#include "facet/lower.h"
#include "facet/runtime/samples.h"

namespace facet::rt {
namespace reference {
SampleSet referenceSamples(const std::vector<ParamSpec>& params, size_t count, uint64_t seed);
SampleSet referenceSampleRange(const std::vector<ParamSpec>& params, size_t count, uint64_t seed,
                               size_t first, size_t n);
double referenceParamLane(const ParamSpec& p, int lane, double u);
}  // namespace reference
namespace {

void expectSame(const SampleSet& want, const SampleSet& got, const std::string& what) {
    ASSERT_EQ(want.stride, got.stride) << what;
    ASSERT_EQ(want.columns, got.columns) << what;
    ASSERT_EQ(want.data.size(), got.data.size()) << what;
    ASSERT_EQ(want.region, got.region) << what;
    for (size_t i = 0; i < want.data.size(); ++i)
        if (std::memcmp(&want.data[i], &got.data[i], sizeof(float)) != 0) {
            FAIL() << what << ": sample " << i / want.stride << " column "
                   << want.columns[i % want.stride] << ": " << got.data[i] << ", reference "
                   << want.data[i];
        }
}

std::vector<std::vector<ParamSpec>> standardParams() {
    auto prog = loadProgram({});
    std::vector<std::vector<ParamSpec>> out;
    for (const Unit& u : unitsOf(*prog, true))
        for (const ModelDecl* m : u.models) out.push_back(lowerModel(*m, Precision::F32).params);
    return out;
}

TEST(SamplesFast, EveryStandardModelsStreamIsTheReferenceBitForBit) {
    const auto all = standardParams();
    ASSERT_GE(all.size(), 10u);
    for (size_t m = 0; m < all.size(); ++m)
        for (uint64_t seed : {1ull, 42ull, 0xdeadbeefcafeull}) {
            const size_t count = m % 3 == 0 ? 100003 : 20011;  // threads split these
            expectSame(reference::referenceSamples(all[m], count, seed),
                       generateSamples(all[m], count, seed),
                       "model " + std::to_string(m) + " seed " + std::to_string(seed));
        }
}

TEST(SamplesFast, RangesAnywhereAreTheReference) {
    const auto all = standardParams();
    const std::vector<ParamSpec>& params = all.back();
    const size_t count = 1000000;
    for (size_t first : {size_t{0}, size_t{1}, size_t{99}, size_t{123457}, size_t{999000}}) {
        for (size_t n : {size_t{1}, size_t{777}, size_t{40000}}) {
            expectSame(reference::referenceSampleRange(params, count, 3, first, n),
                       generateSampleRange(params, count, 3, first, n),
                       "range " + std::to_string(first) + "+" + std::to_string(n));
        }
    }
}

TEST(SamplesFast, SmallCountsAndNoParameters) {
    for (size_t count : {0, 1, 2, 7, 100, 101}) {
        expectSame(reference::referenceSamples({}, count, 5), generateSamples({}, count, 5),
                   "count " + std::to_string(count));
    }
}

TEST(SamplesFast, ParameterLanesAreTheReference) {
    // Log-uniform (lo > 0, hi / lo > 100), uniform, no range (default-based), rgb lanes.
    ParamSpec a;
    a.name = "exponent", a.has_range = true, a.lo = 1, a.hi = 10000;
    ParamSpec b;
    b.name = "k", b.default_value[0] = 4;
    ParamSpec c;
    c.name = "albedo", c.type = Type::Rgb, c.has_range = true, c.lo = 0, c.hi = 1;
    for (const ParamSpec& p : {a, b, c})
        for (int lane = 0; lane < static_cast<int>(p.lanes()); ++lane)
            for (double u : {0.0, 1e-9, 0.25, 0.5, 0.999999, 1.0}) {
                const double want = reference::referenceParamLane(p, lane, u);
                const double got = sampleParamLane(p, lane, u);
                EXPECT_EQ(std::memcmp(&want, &got, sizeof want), 0) << p.name << " " << u;
            }
}

}  // namespace
}  // namespace facet::rt
