// Device sweeps (issue 8): the shader's own samples are the CPU's sweep stream bit for bit, and
// the device's reduction (max relative error against a reference column, its index, NaN / Inf /
// negative counts, the largest value) is what reduceSweep computes on the CPU from the CPU's
// results. Expected values: the CPU's float results, which lavapipe matches bit for bit for
// models of + - * / sqrt (tests/check/check_test.cpp); the stream's distribution against its
// closed forms (uniform cos theta: mean 1/2; a log-uniform lane: half below sqrt(lo hi)).
#include "facet/runtime/sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "../support/test_util.h"
#include "facet/layout.h"
#include "facet/runtime/check.h"

namespace facet::rt {
namespace {

struct Lib {
    std::unique_ptr<Program> prog;
    UnitCode code;
    explicit Lib(const std::vector<std::string>& files) : prog(loadProgram(files)) {
        std::string err;
        EXPECT_TRUE(prepareUnit(unitsOf(*prog, files.empty())[0], files.empty(), "", &code, &err))
            << err;
    }
    const Function& fn(const std::string& name) const {
        for (const Function& f : code.f32)
            if (f.name == name) return f;
        ADD_FAILURE() << "no " << name;
        return code.f32.at(0);
    }
};

const Lib& stdlib() {
    static const Lib l({});
    return l;
}

// A user's model whose values are NaN where NoL < 1/2, negative where NoV < 1/4 < 1/2 <= NoL,
// and otherwise positive: the device's counts have something to count.
const Lib& signs() {
    static const std::string dir = test::makeTempDir("facet-sweep");
    static const Lib l([] {
        const std::string path = dir + "/signs.facet";
        test::writeText(path,
                        "/// NaN, negative and positive values by region of the hemisphere.\n"
                        "term diffuse signed_lobe(k: float in [0.001, 1]) {\n"
                        "    return k * sqrt(NoL - 0.5) / (NoV - 0.25)\n"
                        "}\n"
                        "model signs {\n"
                        "    param k: float in [0.001, 1] = 0.5\n"
                        "    param on: bool = true\n"
                        "    brdf = (on ? 1 : 2) * signed_lobe(k)\n"
                        "}\n");
        return std::vector<std::string>{path};
    }());
    return l;
}

std::unique_ptr<Kernel> kernelOf(VulkanContext& vk, const Function& fn, bool records) {
    std::string err;
    auto k = createSweepKernel(vk, fn, &err, records);
    EXPECT_TRUE(k) << err;
    return k;
}

std::unique_ptr<VulkanContext> context(size_t max_chunk_bytes = 0) {
    VulkanOptions o;
    o.max_chunk_bytes = max_chunk_bytes;
    std::string err;
    auto vk = VulkanContext::create(o, &err);
    EXPECT_TRUE(vk) << err;
    return vk;
}

size_t bitMismatches(const float* a, const float* b, size_t n) {
    size_t bad = 0;
    for (size_t i = 0; i < n; ++i) bad += std::memcmp(&a[i], &b[i], 4) != 0;
    return bad;
}

void expectSameStats(const SweepStats& dev, const SweepStats& cpu) {
    EXPECT_EQ(dev.count, cpu.count);
    EXPECT_EQ(dev.nan, cpu.nan);
    EXPECT_EQ(dev.inf, cpu.inf);
    EXPECT_EQ(dev.negative, cpu.negative);
    EXPECT_EQ(std::memcmp(&dev.max_value, &cpu.max_value, 4), 0)
        << dev.max_value << " vs " << cpu.max_value;
    EXPECT_EQ(std::memcmp(&dev.max_error, &cpu.max_error, 4), 0)
        << dev.max_error << " vs " << cpu.max_error;
    EXPECT_EQ(dev.worst_index, cpu.worst_index);
}

TEST(SweepStream, DeviceRecordsAreTheCpuStreamBitForBit) {
    auto vk = context(1 << 16);  // several chunks
    ASSERT_TRUE(vk);
    size_t checked = 0;
    const std::vector<std::pair<const Lib*, std::string>> fns = {
        {&stdlib(), "standard"},
        {&stdlib(), "heidrich_seidel_aniso"},
        {&stdlib(), "lambert_blinn_phong_normalized"},
        {&signs(), "signs"}};
    for (const auto& [lib, name] : fns) {
        const Function& fn = lib->fn(name);
        auto kernel = kernelOf(*vk, fn, true);
        ASSERT_TRUE(kernel);
        // The start of the stream, a later range, and its last samples (index 2^32 - 1).
        for (const size_t first : {size_t{0}, size_t{123457}, (size_t{1} << 32) - 3000}) {
            const size_t n = 3000;
            SampleSet cpu;
            generateSweepRange(paramSpecs(fn), 42, first, n, &cpu);
            std::vector<float> dev(n * cpu.stride, -7.0f);
            SweepRequest r;
            r.seed = 42;
            r.first = first;
            r.count = n;
            std::string err;
            ASSERT_TRUE(vk->sweepRecords(*kernel, r, cpu.stride, dev.data(), nullptr, &err)) << err;
            EXPECT_EQ(bitMismatches(dev.data(), cpu.data.data(), dev.size()), 0u)
                << name << " from " << first;
            checked += n;
        }
    }
    EXPECT_EQ(checked, 4u * 3 * 3000);
}

TEST(SweepStream, CoversTheDomainAsDocumented) {
    // Closed forms: cos theta is uniform on (2^-17, 1] (mean 1/2); a log-uniform lane on
    // [lo, hi] has half its values below sqrt(lo hi); a uniform one its mean at (lo + hi) / 2;
    // a bool is 1 half the time. 100 000 samples: the standard errors are 1e-3 or less.
    const Function& fn = signs().fn("signs");
    const RecordLayout layout = RecordLayout::of(fn);
    const size_t n = 100000;
    SampleSet s;
    generateSweepRange(paramSpecs(fn), 9, 0, n, &s);
    ASSERT_EQ(s.count(), n);
    double mean_l = 0, mean_v = 0, below = 0, ones = 0, worst_norm = 0;
    const double lo = 0.001, hi = 1, geo = std::sqrt(lo * hi);
    for (size_t i = 0; i < n; ++i) {
        const float* r = s.record(i);
        EXPECT_TRUE(r[0] == 0 && r[1] == 0 && r[2] == 1 && r[9] == 1 && r[10] == 0 && r[11] == 0);
        EXPECT_GT(r[5], 0.0f);
        EXPECT_LE(r[5], 1.0f);
        for (int v : {3, 6})
            worst_norm = std::max(
                worst_norm, std::fabs(std::sqrt(double(r[v]) * r[v] + double(r[v + 1]) * r[v + 1] +
                                                double(r[v + 2]) * r[v + 2]) -
                                      1));
        mean_l += r[5], mean_v += r[8];
        const float k = r[layout.offset[0]];
        EXPECT_GE(k, float(lo));
        EXPECT_LE(k, float(hi));
        below += k < geo;
        const float on = r[layout.offset[1]];
        EXPECT_TRUE(on == 0 || on == 1);
        ones += on;
    }
    EXPECT_LT(worst_norm, 4e-7);  // a few float ulp of 1
    EXPECT_NEAR(mean_l / n, 0.5, 0.005);
    EXPECT_NEAR(mean_v / n, 0.5, 0.005);
    EXPECT_NEAR(below / n, 0.5, 0.006);
    EXPECT_NEAR(ones / n, 0.5, 0.006);
    // The stream depends on the seed, and on the index alone (a range is a slice of the whole).
    SampleSet other, part;
    generateSweepRange(paramSpecs(fn), 10, 0, n, &other);
    EXPECT_GT(bitMismatches(s.data.data(), other.data.data(), s.data.size()), s.data.size() / 2);
    generateSweepRange(paramSpecs(fn), 9, 777, 1000, &part);
    EXPECT_EQ(bitMismatches(part.data.data(), s.record(777), part.data.size()), 0u);
}

TEST(SweepReduce, CountsAndMaximaOfHandMadeResults) {
    // Three samples: (1, NaN, -2), (inf, 0.5, 0.25), (3, 1, 1) against references (1, 1, -1),
    // (1, 0.25, 0.5), (2, 1, 0) with floor 0.5. By hand: sample 0 has a NaN and a negative
    // lane, sample 1 an infinite one; the largest finite |f| is 3; the relative errors are
    // 0, -, 1 | -, 1, 0.5 | 0.5, 0, 2 (|1 - 0| / max(0, 0.5)): the worst is 2, at sample 2 (index
    // 10 + 2).
    const float nan = std::nanf(""), inf = INFINITY;
    const float f[9] = {1, nan, -2, inf, 0.5f, 0.25f, 3, 1, 1};
    const float r[9] = {1, 1, -1, 1, 0.25f, 0.5f, 2, 1, 0};
    const SweepStats s = reduceSweep(f, r, 10, 3, 0.5f);
    EXPECT_EQ(s.count, 3u);
    EXPECT_EQ(s.nan, 1u);
    EXPECT_EQ(s.inf, 1u);
    EXPECT_EQ(s.negative, 1u);
    EXPECT_EQ(s.max_value, 3.0f);
    EXPECT_EQ(s.max_error, 2.0f);
    EXPECT_EQ(s.worst_index, 12u);
    // Without a reference: no error; merging keeps the lower index of a tie.
    const SweepStats none = reduceSweep(f, nullptr, 0, 3, 0.5f);
    EXPECT_EQ(none.max_error, -1.0f);
    EXPECT_EQ(none.worst_index, UINT64_MAX);
    SweepStats a = s, b = s;
    b.worst_index = 5;
    mergeSweep(&a, b);
    EXPECT_EQ(a.worst_index, 5u);
    EXPECT_EQ(a.count, 6u);
    EXPECT_EQ(a.nan, 2u);
}

// The device's reduction of a sweep against the CPU's of the same samples and results.
void expectDeviceReducesAsCpu(const Lib& lib, const std::string& name, size_t n, uint64_t seed,
                              size_t max_chunk_bytes) {
    const Function& fn = lib.fn(name);
    auto vk = context(max_chunk_bytes);
    ASSERT_TRUE(vk);
    auto kernel = kernelOf(*vk, fn, false);
    ASSERT_TRUE(kernel);
    SampleSet s;
    const size_t first = 1000;
    generateSweepRange(paramSpecs(fn), seed, first, n, &s);
    std::vector<float> f;
    runCpuF32(*lib.code.cpu->find(fn.name), s, &f);
    // The reference column: the double reference, rounded to float.
    std::vector<double> d;
    runCpuF64(*lib.code.cpu->find(fn.name), s, &d);
    std::vector<float> ref(d.begin(), d.end());
    for (const bool with_ref : {true, false}) {
        SweepRequest r;
        r.seed = seed;
        r.first = first;
        r.count = n;
        r.reference = with_ref ? ref.data() : nullptr;
        r.floor = 1e-6f;
        SweepStats dev;
        std::string err;
        ASSERT_TRUE(vk->sweep(*kernel, r, &dev, nullptr, &err)) << err;
        SCOPED_TRACE(name + (with_ref ? " against the reference" : " alone"));
        expectSameStats(dev, reduceSweep(f.data(), r.reference, first, n, r.floor));
        if (with_ref) {
            EXPECT_GT(dev.max_error, 0.0f);
            EXPECT_LT(dev.max_error, 1e-3f);
        }
    }
    // Against its own results every error is 0, a tie of all samples: the first one's index.
    SweepRequest r;
    r.seed = seed;
    r.first = first;
    r.count = n;
    r.reference = f.data();
    SweepStats dev;
    std::string err;
    ASSERT_TRUE(vk->sweep(*kernel, r, &dev, nullptr, &err)) << err;
    EXPECT_EQ(dev.max_error, 0.0f);
    EXPECT_EQ(dev.worst_index, first);
}

TEST(Sweep, DeviceReductionIsTheCpuReductionBitForBit) {
    // 200 003 samples: not a multiple of a workgroup's 1024, three chunks where forced.
    expectDeviceReducesAsCpu(stdlib(), "standard", 200003, 5, 0);
    expectDeviceReducesAsCpu(stdlib(), "standard", 200003, 5, 1 << 20);
    expectDeviceReducesAsCpu(stdlib(), "oren_nayar_diffuse", 70001, 6, 0);
}

TEST(Sweep, DeviceCountsNanInfNegativeAsCpu) {
    const Function& fn = signs().fn("signs");
    auto vk = context();
    ASSERT_TRUE(vk);
    auto kernel = kernelOf(*vk, fn, false);
    ASSERT_TRUE(kernel);
    const size_t n = 100000;
    SampleSet s;
    generateSweepRange(paramSpecs(fn), 3, 0, n, &s);
    std::vector<float> f;
    runCpuF32(*signs().code.cpu->find(fn.name), s, &f);
    SweepRequest r;
    r.seed = 3;
    r.count = n;
    SweepStats dev;
    std::string err;
    ASSERT_TRUE(vk->sweep(*kernel, r, &dev, nullptr, &err)) << err;
    expectSameStats(dev, reduceSweep(f.data(), nullptr, 0, n, 0));
    // The closed forms: NaN where NoL < 1/2 (probability 1/2), negative where NoL >= 1/2 and
    // NoV < 1/4 (1/2 * 1/4).
    EXPECT_NEAR(double(dev.nan) / n, 0.5, 0.006);
    EXPECT_NEAR(double(dev.negative) / n, 0.125, 0.004);
}

TEST(Sweep, RefusesAStreamPastItsEnd) {
    auto vk = context();
    ASSERT_TRUE(vk);
    auto kernel = kernelOf(*vk, stdlib().fn("standard"), false);
    ASSERT_TRUE(kernel);
    SweepRequest r;
    r.first = (size_t{1} << 32) - 10;
    r.count = 11;
    SweepStats dev;
    std::string err;
    EXPECT_FALSE(vk->sweep(*kernel, r, &dev, nullptr, &err));
    EXPECT_NE(err.find("2^32"), std::string::npos) << err;
}

}  // namespace
}  // namespace facet::rt
