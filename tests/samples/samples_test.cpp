// generateSamples: determinism, counts, unit vectors, hemispheres, edge regions, parameters,
// stratification. Properties only: no pinned hashes of the output.
#include "facet/runtime/samples.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>

namespace facet::rt {
namespace {

ParamSpec param(const char* name, Type type, bool ranged, double lo, double hi, double d0,
                double d1 = 0, double d2 = 0) {
    ParamSpec p;
    p.name = name;
    p.type = type;
    p.has_range = ranged;
    p.lo = lo, p.hi = hi;
    p.default_value[0] = d0, p.default_value[1] = d1, p.default_value[2] = d2;
    return p;
}

// Offsets in the record: 12 alpha, 13 exponent, 14-16 albedo, 17 metal, 18 k, 19 z0.
std::vector<ParamSpec> testParams() {
    return {param("alpha", Type::Float, true, 0, 1, 0.5),
            param("exponent", Type::Float, true, 1, 10000, 100),
            param("albedo", Type::Rgb, true, 0, 1, 0.8, 0.5, 0.2),
            param("metal", Type::Bool, false, 0, 0, 0),
            param("k", Type::Float, false, 0, 0, 4),
            param("z0", Type::Float, false, 0, 0, 0)};
}
constexpr int kN = 0, kL = 3, kV = 6, kT = 9;

double dot(const float* a, const float* b) {
    return double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2];
}
bool same3(const float* a, const float* b, float sign = 1) {
    for (int k = 0; k < 3; ++k) {
        const float x = sign * b[k];
        if (std::memcmp(&a[k], &x, sizeof x) != 0) return false;
    }
    return true;
}
Region regionOf(const SampleSet& s, size_t i) {
    return static_cast<Region>(s.region[i]);
}

// Every property holds for both versions of the stream (samples.h); the tests run once per
// version.
class Samples : public ::testing::TestWithParam<SampleStream> {
  protected:
    SampleSet generate(const std::vector<ParamSpec>& params, size_t count, uint64_t seed) const {
        return generateSamples(params, count, seed, GetParam());
    }
    const SampleSet& big() const {
        static const SampleSet v1 = generateSamples(testParams(), 10000, 42, SampleStream::V1);
        static const SampleSet v2 = generateSamples(testParams(), 10000, 42, SampleStream::V2);
        return GetParam() == SampleStream::V1 ? v1 : v2;
    }
};

TEST_P(Samples, DeterministicForTheSameSeed) {
    const SampleSet a = generate(testParams(), 3000, 7);
    const SampleSet b = generate(testParams(), 3000, 7);
    ASSERT_EQ(a.data.size(), b.data.size());
    EXPECT_EQ(0, std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)));
    EXPECT_EQ(a.region, b.region);
    EXPECT_EQ(a.columns, b.columns);
    const SampleSet c = generate(testParams(), 3000, 8);
    EXPECT_NE(0, std::memcmp(a.data.data(), c.data.data(), a.data.size() * sizeof(float)));
}

TEST_P(Samples, ExactCountsAndColumns) {
    for (size_t n : {0, 1, 2, 6, 7, 99, 100, 101, 1001, 12345}) {
        const SampleSet s = generate(testParams(), n, 1);
        EXPECT_EQ(s.count(), n);
        EXPECT_EQ(s.data.size(), n * 20);
        EXPECT_EQ(s.region.size(), n);
        size_t edges = 0;
        for (uint8_t r : s.region) edges += r != uint8_t(Region::Stratified);
        EXPECT_EQ(edges, n * 15 / 100) << n;
    }
    const SampleSet s = generate(testParams(), 1, 1);
    EXPECT_EQ(s.stride, 20u);
    const std::vector<std::string> expected = {
        "n.x",      "n.y",      "n.z",      "l.x",   "l.y", "l.z",   "v.x",
        "v.y",      "v.z",      "t.x",      "t.y",   "t.z", "alpha", "exponent",
        "albedo.r", "albedo.g", "albedo.b", "metal", "k",   "z0"};
    EXPECT_EQ(s.columns, expected);
    EXPECT_EQ(s.record(0), s.data.data());
}

TEST_P(Samples, NoParametersNoParameterRegions) {
    const SampleSet s = generate({}, 2000, 3);
    EXPECT_EQ(s.stride, 12u);
    EXPECT_EQ(s.count(), 2000u);
    for (uint8_t r : s.region) {
        EXPECT_NE(r, uint8_t(Region::ParamLow));
        EXPECT_NE(r, uint8_t(Region::ParamHigh));
    }
}

TEST_P(Samples, EveryDirectionIsUnitToFloatRounding) {
    // v1: rounding each component of a unit vector to float moves its length by at most u =
    // 2^-24. v2 normalizes in float, x r with r = 1 / sqrt(x . x): the dot product is within
    // 3u (relative; three terms), its square root halves that and adds u, the reciprocal adds u,
    // each product x_i r adds u to its component: |length - 1| <= 4.5 u to first order.
    const SampleSet& s = big();
    const double u = std::ldexp(1.0, -24);
    const double tolerance = (GetParam() == SampleStream::V1 ? 1.0 : 4.5) * u + 1e-12;
    for (size_t i = 0; i < s.count(); ++i) {
        for (int d : {kN, kL, kV, kT}) {
            const float* v = s.record(i) + d;
            ASSERT_NEAR(std::sqrt(dot(v, v)), 1.0, tolerance)
                << "sample " << i << " vector " << d / 3 << " " << regionName(regionOf(s, i));
        }
    }
}

TEST_P(Samples, TangentPerpendicularToNormal) {
    const SampleSet& s = big();
    for (size_t i = 0; i < s.count(); ++i) {
        const float* r = s.record(i);
        ASSERT_LE(std::fabs(dot(r + kN, r + kT)), std::ldexp(1.0, -22)) << i;
    }
}

TEST_P(Samples, StratifiedDirectionsAreAboveTheHorizon) {
    const SampleSet& s = big();
    size_t stratified = 0, off_z = 0;
    std::set<std::vector<float>> normals;
    for (size_t i = 0; i < s.count(); ++i) {
        if (regionOf(s, i) != Region::Stratified) continue;
        ++stratified;
        const float* r = s.record(i);
        EXPECT_GT(dot(r + kN, r + kL), 0) << i;
        EXPECT_GT(dot(r + kN, r + kV), 0) << i;
        off_z += std::fabs(r[kN + 2]) < 0.9f;
        normals.insert({r[0], r[1], r[2]});
    }
    EXPECT_EQ(stratified, 8500u);
    EXPECT_GT(off_z, stratified / 2);         // N is not always +z
    EXPECT_GT(normals.size(), 7000u);         // a frame per sample
    EXPECT_GE(normals.count({0, 0, 1}), 1u);  // and some axis-aligned frames
}

void expectUniform(const std::vector<double>& values, double lo, double hi, const char* what) {
    constexpr int kBins = 10;
    int bins[kBins] = {};
    for (double x : values) {
        ASSERT_GE(x, lo) << what;
        ASSERT_LE(x, hi) << what;
        bins[std::min(kBins - 1, int((x - lo) / (hi - lo) * kBins))]++;
    }
    const double mean = double(values.size()) / kBins;
    for (int b = 0; b < kBins; ++b) {
        EXPECT_NEAR(bins[b], mean, 0.2 * mean) << what << " bin " << b;
    }
}

TEST_P(Samples, StratifiedCosinesAzimuthsAndParametersAreUniform) {
    const SampleSet& s = big();
    std::vector<double> nol, nov, azimuth, alpha, red, k, z0;
    for (size_t i = 0; i < s.count(); ++i) {
        if (regionOf(s, i) != Region::Stratified) continue;
        const float* r = s.record(i);
        nol.push_back(dot(r + kN, r + kL));
        nov.push_back(dot(r + kN, r + kV));
        // Azimuth of L around N, measured from T.
        const float* n = r + kN;
        const float* t = r + kT;
        const float b[3] = {n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2],
                            n[0] * t[1] - n[1] * t[0]};
        azimuth.push_back(std::atan2(dot(b, r + kL), dot(t, r + kL)));
        alpha.push_back(r[12]);
        red.push_back(r[14]);
        k.push_back(r[18]);
        z0.push_back(r[19]);
    }
    // Jointly too: each pair of dimensions fills a 5 x 5 grid evenly (8500 samples, 340 a cell;
    // a Latin hypercube pairs its strata at random, about 18 either way; a lattice whose two
    // dimensions shared an increment would lie on a few lines and leave most cells empty).
    const std::pair<const std::vector<double>*, const std::vector<double>*> pairs[] = {
        {&nol, &nov}, {&nov, &alpha}, {&alpha, &red}, {&red, &k}};
    const double ranges[][2] = {{0, 1}, {0, 1}, {0, 1}, {0, 1}, {2, 6}};
    for (int q = 0; q < 4; ++q) {
        const std::vector<double>& x = *pairs[q].first;
        const std::vector<double>& y = *pairs[q].second;
        int cells[5][5] = {};
        auto bin = [](double v, const double* range) {
            return std::min(4, std::max(0, int((v - range[0]) / (range[1] - range[0]) * 5)));
        };
        for (size_t i = 0; i < x.size(); ++i)
            cells[bin(x[i], ranges[q])][bin(y[i], ranges[q + 1])]++;
        const double mean = double(x.size()) / 25;
        for (int a = 0; a < 5; ++a)
            for (int b = 0; b < 5; ++b)
                EXPECT_NEAR(cells[a][b], mean, 0.25 * mean) << "pair " << q << " cell " << a << b;
    }
    expectUniform(nol, 0, 1, "NoL");
    expectUniform(nov, 0, 1, "NoV");
    expectUniform(azimuth, -M_PI, M_PI, "azimuth of L");
    expectUniform(alpha, 0, 1, "alpha");
    expectUniform(red, 0, 1, "albedo.r");
    expectUniform(k, 2, 6, "k (default 4, no range)");
    expectUniform(z0, 0, 1, "z0 (default 0, no range)");
}

TEST_P(Samples, LogUniformExponentCoversTheDecadesEvenly) {
    const SampleSet& s = big();
    int decades[4] = {};
    int total = 0;
    for (size_t i = 0; i < s.count(); ++i) {
        if (regionOf(s, i) != Region::Stratified) continue;
        const float e = s.record(i)[13];
        ASSERT_GE(e, 1.0f);
        ASSERT_LE(e, 10000.0f);
        decades[std::min(3, int(std::log10(double(e))))]++;
        ++total;
    }
    for (int d = 0; d < 4; ++d) {
        EXPECT_GE(decades[d], 0.20 * total) << "decade " << d;
        EXPECT_LE(decades[d], 0.30 * total) << "decade " << d;
    }
}

TEST_P(Samples, BoolsAlternate) {
    const SampleSet& s = big();
    int ones = 0, total = 0;
    for (size_t i = 0; i < s.count(); ++i) {
        const float m = s.record(i)[17];
        ASSERT_TRUE(m == 0.0f || m == 1.0f);
        if (regionOf(s, i) != Region::Stratified) continue;
        ones += m == 1.0f;
        ++total;
    }
    EXPECT_NEAR(ones, total / 2, 1);
}

TEST_P(Samples, EveryEdgeRegionIsPresent) {
    const SampleSet& s = big();
    int counts[kRegionCount] = {};
    for (uint8_t r : s.region) counts[r]++;
    for (int r = 0; r < kRegionCount; ++r) {
        if (Region(r) == Region::User) {
            EXPECT_EQ(counts[r], 0);
        } else {
            EXPECT_GE(counts[r], 60) << regionName(Region(r));
        }
    }
    // A short prefix already has most kinds of edge sample.
    const SampleSet small = generate(testParams(), 100, 42);
    std::set<uint8_t> kinds(small.region.begin(), small.region.end());
    EXPECT_GE(kinds.size(), 9u);
}

TEST_P(Samples, GrazingCosinesArePresentExactly) {
    const SampleSet& s = big();
    const double values[] = {0, 1e-7, 1e-4, 1e-2, -1e-7, -1e-4};
    for (Region region : {Region::GrazingL, Region::GrazingV, Region::GrazingBoth}) {
        for (double c : values) {
            // Within one float ulp of c (exactly 0 for 0).
            const double tolerance = std::ldexp(std::fabs(c), -23);
            int exact = 0;
            for (size_t i = 0; i < s.count(); ++i) {
                if (regionOf(s, i) != region) continue;
                const float* r = s.record(i);
                const double nol = dot(r + kN, r + kL), nov = dot(r + kN, r + kV);
                const bool l_hit = std::fabs(nol - c) <= tolerance;
                const bool v_hit = std::fabs(nov - c) <= tolerance;
                if (region == Region::GrazingL) exact += l_hit && nov > 0;
                if (region == Region::GrazingV) exact += v_hit && nol > 0;
                if (region == Region::GrazingBoth) exact += l_hit && v_hit;
            }
            EXPECT_GE(exact, 3) << regionName(region) << " " << c;
        }
    }
}

TEST_P(Samples, MirrorSamplesHaveLEqualToV) {
    const SampleSet& s = big();
    int n = 0, at_normal = 0, grazing = 0;
    for (size_t i = 0; i < s.count(); ++i) {
        if (regionOf(s, i) != Region::MirrorLV) continue;
        const float* r = s.record(i);
        ++n;
        EXPECT_TRUE(same3(r + kL, r + kV)) << i;
        at_normal += same3(r + kL, r + kN);
        grazing += dot(r + kN, r + kL) == 0;
    }
    EXPECT_GT(n, 0);
    EXPECT_GE(at_normal, 5);
    EXPECT_GE(grazing, 5);
}

TEST_P(Samples, OppositeSamples) {
    const SampleSet& s = big();
    int exact = 0, perturbed = 0, both_up = 0, other = 0;
    for (size_t i = 0; i < s.count(); ++i) {
        if (regionOf(s, i) != Region::Opposite) continue;
        const float* r = s.record(i);
        const float sum[3] = {r[kL] + r[kV], r[kL + 1] + r[kV + 1], r[kL + 2] + r[kV + 2]};
        const double gap = std::sqrt(dot(sum, sum));
        const double nol = dot(r + kN, r + kL), nov = dot(r + kN, r + kV);
        if (same3(r + kL, r + kV, -1)) {
            ++exact;
        } else if (std::fabs(nol - 1e-4) < 1e-6 && std::fabs(nov - 1e-4) < 1e-6) {
            ++both_up;
            EXPECT_NEAR(std::fabs(dot(sum, r + kN)), gap, 1e-9) << i;  // L + V along N
        } else if (gap > 0.9e-4 && gap < 1.1e-4) {
            ++perturbed;
        } else {
            ++other;
        }
    }
    EXPECT_GE(exact, 10);
    EXPECT_GE(perturbed, 5);
    EXPECT_GE(both_up, 5);
    EXPECT_EQ(other, 0);
}

TEST_P(Samples, TangentParallelSamplesLieInThePlaneOfNAndT) {
    const SampleSet& s = big();
    for (Region region : {Region::TangentParallelL, Region::TangentParallelV}) {
        const int d = region == Region::TangentParallelL ? kL : kV;
        int equal = 0, negated = 0, inside = 0;
        for (size_t i = 0; i < s.count(); ++i) {
            if (regionOf(s, i) != region) continue;
            const float* r = s.record(i);
            const float* n = r + kN;
            const float* t = r + kT;
            const float b[3] = {n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2],
                                n[0] * t[1] - n[1] * t[0]};
            EXPECT_LE(std::fabs(dot(b, r + d)), 1e-6) << i;
            equal += same3(r + d, t);
            negated += same3(r + d, t, -1);
            inside += std::fabs(dot(t, r + d)) < 0.999;
            const int other = d == kL ? kV : kL;
            EXPECT_GT(dot(n, r + other), 0) << i;
        }
        EXPECT_GE(equal, 5) << regionName(region);
        EXPECT_GE(negated, 5) << regionName(region);
        EXPECT_GE(inside, 5) << regionName(region);
    }
}

TEST_P(Samples, ParameterEndpointsArePresentExactly) {
    const SampleSet& s = big();
    const float low[8] = {0, 1, 0, 0, 0, 0, 2, 0};
    const float high[8] = {1, 10000, 1, 1, 1, 1, 6, 1};
    bool all_low = false, all_high = false;
    int each_low[8] = {}, each_high[8] = {};
    for (size_t i = 0; i < s.count(); ++i) {
        const Region region = regionOf(s, i);
        if (region != Region::ParamLow && region != Region::ParamHigh) continue;
        const float* p = s.record(i) + 12;
        const float* want = region == Region::ParamLow ? low : high;
        int matches = 0;
        for (int k = 0; k < 8; ++k) {
            const bool hit = p[k] == want[k];
            matches += hit;
            (region == Region::ParamLow ? each_low : each_high)[k] += hit;
        }
        EXPECT_GE(matches, 1) << i;
        if (matches == 8) (region == Region::ParamLow ? all_low : all_high) = true;
        const float* r = s.record(i);
        EXPECT_GT(dot(r + kN, r + kL), 0) << i;
        EXPECT_GT(dot(r + kN, r + kV), 0) << i;
    }
    EXPECT_TRUE(all_low);
    EXPECT_TRUE(all_high);
    for (int k = 0; k < 8; ++k) {
        EXPECT_GE(each_low[k], 5) << k;
        EXPECT_GE(each_high[k], 5) << k;
    }
}

TEST_P(Samples, ParametersStayInTheirRanges) {
    const SampleSet& s = big();
    for (size_t i = 0; i < s.count(); ++i) {
        const float* p = s.record(i) + 12;
        EXPECT_TRUE(p[0] >= 0 && p[0] <= 1) << i;
        EXPECT_TRUE(p[1] >= 1 && p[1] <= 10000) << i;
        for (int c = 2; c < 5; ++c) EXPECT_TRUE(p[c] >= 0 && p[c] <= 1) << i;
        EXPECT_TRUE(p[6] >= 2 && p[6] <= 6) << i;
        EXPECT_TRUE(p[7] >= 0 && p[7] <= 1) << i;
    }
}

TEST_P(Samples, RegionNames) {
    EXPECT_STREQ(regionName(Region::Stratified), "stratified");
    EXPECT_STREQ(regionName(Region::GrazingBoth), "grazing_both");
    EXPECT_STREQ(regionName(Region::Opposite), "opposite");
    EXPECT_STREQ(regionName(Region::TangentParallelV), "tangent_parallel_v");
    EXPECT_STREQ(regionName(Region::User), "user");
    EXPECT_STREQ(regionName(Region(200)), "?");
    std::set<std::string> names;
    for (int r = 0; r < kRegionCount; ++r) names.insert(regionName(Region(r)));
    EXPECT_EQ(names.size(), size_t(kRegionCount));
}

INSTANTIATE_TEST_SUITE_P(Streams, Samples, ::testing::Values(SampleStream::V1, SampleStream::V2),
                         [](const ::testing::TestParamInfo<SampleStream>& info) {
                             return std::string(sampleStreamName(info.param));
                         });

}  // namespace
}  // namespace facet::rt
