// The fast sample generator (threaded, keys and constants computed once) against the generator
// as it was (generate_reference.cpp, kept verbatim as the oracle): the same records and regions,
// bit for bit, for every standard model's parameters, several seeds and counts, and ranges that
// start and end anywhere (the threads split a range at arbitrary indices). Stream v2 has no
// former generator: its ranges are checked against its whole stream, and its bits are frozen
// (SamplesV2.TheStreamIsFrozen, which this file's builds for each instruction set run too).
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
                       generateSamples(all[m], count, seed, SampleStream::V1),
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
                       generateSampleRange(params, count, 3, first, n, SampleStream::V1),
                       "range " + std::to_string(first) + "+" + std::to_string(n));
        }
    }
}

TEST(SamplesFast, SmallCountsAndNoParameters) {
    for (size_t count : {0, 1, 2, 7, 100, 101}) {
        expectSame(reference::referenceSamples({}, count, 5),
                   generateSamples({}, count, 5, SampleStream::V1),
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

TEST(SamplesV2, RangesAnywhereAreTheWholeStream) {
    const auto all = standardParams();
    const std::vector<ParamSpec>& params = all.back();
    const size_t count = 300007;
    const SampleSet whole = generateSamples(params, count, 3, SampleStream::V2);
    for (size_t first : {size_t{0}, size_t{1}, size_t{99}, size_t{123457}, size_t{299000}}) {
        for (size_t n : {size_t{1}, size_t{777}, size_t{40000}}) {
            const size_t m = std::min(n, count - first);
            SampleSet want;
            want.stride = whole.stride, want.columns = whole.columns;
            want.data.assign(whole.data.begin() + first * whole.stride,
                             whole.data.begin() + (first + m) * whole.stride);
            want.region.assign(whole.region.begin() + first, whole.region.begin() + first + m);
            expectSame(want, generateSampleRange(params, count, 3, first, n, SampleStream::V2),
                       "range " + std::to_string(first) + "+" + std::to_string(n));
        }
    }
}

// FNV-1a over the records' bytes and the regions.
uint64_t digest(const SampleSet& s) {
    uint64_t h = 0xcbf29ce484222325ull;
    auto add = [&](const void* p, size_t n) {
        for (size_t i = 0; i < n; ++i)
            h = (h ^ static_cast<const uint8_t*>(p)[i]) * 0x100000001b3ull;
    };
    add(s.data.data(), s.data.size() * sizeof(float));
    add(s.region.data(), s.region.size());
    return h;
}

// A generated stream must never change (reports name it by version, and a report is reproduced
// by generating it again): a change of v2's bits is a new version. These digests were taken
// when v2 was defined; the builds for each instruction set (CMakeLists.txt) must give them too,
// which is how the vector code is checked against itself across the instruction sets.
TEST(SamplesV2, TheStreamIsFrozen) {
    const auto all = standardParams();
    ASSERT_GE(all.size(), 10u);
    struct Case {
        size_t model, count;
        uint64_t seed, digest;
    };
    const Case cases[] = {
        {0, 100003, 1, 12972194751123445117ull},
        {all.size() - 1, 20011, 42, 3247308108790466276ull},
        {all.size() / 2, 7, 0xdeadbeefcafeull, 5223103510128308348ull},
    };
    for (const Case& c : cases)
        EXPECT_EQ(digest(generateSamples(all[c.model], c.count, c.seed, SampleStream::V2)),
                  c.digest)
            << "model " << c.model << " count " << c.count << " seed " << c.seed;
}

}  // namespace
}  // namespace facet::rt
