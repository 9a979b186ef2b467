// The Vulkan speed work (issue 8): the runner's reused buffers give the same bits as a fresh
// context, whatever the order and sizes of the runs; the hand-written baseline shader of the
// benchmark (bench/hand/standard.comp) computes what facet computes; the parallel SPIR-V
// target writes the same bytes for every thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "../support/test_util.h"
#include "facet/emit.h"
#include "facet/runtime/check.h"
#include "facet/runtime/spirv.h"

namespace facet::rt {
namespace {

struct Lib {
    std::unique_ptr<Program> prog = loadProgram({});
    UnitCode code;
    Lib() {
        std::string err;
        EXPECT_TRUE(prepareUnit(unitsOf(*prog, true)[0], true, "", &code, &err)) << err;
    }
    size_t index(const std::string& name) const {
        for (size_t i = 0; i < code.f32.size(); ++i)
            if (code.f32[i].name == name) return i;
        ADD_FAILURE() << "no " << name;
        return 0;
    }
};

const Lib& lib() {
    static const Lib l;
    return l;
}

std::unique_ptr<Kernel> kernelOf(VulkanContext& vk, const Function& fn) {
    SpirvModule m;
    std::string err;
    EXPECT_TRUE(compileGlsl(emitGlslCompute(fn), fn.name + ".comp", true, &m, &err)) << err;
    auto k = vk.createKernel(m.words, &err, deviceRecordOf(fn));
    EXPECT_TRUE(k) << err;
    return k;
}

// The float CPU backend's bits are the expected values: the models checked here use only + - * /
// sqrt, which both backends round exactly (the 0-ulp agreement of tests/check/check_test.cpp).
std::vector<float> cpuValues(const Function& fn, const SampleSet& s) {
    std::vector<float> out;
    runCpuF32(*lib().code.cpu->find(fn.name), s, &out);
    return out;
}

size_t bitMismatches(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.size() != b.size()) return std::max(a.size(), b.size());
    size_t bad = 0;
    for (size_t i = 0; i < a.size(); ++i) bad += std::memcmp(&a[i], &b[i], 4) != 0;
    return bad;
}

TEST(VulkanReuse, RunsOfAnyOrderAndSizeMatchTheCpuBitForBit) {
    // One context, kernels of models with different record strides, runs growing and
    // shrinking, several chunks (max_chunk_bytes): every run's output must be the CPU's bits.
    VulkanOptions o;
    o.max_chunk_bytes = 1 << 16;  // 16 chunks of a 1000-sample run at 68 bytes per record
    std::string err;
    auto vk = VulkanContext::create(o, &err);
    ASSERT_TRUE(vk) << err;
    size_t checked = 0;
    for (const char* name : {"standard", "lambert_diffuse", "standard", "heidrich_seidel_aniso"}) {
        const Function* fn = nullptr;
        for (const Function& f : lib().code.f32)
            if (f.name == name) fn = &f;
        if (!fn) continue;
        if (usesTranscendentals(*fn)) continue;
        auto kernel = kernelOf(*vk, *fn);
        ASSERT_TRUE(kernel);
        for (size_t count : {1000u, 5u, 3000u, 64u, 1u}) {
            const SampleSet s = generateSamples(paramSpecs(*fn), count, 7 + count);
            std::vector<float> gpu(count * 3, -1.0f);
            RunStats stats;
            ASSERT_TRUE(
                vk->run(*kernel, s.data.data(), s.stride, gpu.data(), 3, count, &stats, &err))
                << err;
            EXPECT_EQ(bitMismatches(gpu, cpuValues(*fn, s)), 0u) << name << " at " << count;
            ++checked;
        }
    }
    EXPECT_GE(checked, 10u);
}

// bench/hand/standard.comp over its own 64-byte records (N.xyz roughness, L.xyz metallic,
// V.xyz -, base_color.rgb -), run through facet's runner (its push constants start with the
// count), against facet's float CPU values of `standard`. The hand shader is an independent
// transcription of the formulas (it may fuse and reorder), so it agrees within a small
// relative error, not to the bit; the floor keeps values near 0 from dominating.
TEST(HandShader, ComputesWhatFacetComputes) {
    const Function& fn = lib().code.f32[lib().index("standard")];
    const RecordLayout layout = RecordLayout::of(fn);
    const size_t n = 20000;
    const SampleSet s = generateSamples(paramSpecs(fn), n, 3);
    std::vector<float> rec(n * 16, 0.0f);
    const uint32_t base = layout.offset[0], metal = layout.offset[1], rough = layout.offset[2];
    for (size_t i = 0; i < n; ++i) {
        const float* r = s.record(i);
        float* o = &rec[i * 16];
        for (int k = 0; k < 3; ++k) {
            o[k] = r[RecordLayout::kN + k];
            o[4 + k] = r[RecordLayout::kL + k];
            o[8 + k] = r[RecordLayout::kV + k];
            o[12 + k] = r[base + k];
        }
        o[3] = r[rough], o[7] = r[metal];
    }
    SpirvModule m;
    std::string err;
    const std::string src =
        test::readText(std::string(FACET_SOURCE_DIR) + "/bench/hand/standard.comp");
    ASSERT_FALSE(src.empty());
    ASSERT_TRUE(compileGlsl(src, "standard.comp", true, &m, &err)) << err;
    auto vk = VulkanContext::create({}, &err);
    ASSERT_TRUE(vk) << err;
    auto kernel = vk->createKernel(m.words, &err);
    ASSERT_TRUE(kernel) << err;
    std::vector<float> hand(n * 4);
    ASSERT_TRUE(vk->run(*kernel, rec.data(), 16, hand.data(), 4, n, nullptr, &err)) << err;
    const std::vector<float> facet = cpuValues(fn, s);
    double worst = 0;
    size_t nonzero = 0;
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            const double a = hand[i * 4 + c], b = facet[i * 3 + c];
            ASSERT_TRUE(std::isfinite(a)) << "sample " << i;
            // Not where L + V cancels (the opposite region: |L + V| down to 2e-4): the half
            // vector's rounding is amplified 10^4 there, and at a low roughness D's peak turns
            // that into parts in 10^3 between two roundings of the same model (a stream-v2
            // sample at roughness 0.065 with H on the peak: 1.5e-3).
            if (static_cast<Region>(s.region[i]) == Region::Opposite) continue;
            nonzero += b != 0;
            worst = std::max(worst, std::fabs(a - b) / std::max(std::fabs(b), 1e-3));
        }
    EXPECT_LT(worst, 1e-4) << "relative error of the hand shader against facet";
    EXPECT_GT(nonzero, n);  // the comparison is not vacuous (most samples lit)
}

TEST(SpirvParallel, OutputIsByteIdenticalForAnyThreadCount) {
    const std::vector<Unit> units = unitsOf(*lib().prog, true);
    registerSpirvTarget();
    std::vector<std::vector<OutputFile>> outs;
    for (unsigned threads : {1u, 2u, 5u}) {
        setSpirvCompileThreads(threads);
        outs.push_back(emitUnits(units, EmitOptions{{"spirv"}}));
    }
    setSpirvCompileThreads(0);
    ASSERT_GE(outs[0].size(), 20u);
    for (size_t t = 1; t < outs.size(); ++t) {
        ASSERT_EQ(outs[t].size(), outs[0].size());
        for (size_t i = 0; i < outs[0].size(); ++i) {
            EXPECT_EQ(outs[t][i].path, outs[0][i].path);
            EXPECT_TRUE(outs[t][i].contents == outs[0][i].contents) << outs[0][i].path;
        }
    }
}

}  // namespace
}  // namespace facet::rt
