// Issue 13, "Trust": the emitters checked by value, not by golden text.
// (1) facet's GLSL helpers (templates/glsl/prelude.glsl, as embedded in the emitted shaders)
//     run on lavapipe over NaN, ±0, ±Inf, subnormals and ordinary values, against the C++
//     prelude (templates/cpp/facet_prelude.h) bit for bit where the two must agree, and
//     facet_erf against std::erf within Abramowitz & Stegun 7.1.26's stated error.
// (2) clamp, saturate, min, max, pow, dot, normalize and length as the generator lowers them,
//     through the whole pipeline (a model, its compute harness on lavapipe and its C++),
//     bit for bit on those inputs.
// (3) Every float arithmetic result in the SPIR-V of every standard model is NoContraction
//     (what `precise` compiles to), so dropping `precise` fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>

#include "../support/test_util.h"
#include "facet/emit.h"
#include "facet/runtime/check.h"
#include "facet/runtime/spirv.h"
#include "facet/runtime/vulkan.h"
#include "facet_prelude.h"

namespace facet::rt {
namespace {

uint32_t bits(float v) {
    uint32_t w;
    std::memcpy(&w, &v, sizeof w);
    return w;
}

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

// Special and ordinary floats: NaN, ±0, ±Inf, subnormals, the smallest normal, values near 1.
const std::vector<float> kSpecial = {kNaN,       0.0f,   -0.0f,   kInf,      -kInf, 0x1p-149f,
                                     -0x1p-149f, 1e-40f, -1e-40f, 0x1p-126f, 1.0f,  -1.0f,
                                     0.5f,       2.0f,   -2.5f,   3.5f,      1e30f, 0.999f};

std::string preludeGlsl() {
    // The prelude as the emitter embeds it (so a change to templates/glsl/prelude.glsl is seen
    // after a rebuild): cut out of any model's compute harness.
    auto prog = loadProgram({});
    std::vector<Function> fns = functionsOf(unitsOf(*prog, true)[0], Precision::F32);
    const std::string text = emitGlslCompute(fns.at(0));
    const size_t a = text.find("#ifndef FACET_PRELUDE_GLSL");
    const size_t b = text.find("#endif", a);
    EXPECT_NE(a, std::string::npos);
    EXPECT_NE(b, std::string::npos);
    return text.substr(a, b + 6 - a) + "\n";
}

constexpr size_t kOutStride = 5;

std::string helperShader() {
    return "#version 450\nlayout(local_size_x = 64) in;\n"
           "layout(std430, set = 0, binding = 0) readonly buffer In { float din[]; };\n"
           "layout(std430, set = 0, binding = 1) writeonly buffer Out { float dout[]; };\n"
           "layout(push_constant) uniform P { uint count; uint in_stride; uint out_stride; } "
           "pc;\n" +
           preludeGlsl() +
           "void main() {\n"
           "    uint i = gl_GlobalInvocationID.x;\n"
           "    if (i >= pc.count) return;\n"
           "    float x = din[i * pc.in_stride], y = din[i * pc.in_stride + 1u];\n"
           "    uint o = i * pc.out_stride;\n"
           "    dout[o + 0u] = facet_erf(x);\n"
           "    precise float a = abs(x);\n"
           "    precise float e = exp(-(a * a));\n"
           "    dout[o + 1u] = e;  // the exp inside facet_erf, to replay its arithmetic\n"
           "    dout[o + 2u] = facet_min(x, y);\n"
           "    dout[o + 3u] = facet_max(x, y);\n"
           "    dout[o + 4u] = facet_pow(x, y);\n"
           "}\n";
}

/// Runs the helper shader on lavapipe over pairs (x, y).
void runHelpers(const std::vector<float>& in, std::vector<float>* out) {
    std::string err;
    SpirvModule mod;
    ASSERT_TRUE(compileGlsl(helperShader(), "helpers.comp", true, &mod, &err)) << err;
    auto vk = VulkanContext::create(VulkanOptions{}, &err);
    ASSERT_TRUE(vk) << err;
    auto k = vk->createKernel(mod.words, &err);
    ASSERT_TRUE(k) << err;
    const size_t n = in.size() / 2;
    out->assign(n * kOutStride, -7.0f);
    ASSERT_TRUE(vk->run(*k, in.data(), 2, out->data(), kOutStride, n, nullptr, &err)) << err;
}

std::string show(float v) {
    char s[64];
    std::snprintf(s, sizeof s, "%.9g (0x%08x)", v, bits(v));
    return s;
}

// minNum/maxNum (NaN loses), and facet's pow at x <= 0, NaN x or NaN y: bit for bit.
TEST(GlslHelpers, MinMaxAndPowSpecialCasesMatchTheCppPreludeBitForBit) {
    std::vector<float> in;
    for (float x : kSpecial)
        for (float y : kSpecial) in.push_back(x), in.push_back(y);
    std::vector<float> out;
    runHelpers(in, &out);
    ASSERT_FALSE(out.empty());
    size_t pow_special = 0;
    for (size_t i = 0; i < in.size() / 2; ++i) {
        const float x = in[2 * i], y = in[2 * i + 1];
        const float* g = &out[i * kOutStride];
        const std::string at = "x = " + show(x) + ", y = " + show(y);
        EXPECT_EQ(bits(g[2]), bits(lib::min(x, y))) << "min " << at << ": " << show(g[2]);
        EXPECT_EQ(bits(g[3]), bits(lib::max(x, y))) << "max " << at << ": " << show(g[3]);
        // The cases facet defines itself (LANGUAGE.md): pow(0, 0) = 1, pow(0, y > 0) = 0,
        // pow(0, y < 0) = +Inf, NaN for x < 0, a NaN x or a NaN y. (x > 0 is the driver's pow.)
        if (!(x > 0) || y != y) {
            ++pow_special;
            EXPECT_EQ(bits(g[4]), bits(lib::pow(x, y))) << "pow " << at << ": " << show(g[4]);
        }
    }
    EXPECT_GT(pow_special, 100u);
    // And the rule itself, independently of both preludes.
    auto at = [&](float x, float y) {
        for (size_t i = 0; i < in.size() / 2; ++i)
            if (bits(in[2 * i]) == bits(x) && bits(in[2 * i + 1]) == bits(y))
                return &out[i * kOutStride];
        ADD_FAILURE() << "no sample";
        return &out[0];
    };
    EXPECT_EQ(at(0.0f, 0.0f)[4], 1.0f);
    EXPECT_EQ(at(-0.0f, 0.0f)[4], 1.0f);
    EXPECT_EQ(at(0.0f, 2.0f)[4], 0.0f);
    EXPECT_EQ(at(0.0f, -1.0f)[4], kInf);
    EXPECT_TRUE(std::isnan(at(-1.0f, 2.0f)[4]));
    EXPECT_TRUE(std::isnan(at(2.0f, kNaN)[4]));
    EXPECT_EQ(at(kNaN, 1.0f)[2], 1.0f);  // minNum: NaN loses
    EXPECT_EQ(at(1.0f, kNaN)[3], 1.0f);
    EXPECT_TRUE(std::isnan(at(kNaN, kNaN)[2]));
}

// facet_erf replayed: the test does the A&S 7.1.26 arithmetic in float, in the prelude's order,
// with the coefficients copied from the book, taking exp(-x^2) from the GPU: the GPU result must
// be identical (precise: no fusing, no re-association). And against std::erf in double: within
// the approximation's stated |error| <= 1.5e-7, plus the float evaluation's rounding: lavapipe's
// exp is within 64 ulp (judge.h's lavapipe table) and enters multiplied by poly <= 1, the other
// roundings are each at most 2^-24 of a value of magnitude <= 1.5, at most 8 of them in a row.
TEST(GlslHelpers, ErfIsAbramowitzStegun7126) {
    std::vector<float> in;
    for (int k = -6000; k <= 6000; ++k) in.push_back(k * 1e-3f), in.push_back(0);
    for (float x : kSpecial) in.push_back(x), in.push_back(0);
    std::vector<float> out;
    runHelpers(in, &out);
    ASSERT_FALSE(out.empty());
    double worst_approx = 0;
    for (size_t i = 0; i < in.size() / 2; ++i) {
        const float x = in[2 * i], gpu = out[i * kOutStride], e = out[i * kOutStride + 1];
        if (x != x) {
            EXPECT_TRUE(gpu != gpu) << "erf(NaN)";
            continue;
        }
        // Abramowitz & Stegun 7.1.26: p = 0.3275911, a1..a5 below.
        volatile float s = x < 0 ? -1.0f : 1.0f, a = std::fabs(x);
        volatile float t = 1.0f / (1.0f + 0.3275911f * a);
        volatile float poly =
            ((((1.061405429f * t - 1.453152027f) * t + 1.421413741f) * t - 0.284496736f) * t +
             0.254829592f) *
            t;
        volatile float replay = s * (1.0f - poly * e);
        EXPECT_EQ(bits(gpu), bits(replay)) << "x = " << show(x) << ": gpu " << show(gpu);
        if (!std::isfinite(x)) {
            EXPECT_EQ(gpu, x > 0 ? 1.0f : -1.0f);
            continue;
        }
        const double exact = std::erf(static_cast<double>(x));
        const double rounding =
            64 * std::ldexp(1.0, -23) * poly * e + 8 * 1.5 * std::ldexp(1.0, -24);
        EXPECT_LE(std::fabs(gpu - exact), 1.5e-7 + rounding) << "x = " << show(x);
        // The formula itself in long double with the book's coefficients: within 1.5e-7.
        const long double ta = 1 / (1 + 0.3275911L * std::fabs(static_cast<long double>(x)));
        const long double p =
            ((((1.061405429L * ta - 1.453152027L) * ta + 1.421413741L) * ta - 0.284496736L) * ta +
             0.254829592L) *
            ta;
        const long double as = std::copysign(1 - p * std::exp(-static_cast<long double>(x) * x),
                                             static_cast<long double>(x));
        worst_approx = std::max(worst_approx, static_cast<double>(std::fabs(as - exact)));
    }
    EXPECT_LE(worst_approx, 1.5e-7);
    EXPECT_GT(worst_approx, 1e-8);  // it is an approximation: std::erf is not it
}

// ---- (2) lowered helpers through the whole pipeline ----------------------------------------

const char* kHelperModels = R"(
model h_minmax {
    param x: float = 0
    param y: float = 0
    brdf = (clamp(x, 0, 1), min(x, y), max(x, y))
}
model h_pow {
    param x: float = 0
    param y: float = 0
    brdf = (pow(x, y), pow(x, 0), saturate(x))
}
model h_vector {
    param x: float = 0
    param y: float = 0
    brdf = (dot(L, V) * x, normalize(L + V).x + y, length(V - L))
}
)";

struct Pipeline {
    std::unique_ptr<Program> prog;
    UnitCode code;
    std::unique_ptr<Checker> checker;
};

void preparePipeline(const std::string& text, Pipeline* p) {
    std::string err;
    const std::string dir = test::makeTempDir("facet_values");
    ASSERT_TRUE(test::writeText(dir + "/helpers.facet", text));
    p->prog = loadProgram({dir + "/helpers.facet"});
    ASSERT_TRUE(p->prog);
    ASSERT_TRUE(prepareUnit(unitsOf(*p->prog, false)[0], false, "", &p->code, &err)) << err;
    CheckOptions o;
    p->checker = Checker::create(o, &err);
    ASSERT_TRUE(p->checker) << err;
}

std::string csvCell(float v) {
    if (v != v) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char s[64];
    std::snprintf(s, sizeof s, "%.9g", v);
    return s;
}

TEST(LoweredHelpers, AgreeBitForBitOnSpecialValues) {
    Pipeline p;
    preparePipeline(kHelperModels, &p);
    ASSERT_EQ(p.code.f32.size(), 3u);
    // Samples from a CSV written here: N = (0, 0, 1); L and V lit but with zero, negative-zero
    // and subnormal components; every (x, y) pair of special values.
    std::string csv = "n.x,n.y,n.z,l.x,l.y,l.z,v.x,v.y,v.z,x,y\n";
    const char* dirs[] = {"0,0,1,0,0,1", "1e-40,-0,1,-1e-40,0,1", "0.6,0,0.8,-0.6,-0,0.8",
                          "0.28,0.96,1e-38,0,0.6,0.8", "1.4e-45,0,1,0.8,0,0.6"};
    size_t rows = 0;
    for (const char* d : dirs)
        for (float x : kSpecial)
            for (float y : kSpecial)
                csv += std::string("0,0,1,") + d + "," + csvCell(x) + "," + csvCell(y) + "\n",
                    ++rows;
    for (size_t m = 0; m < p.code.f32.size(); ++m) {
        const Function& fn = p.code.f32[m];
        SampleSet s;
        std::string err;
        // NaN and infinities are the point here: accepted as a stability experiment would.
        CsvOptions special;
        special.allow_nonfinite = true;
        ASSERT_TRUE(parseSamplesCsv("special.csv", csv, paramSpecs(fn), false, &s, &err, special))
            << err;
        ASSERT_EQ(s.count(), rows);
        std::vector<double> vk, cpu;
        ASSERT_TRUE(p.checker->eval(p.code, m, s, "vulkan", &vk, &err)) << err;
        ASSERT_TRUE(p.checker->eval(p.code, m, s, "cpu", &cpu, &err)) << err;
        size_t compared = 0, bad = 0;
        for (size_t i = 0; i < s.count(); ++i)
            for (int c = 0; c < 3; ++c) {
                const float* r = s.record(i);
                const float x = r[12];
                // pow(x > 0, y) is the driver's pow against glibc's (within the ulp tables,
                // judge.h); everything else here is exact on both and must match bit for bit.
                if (fn.name == "h_pow" && c == 0 && x > 0 && !(r[13] != r[13])) continue;
                ++compared;
                const float a = static_cast<float>(vk[i * 3 + c]),
                            b = static_cast<float>(cpu[i * 3 + c]);
                if (bits(a) != bits(b) && ++bad <= 8)
                    ADD_FAILURE() << fn.name << " lane " << c << " sample " << i << " (x "
                                  << show(x) << ", y " << show(r[13]) << ", L.x " << show(r[3])
                                  << "): vulkan " << show(a) << ", cpu " << show(b);
            }
        EXPECT_EQ(bad, 0u) << fn.name;
        EXPECT_GT(compared, 4000u) << fn.name;
    }
}

// ---- (3) NoContraction on every arithmetic result -----------------------------------------

// SPIR-V (the unified specification, 1.6): an instruction's first word is
// (word count << 16) | opcode; OpDecorate = 71 (target id, decoration), NoContraction = 42.
// Float arithmetic whose result a driver may fuse or re-associate: OpFNegate 127, OpFAdd 129,
// OpFSub 131, OpFMul 133, OpFDiv 136, OpFRem 140, OpFMod 141, OpVectorTimesScalar 142,
// OpDot 148. Their result id is word 2 (after the result type).
struct Contraction {
    size_t arithmetic = 0;
    std::vector<std::string> unmarked;
};

Contraction scanNoContraction(const std::vector<uint32_t>& w) {
    const std::set<uint32_t> arith = {127, 129, 131, 133, 136, 140, 141, 142, 148};
    std::set<uint32_t> marked;
    std::vector<std::pair<uint32_t, uint32_t>> results;  // (opcode, result id)
    for (size_t i = 5; i < w.size();) {
        const uint32_t count = w[i] >> 16, op = w[i] & 0xffff;
        if (count == 0 || i + count > w.size()) break;
        if (op == 71 && count >= 3 && w[i + 2] == 42) marked.insert(w[i + 1]);
        if (arith.count(op) && count >= 3) results.push_back({op, w[i + 2]});
        i += count;
    }
    Contraction c;
    for (auto [op, id] : results) {
        ++c.arithmetic;
        if (!marked.count(id))
            c.unmarked.push_back("%" + std::to_string(id) + " (opcode " + std::to_string(op) + ")");
    }
    return c;
}

TEST(NoContraction, EveryArithmeticResultOfEveryStandardModel) {
    auto prog = loadProgram({});
    std::vector<Function> fns = functionsOf(unitsOf(*prog, true)[0], Precision::F32);
    size_t models = 0, total = 0;
    for (const Function& fn : fns) {
        if (fn.kind != Function::Kind::Model) continue;
        ++models;
        for (bool optimize : {false, true}) {
            SpirvModule mod;
            std::string err;
            ASSERT_TRUE(compileGlsl(emitGlslCompute(fn), fn.name + ".comp", optimize, &mod, &err))
                << err;
            const Contraction c = scanNoContraction(mod.words);
            total += c.arithmetic;
            EXPECT_GT(c.arithmetic, 5u) << fn.name;
            std::string list;
            for (size_t i = 0; i < c.unmarked.size() && i < 6; ++i) list += " " + c.unmarked[i];
            EXPECT_TRUE(c.unmarked.empty()) << fn.name << (optimize ? " (optimized)" : " (glslang)")
                                            << ": " << c.unmarked.size() << " of " << c.arithmetic
                                            << " float results not NoContraction:" << list;
        }
    }
    EXPECT_GE(models, 15u);
    EXPECT_GT(total, 1000u);
}

// The scanner itself sees a missing `precise`: the same kernel without it has unmarked results.
TEST(NoContraction, ScannerSeesAMissingPrecise) {
    const std::string body =
        "#version 450\nlayout(local_size_x = 64) in;\n"
        "layout(std430, set = 0, binding = 0) readonly buffer In { float din[]; };\n"
        "layout(std430, set = 0, binding = 1) writeonly buffer Out { float dout[]; };\n"
        "void main() { uint i = gl_GlobalInvocationID.x;\n"
        "  PRECISE float r = din[i] * din[i + 1u] + din[i + 2u];\n"
        "  dout[i] = r; }\n";
    auto scan = [&](const std::string& precise) {
        std::string src = body;
        src.replace(src.find("PRECISE"), 7, precise);
        SpirvModule mod;
        std::string err;
        EXPECT_TRUE(compileGlsl(src, "k.comp", false, &mod, &err)) << err;
        return scanNoContraction(mod.words);
    };
    const Contraction with = scan("precise"), without = scan("");
    EXPECT_EQ(with.arithmetic, 2u);
    EXPECT_TRUE(with.unmarked.empty());
    EXPECT_EQ(without.arithmetic, 2u);
    EXPECT_EQ(without.unmarked.size(), 2u);
}

}  // namespace
}  // namespace facet::rt
