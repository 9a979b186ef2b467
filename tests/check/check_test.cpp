// facet check as a library: every standard model agrees on lavapipe, CPU and reference, with
// the validation layer on; and deliberate mistakes in the C++ variant are caught.
#include "facet/runtime/check.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>

#include "../support/test_util.h"
#include "facet/emit.h"
#include "pair_reports.h"

namespace facet::rt {
namespace {

CheckOptions smallRun(size_t count) {
    CheckOptions o;
    o.count = count;
    o.vulkan.validation = true;
    return o;
}

// A checker reuses a chunk of the generated stream for the next model with the same parameter
// types, ranges and defaults. Expected: each model's report as a fresh checker gives it alone
// (same figures, same worst samples with the same input records), and its own column names.
// The library, then a file whose models differ only in a range, a default or the name.
void expectReportsAsAlone(const UnitCode& code, size_t* compared) {
    std::string err;
    CheckOptions o;
    o.count = 3000;
    o.use_vulkan = false;
    o.accuracy.enabled = false;
    auto shared = Checker::create(o, &err);
    ASSERT_TRUE(shared) << err;
    for (size_t i = 0; i < code.f32.size(); ++i) {
        ModelCheck after, alone;
        ASSERT_TRUE(shared->check(code, i, &after, &err)) << err;
        auto fresh = Checker::create(o, &err);
        ASSERT_TRUE(fresh && fresh->check(code, i, &alone, &err)) << err;
        EXPECT_EQ(after.columns, sampleColumns(paramSpecs(code.f32[i]))) << after.name;
        ASSERT_EQ(after.pairs.size(), alone.pairs.size()) << after.name;
        for (size_t p = 0; p < after.pairs.size(); ++p) {
            const PairReport &x = after.pairs[p], &y = alone.pairs[p];
            EXPECT_EQ(x.max_ulp, y.max_ulp) << after.name;
            EXPECT_EQ(x.p99_ulp, y.p99_ulp) << after.name;
            EXPECT_EQ(x.max_rel, y.max_rel) << after.name;
            EXPECT_EQ(x.over_tolerance, y.over_tolerance) << after.name;
            ASSERT_EQ(x.worst.size(), y.worst.size()) << after.name;
            for (size_t w = 0; w < x.worst.size(); ++w) {
                EXPECT_EQ(x.worst[w].sample, y.worst[w].sample) << after.name;
                EXPECT_EQ(x.worst[w].inputs, y.worst[w].inputs) << after.name;
                ++*compared;
            }
        }
    }
}

TEST(Check, AModelReportsAsAloneAfterModelsSharingItsStream) {
    std::string err;
    size_t compared = 0;
    auto prog = loadProgram({});
    UnitCode code;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, true)[0], true, "", &code, &err)) << err;
    expectReportsAsAlone(code, &compared);
    EXPECT_GT(compared, 50u);

    const std::string dir = test::makeTempDir("facet_stream_reuse"), path = dir + "/k.facet";
    std::string text;
    for (const char* m :
         {"a: float in [0.1, 1] = 0.5", "b: float in [0.1, 2] = 0.5", "c: float in [0.1, 1] = 0.5",
          "d: float in [0.2, 1] = 0.5", "e: float = 0.5", "f: float = 0.25", "g: bool = true"})
        text += "model m_" + std::string(1, m[0]) + " {\n    param k" + (m + 1) +
                "\n    brdf = lambert((1, 1, 1)) + " + (m[0] == 'g' ? "(k ? 1 : 2)" : "k") +
                " * phong(20)\n}\n";
    ASSERT_TRUE(test::writeText(path, text));
    auto user = loadProgram({path});
    UnitCode ucode;
    ASSERT_TRUE(prepareUnit(unitsOf(*user, false)[0], false, dir + "/cache", &ucode, &err)) << err;
    compared = 0;
    expectReportsAsAlone(ucode, &compared);
    EXPECT_GT(compared, 20u);
}

TEST(Check, EveryStandardModelAgreesOnEveryBackend) {
    auto prog = loadProgram({});
    std::string err;
    auto checker = Checker::create(smallRun(20000), &err);
    ASSERT_TRUE(checker) << err;
    UnitCode code;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, true)[0], true, "", &code, &err)) << err;
    ASSERT_GE(code.f32.size(), 15u);
    for (size_t i = 0; i < code.f32.size(); ++i) {
        ModelCheck c;
        ASSERT_TRUE(checker->check(code, i, &c, &err)) << err;
        EXPECT_TRUE(c.pass()) << c.name << "\n" << formatWorstSamples(c);
        const PairReport* vk_cpu = c.pair(Backend::Vulkan, Backend::Cpu);
        ASSERT_TRUE(vk_cpu) << c.name;
        if (!c.transcendental) {
            EXPECT_EQ(vk_cpu->max_ulp, 0u) << c.name << ": + - * / sqrt must agree exactly";
        }
        EXPECT_EQ(vk_cpu->nonfinite_mismatch, 0u) << c.name;
        EXPECT_LT(c.spirv_optimized, c.spirv_unoptimized) << c.name;
        // The reference's own code agrees with the error analysis's values on its subset, so
        // the check compared the analysis's values (Checker::crossCheckReference).
        EXPECT_TRUE(c.reference_from_analysis) << c.name;
        // lavapipe's doubles and bounds are the CPU's: cpu-reference took vulkan-reference's
        // figures (CheckOptions::share_equal_pairs).
        if (!c.transcendental) {
            EXPECT_EQ(c.shared_pairs, 1u) << c.name;
        }
    }
    EXPECT_EQ(checker->vulkan()->validationMessageCount(), 0u);
    for (const std::string& m : checker->vulkan()->validationMessages()) ADD_FAILURE() << m;
}

// cpu-reference takes vulkan-reference's figures while the CPU's doubles are lavapipe's; where
// they first differ (here the CPU's values of the third of five chunks are moved by 1e-4
// relative, 100 of them) it takes the figures of the chunks before and is compared from there
// on. Expected, with and without a difference: every pair's report as with every pair compared
// on its own (share_equal_pairs false, the oracle).
TEST(Check, APairTakesTheFiguresOfAnEqualPairUntilItsDoublesDiffer) {
    auto prog = loadProgram({});
    std::string err;
    UnitCode code;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, true)[0], true, "", &code, &err)) << err;
    size_t model = 0;
    while (model < code.f32.size() && usesTranscendentals(code.f32[model])) ++model;
    ASSERT_LT(model, code.f32.size());
    for (bool differ : {false, true}) {
        ModelCheck with[2];
        for (bool share : {true, false}) {
            CheckOptions o = smallRun(5000);
            o.chunk = 1000;
            o.accuracy.enabled = false;
            o.share_equal_pairs = share;
            int cpu_chunk = 0;
            o.test_perturb = [&](const std::string& backend, std::vector<double>* v) {
                if (backend != "cpu" || ++cpu_chunk != 3 || !differ) return;
                for (size_t i = 0; i < 300; i += 3) (*v)[i] *= 1 + 1e-4;
            };
            auto checker = Checker::create(o, &err);
            ASSERT_TRUE(checker) << err;
            ASSERT_TRUE(checker->check(code, model, &with[share], &err)) << err;
        }
        EXPECT_EQ(with[true].shared_pairs, differ ? 0u : 1u) << code.f32[model].name;
        EXPECT_EQ(with[false].shared_pairs, 0u);
        expectSamePairs(with[true], with[false]);
        const PairReport* cpu_ref = with[true].pair(Backend::Cpu, Backend::Reference);
        ASSERT_TRUE(cpu_ref);
        EXPECT_EQ(cpu_ref->values, 15000u);
        EXPECT_EQ(cpu_ref->max_ulp > 500, differ);  // the moved values (~840 ulp) are seen
    }
}

/// The unit of a text file, its CPU code compiled from (possibly different) C++ text.
struct Tampered {
    std::unique_ptr<Program> prog;
    UnitCode code;
};

void prepareFrom(const std::string& text, const std::string& cache, Tampered* t, std::string* err) {
    std::string dir = test::makeTempDir("facet_check");
    std::string path = dir + "/tamper.facet";
    ASSERT_TRUE(test::writeText(path, text));
    t->prog = loadProgram({path});
    ASSERT_TRUE(prepareUnit(unitsOf(*t->prog, false)[0], false, cache, &t->code, err)) << *err;
}

const char* kPlastic =
    "model plastic { param albedo: rgb in [0, 1] = (0.8, 0.1, 0.1)\n param roughness: float in "
    "[0.045, 1] = 0.4\n"
    "  let alpha = roughness * roughness\n"
    "  brdf = lambert(albedo) + microfacet(ggx(alpha), smith_ggx_correlated(alpha), schlick(0.04)) "
    "}\n";

TEST(Check, ConstantOneUlpOffInTheCppVariantIsCaught) {
    std::string err, cache = test::makeTempDir("facet_check");
    Tampered good;
    prepareFrom(kPlastic, cache, &good, &err);
    // Rebuild the CPU code with π one ulp too large (0x40490FDB -> 0x40490FDC) in the float header.
    std::vector<OutputFile> files = emitUnits({good.code.unit}, EmitOptions{{"cpp", "cpp-double"}});
    CpuSources src{good.code.unit.name, abiSymbol(good.code.unit.name), {}};
    size_t replaced = 0;
    for (OutputFile& f : files) {
        if (f.path == "cpp/tamper.h")
            for (size_t p = f.contents.find("3.1415927f"); p != std::string::npos;
                 p = f.contents.find("3.1415927f", p))
                f.contents.replace(p, 10, "3.14159298f"), ++replaced;
        src.files.push_back({f.path, f.contents});
    }
    ASSERT_GT(replaced, 0u);
    CpuCompileInfo info;
    auto lib = compileCpuLibrary(src, cache, &info, &err);
    ASSERT_TRUE(lib) << err;
    good.code.cpu = lib.get();
    CheckOptions o = smallRun(4000);
    auto checker = Checker::create(o, &err);
    ASSERT_TRUE(checker) << err;
    ModelCheck c;
    ASSERT_TRUE(checker->check(good.code, 0, &c, &err)) << err;
    const PairReport* vk_cpu = c.pair(Backend::Vulkan, Backend::Cpu);
    ASSERT_TRUE(vk_cpu);
    EXPECT_FALSE(vk_cpu->pass());
    EXPECT_GT(vk_cpu->over_tolerance, 0u);
    ASSERT_FALSE(vk_cpu->worst.empty());
    std::string text = formatWorstSamples(c);
    EXPECT_NE(text.find("sample " + std::to_string(vk_cpu->worst[0].sample)), std::string::npos)
        << text;
    // One ulp in π is far inside the rounding bound against the reference: only the exact
    // comparison with lavapipe sees it.
    EXPECT_TRUE(c.pair(Backend::Cpu, Backend::Reference)->pass());
}

TEST(Check, SwappedTermInTheCppVariantIsCaught) {
    std::string err, cache = test::makeTempDir("facet_check");
    Tampered good, swapped;
    prepareFrom(kPlastic, cache, &good, &err);
    std::string text = kPlastic;
    text.replace(text.find("schlick(0.04)"), 13, "one()");
    prepareFrom(text, cache, &swapped, &err);
    good.code.cpu = swapped.code.cpu;  // GLSL from the model, C++ from the swapped one
    auto checker = Checker::create(smallRun(4000), &err);
    ASSERT_TRUE(checker) << err;
    ModelCheck c;
    ASSERT_TRUE(checker->check(good.code, 0, &c, &err)) << err;
    EXPECT_FALSE(c.pair(Backend::Vulkan, Backend::Cpu)->pass());
    EXPECT_FALSE(formatWorstSamples(c).empty());
    // The reference's code (the swapped C++ too) disagrees with the analysis of the model's IR:
    // its own values are compared: as close to the CPU's as float rounding leaves them (the
    // same swapped function: p99 8 ulp), far from lavapipe's (Fresnel's 0.04 at normal
    // incidence against one(): p99 above 2^20 ulp, as the CPU's).
    EXPECT_FALSE(c.reference_from_analysis);
    EXPECT_LE(c.pair(Backend::Cpu, Backend::Reference)->p99_ulp, 64u) << formatCheckTable({c});
    EXPECT_GT(c.pair(Backend::Vulkan, Backend::Reference)->p99_ulp, 1u << 20);
}

// Checker::compileShaders compiles a unit's shaders at once; check() takes a function's module
// from there only if its GLSL is the same. Expected: the same SPIR-V sizes and the same
// agreement as a checker that compiles each alone, for library models and for a user's model
// checked after the library's shaders were compiled (index 0 of another unit: its own GLSL).
TEST(Check, ShadersCompiledTogetherAreTheShadersCompiledAlone) {
    auto prog = loadProgram({});
    std::string err, cache = test::makeTempDir("facet_check");
    UnitCode code;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, true)[0], true, "", &code, &err)) << err;
    Tampered user;
    prepareFrom(kPlastic, cache, &user, &err);
    CheckOptions o = smallRun(2000);
    o.accuracy.enabled = false;
    auto together = Checker::create(o, &err), alone = Checker::create(o, &err);
    ASSERT_TRUE(together && alone) << err;
    together->compileShaders(code);
    auto expectSame = [&](const UnitCode& u, size_t i) {
        ModelCheck x, y;
        ASSERT_TRUE(together->check(u, i, &x, &err)) << err;
        ASSERT_TRUE(alone->check(u, i, &y, &err)) << err;
        EXPECT_EQ(x.spirv_unoptimized, y.spirv_unoptimized) << x.name;
        EXPECT_EQ(x.spirv_optimized, y.spirv_optimized) << x.name;
        EXPECT_TRUE(x.pass()) << x.name << "\n" << formatWorstSamples(x);
        expectSamePairs(x, y);
    };
    for (size_t i : {size_t{0}, code.f32.size() / 2, code.f32.size() - 1}) expectSame(code, i);
    expectSame(user.code, 0);
}

// One checker for two studies (facet lab's stability and accuracy stages): after setCount it
// checks what a checker created with those counts checks, pair for pair, accuracy included; a
// checker that kept its first count would report 3000 other samples. (The chunk changes no
// figure by design: Stream.*.)
TEST(Check, ACheckerWithANewCountChecksWhatANewCheckerWould) {
    auto prog = loadProgram({});
    std::string err;
    UnitCode code;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, true)[0], true, "", &code, &err)) << err;
    CheckOptions first = smallRun(3000), second = smallRun(5000);
    first.chunk = 1000;
    second.chunk = 5000;
    auto reused = Checker::create(first, &err), fresh = Checker::create(second, &err);
    ASSERT_TRUE(reused && fresh) << err;
    const size_t i = code.f32.size() / 2;
    ModelCheck before, x, y;
    ASSERT_TRUE(reused->check(code, i, &before, &err)) << err;
    EXPECT_EQ(before.samples, 3000u);
    reused->setCount(5000, 5000);
    ASSERT_TRUE(reused->check(code, i, &x, &err)) << err;
    ASSERT_TRUE(fresh->check(code, i, &y, &err)) << err;
    EXPECT_EQ(x.samples, 5000u);
    expectSamePairs(x, y);
    ASSERT_EQ(x.accuracy.cells.size(), y.accuracy.cells.size());
    for (size_t c = 0; c < x.accuracy.cells.size(); ++c)
        EXPECT_EQ(x.accuracy.cells[c].max_rel, y.accuracy.cells[c].max_rel) << c;
}

TEST(Check, CompiledUserFilesAreCachedByContent) {
    std::string err, cache = test::makeTempDir("facet_check");
    Tampered a, b;
    prepareFrom(kPlastic, cache, &a, &err);
    EXPECT_FALSE(a.code.compile.cache_hit);
    prepareFrom(kPlastic, cache, &b, &err);
    EXPECT_TRUE(b.code.compile.cache_hit);
    EXPECT_EQ(a.code.compile.so_path, b.code.compile.so_path);
}

}  // namespace
}  // namespace facet::rt
