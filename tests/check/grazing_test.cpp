// Issue 13, "Trust": values in the guard regions (NoL, NoV <= 0.02) through the whole pipeline:
// the standard model and the same model built from the unguarded terms (where their formulas
// are finite), on lavapipe, the CPU float variant and the double reference, from samples in a
// CSV written here, against the formulas of TERMS.md evaluated in long double in this test.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/test_util.h"
#include "facet/runtime/check.h"

namespace facet::rt {
namespace {

// The standard model (templates/terms/models.facet) with its unguarded terms swapped in, as
// tests/lab/stability_test.cpp builds it.
const char* kModels = R"(
model standard_unguarded {
    param base_color: rgb in [0, 1] = (0.8, 0.8, 0.8)
    param metallic: float in [0, 1] = 0
    param roughness: float in [0.045, 1] = 0.5
    let alpha = roughness * roughness
    let f0 = mix(0.04, base_color, metallic)
    brdf = lambert(base_color) * (1 - metallic) + microfacet(ggx_unguarded(alpha), smith_ggx_correlated_unguarded(alpha), schlick_unguarded(f0))
}
)";

using LD = long double;
constexpr LD kPiL = 3.141592653589793238462643383279502884L;

struct Sample {
    float n[3], l[3], v[3];
    float base[3], metallic, roughness;
};

// TERMS.md, from the float inputs exactly as given: lambert(base)(1 - metallic) + F Vis D with
// D = ggx(alpha) = alpha^2 / (pi (NoH^2 (alpha^2 - 1) + 1)^2), Vis of the height-correlated
// Smith-GGX = 0.5 / (NoL sqrt(NoV^2 (1 - alpha^2) + alpha^2) + NoV sqrt(NoL^2 (1 - alpha^2) +
// alpha^2)), F = schlick(f0) = f0 + (1 - f0)(1 - LoH)^5, f0 = mix(0.04, base, metallic),
// alpha = roughness^2, H = normalize(L + V); 0 when NoL <= 0 or NoV <= 0. In this test's domain
// (roughness >= 0.5, NoL, NoV > 0, L != -V) no guard of the library's terms is active, so the
// guarded and unguarded models both equal this.
LD standardBrdf(const Sample& s, int ch) {
    auto dot = [](const LD* a, const LD* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    LD N[3], L[3], V[3], H[3];
    for (int i = 0; i < 3; ++i) N[i] = s.n[i], L[i] = s.l[i], V[i] = s.v[i], H[i] = L[i] + V[i];
    const LD len = std::sqrt(dot(H, H));
    for (LD& h : H) h /= len;
    // L·H = |L + V| / 2 for unit L, V: the form the accuracy pass writes (docs/ACCURACY.md,
    // rule half_angle); as given, L·H of float vectors cancels near L = −V.
    const LD nol = dot(N, L), nov = dot(N, V), noh = dot(N, H), loh = len / 2;
    if (!(nol > 0) || !(nov > 0)) return 0;
    const LD alpha = LD(s.roughness) * s.roughness, a2 = alpha * alpha, m = s.metallic;
    const LD f0 = 0.04L * (1 - m) + s.base[ch] * m;
    const LD d = noh * noh * (a2 - 1) + 1;
    const LD D = a2 / (kPiL * d * d);
    const LD vis = 0.5L / (nol * std::sqrt(nov * nov * (1 - a2) + a2) +
                           nov * std::sqrt(nol * nol * (1 - a2) + a2));
    const LD F = f0 + (1 - f0) * std::pow(1 - loh, 5);
    return s.base[ch] / kPiL * (1 - m) + F * vis * D;
}

std::vector<Sample> grazingSamples() {
    std::vector<Sample> out;
    const double cosines[] = {0.02, 0.01, 1e-3, 1e-4, 1e-6};
    const double azimuths[] = {0, 1.5707963267948966, 2.5, 3.141592653589793};
    for (double ml : cosines)
        for (double mv : cosines)
            for (double phi : azimuths) {
                if (phi == 0 && ml == mv) continue;  // L = V: a float LoH may exceed 1
                for (float metallic : {0.0f, 1.0f})
                    for (float rough : {0.5f, 0.8f, 1.0f}) {
                        Sample s{};
                        s.n[2] = 1;
                        const double sl = std::sqrt(1 - ml * ml), sv = std::sqrt(1 - mv * mv);
                        s.l[0] = static_cast<float>(sl), s.l[2] = static_cast<float>(ml);
                        s.v[0] = static_cast<float>(sv * std::cos(phi));
                        s.v[1] = static_cast<float>(sv * std::sin(phi));
                        s.v[2] = static_cast<float>(mv);
                        s.base[0] = 0.8f, s.base[1] = 0.5f, s.base[2] = 0.1f;
                        s.metallic = metallic;
                        s.roughness = rough;
                        out.push_back(s);
                    }
            }
    // On and below the horizon: 0 by the horizon rule.
    for (float ml : {0.0f, -1e-6f, -0.02f}) {
        Sample s{};
        s.n[2] = 1;
        s.l[0] = std::sqrt(1 - ml * ml), s.l[2] = ml;
        s.v[0] = -0.6f, s.v[2] = 0.8f;
        s.base[0] = s.base[1] = s.base[2] = 0.8f;
        s.roughness = 0.5f;
        out.push_back(s);
        std::swap(out.back().l, out.back().v);
        out.push_back(s);
    }
    return out;
}

std::string csvOf(const std::vector<Sample>& ss) {
    std::string csv =
        "n.x,n.y,n.z,l.x,l.y,l.z,v.x,v.y,v.z,base_color.r,base_color.g,base_color.b,metallic,"
        "roughness\n";
    char cell[40];
    for (const Sample& s : ss) {
        const float* f[] = {s.n, s.l, s.v, s.base};
        for (const float* v : f)
            for (int i = 0; i < 3; ++i)
                std::snprintf(cell, sizeof cell, "%.9g,", v[i]), csv += cell;
        std::snprintf(cell, sizeof cell, "%.9g,%.9g\n", s.metallic, s.roughness);
        csv += cell;
    }
    return csv;
}

// Tolerances. Reference (double, ~60 operations): 1e-12 relative. Float (lavapipe and the CPU):
// each of the ~60 roundings is at most 2^-24 relative; the one cancellation is D's
// d = 1 - NoH^2 (1 - alpha^2), whose absolute error of a few 2^-24 is divided by d >= alpha^2
// >= 0.0625 (roughness >= 0.5), so D is within ~1e-5; Vis, F and the diffuse term within
// ~100 * 2^-24 = 6e-6: 3e-5 relative in all.
void expectMatchesTheFormula(const UnitCode& code, size_t idx, Checker& checker) {
    const std::vector<Sample> ss = grazingSamples();
    SampleSet set;
    std::string err;
    const Function& fn = code.f32[idx];
    ASSERT_TRUE(parseSamplesCsv("grazing.csv", csvOf(ss), paramSpecs(fn), false, &set, &err))
        << err;
    ASSERT_EQ(set.count(), ss.size());
    for (const char* backend : {"vulkan", "cpu", "reference"}) {
        std::vector<double> out;
        ASSERT_TRUE(checker.eval(code, idx, set, backend, &out, &err)) << err;
        const double rel = std::string(backend) == "reference" ? 1e-12 : 3e-5;
        size_t bad = 0, lit = 0;
        for (size_t i = 0; i < ss.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double want = static_cast<double>(standardBrdf(ss[i], c));
                const double got = out[i * 3 + c];
                lit += want != 0;
                if (!(std::fabs(got - want) <= rel * std::fabs(want)) && ++bad <= 6)
                    ADD_FAILURE() << fn.name << " on " << backend << ", sample " << i << " (NoL "
                                  << ss[i].l[2] << ", NoV " << ss[i].v[2] << ", "
                                  << "roughness " << ss[i].roughness << ", metallic "
                                  << ss[i].metallic << ") channel " << c << ": " << got
                                  << ", formula " << want;
            }
        EXPECT_EQ(bad, 0u) << fn.name << " on " << backend;
        EXPECT_GE(lit,
                  (5 * 5 * 4 - 5) * 2 * 3 * 3u);  // every grazing sample lit, the horizon ones 0
    }
}

TEST(GuardRegions, StandardModelAtGrazingAnglesMatchesItsFormula) {
    auto prog = loadProgram({});
    UnitCode code;
    std::string err;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, true)[0], true, "", &code, &err)) << err;
    auto checker = Checker::create(CheckOptions{}, &err);
    ASSERT_TRUE(checker) << err;
    size_t idx = code.f32.size();
    for (size_t i = 0; i < code.f32.size(); ++i)
        if (code.f32[i].name == "standard") idx = i;
    ASSERT_LT(idx, code.f32.size());
    expectMatchesTheFormula(code, idx, *checker);
}

TEST(GuardRegions, UnguardedStandardModelIsFiniteThereAndMatchesTheSameFormula) {
    const std::string dir = test::makeTempDir("facet_grazing");
    ASSERT_TRUE(test::writeText(dir + "/unguarded.facet", kModels));
    auto prog = loadProgram({dir + "/unguarded.facet"});
    UnitCode code;
    std::string err;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, false)[0], false, "", &code, &err)) << err;
    auto checker = Checker::create(CheckOptions{}, &err);
    ASSERT_TRUE(checker) << err;
    expectMatchesTheFormula(code, 0, *checker);
}

}  // namespace
}  // namespace facet::rt
