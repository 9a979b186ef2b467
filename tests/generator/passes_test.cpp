// The IR passes, one behaviour each, on small programs written in the language.
#include "facet/passes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "facet/driver.h"
#include "facet/emit.h"
#include "facet/lower.h"
#include "facet/program.h"
#include "facet/semantics.h"
#include "facet_prelude.h"

namespace facet {
namespace {

std::unique_ptr<Program> load(const std::string& text) {
    return loadProgramFromText("test.facet", text);
}

size_t count(const Function& fn, Op op) {
    size_t n = 0;
    for (const Node& node : fn.nodes) n += node.op == op;
    return n;
}

Function model(const Program& p, const std::string& name, Precision prec = Precision::F32) {
    return optimize(lowerModel(*p.models.at(name), prec));
}

TEST(Passes, IntegerPowerBecomesMultiplications) {
    auto p = load("model m { param n: float = 5\n brdf = pow(NoL, 5) + pow(NoV, n) }");
    Function fn = model(*p, "m");
    // pow(NoL, 5) = ((x²)²)·x: 3 multiplies; pow(NoV, n) with a parameter stays a pow.
    EXPECT_EQ(count(fn, Op::Pow), 1u);
    Function lowered = lowerIntegerPowers(lowerModel(*p.get()->models.at("m"), Precision::F32));
    EXPECT_EQ(count(lowered, Op::Pow), 1u);
}

TEST(Passes, MaterialSpecializationBakesExponentIntoProducts) {
    auto p = load(
        "model m { param n: float in [1, 100] = 5\n brdf = pow(max(0, NoH), n) }\n"
        "material shiny = m(n = 32)");
    Function fn = optimize(lowerMaterial(*p->materials.at("shiny"), Precision::F32));
    EXPECT_EQ(count(fn, Op::Pow), 0u) << printIr(fn);
    EXPECT_EQ(count(fn, Op::Param), 0u);
    EXPECT_TRUE(fn.params.empty());
}

TEST(Passes, NegativeAndZeroIntegerPowers) {
    auto p = load("model m { brdf = pow(NoL, -2) + pow(NoV, 0) }");
    Function fn = model(*p, "m");
    EXPECT_EQ(count(fn, Op::Pow), 0u);
    EXPECT_GE(count(fn, Op::Div), 1u);  // 1 / x²
}

TEST(Passes, ConstantFoldingInFloatRoundsEachStep) {
    // 0.1 + 0.2 folded in float is float(0.1f + 0.2f), not float(0.1 + 0.2).
    auto p = load("model m { brdf = NoL * (0.1 + 0.2) }");
    Function fn = model(*p, "m");
    bool found = false;
    for (const Node& n : fn.nodes)
        if (n.op == Op::Const && n.value == static_cast<double>(0.1f + 0.2f)) found = true;
    EXPECT_TRUE(found) << printIr(fn);
    Function d = model(*p, "m", Precision::F64);
    found = false;
    for (const Node& n : d.nodes)
        if (n.op == Op::Const && n.value == 0.1 + 0.2) found = true;
    EXPECT_TRUE(found) << printIr(d);
}

TEST(Passes, CseMergesDuplicatedTermWork) {
    // Two GGX calls with the same alpha compute NoH² and alpha² once.
    auto p = load(
        "model m { param r: float in [0.05, 1] = 0.5\n let a = r * r\n"
        "brdf = ggx(a) + ggx(a) }");
    Function once = model(*p, "m");
    auto q = load("model m { param r: float in [0.05, 1] = 0.5\n let a = r * r\n brdf = ggx(a) }");
    Function single = model(*q, "m");
    EXPECT_EQ(once.nodes.size(), single.nodes.size() + 1) << "only the final add remains";
}

TEST(Passes, DeadCodePrunesUnusedGeometry) {
    auto p = load("model m { param a: rgb = (0.5, 0.5, 0.5)\n brdf = lambert(a) }");
    Function fn = model(*p, "m");
    std::vector<bool> used = fn.input_used();
    // Lambert needs N, L, V only for the horizon rule, and never T or H.
    for (int k = 9; k < 12; ++k) EXPECT_FALSE(used[k]) << "T read";
    EXPECT_EQ(count(fn, Op::Sqrt), 0u) << "H (a normalize) was not pruned";
}

TEST(Passes, VisibilityFormIsUsedWhenTheGTermHasOne) {
    auto with_vis =
        load("model m { brdf = microfacet(ggx(0.5), smith_ggx_correlated(0.5), schlick(0.04)) }");
    auto without = load("model m { brdf = microfacet(ggx(0.5), smith_ggx(0.5), schlick(0.04)) }");
    Function a = model(*with_vis, "m"), b = model(*without, "m");
    // The quotient form divides by 4·NoL·NoV; the Vis form has no such product.
    auto has4 = [](const Function& fn) {
        for (const Node& n : fn.nodes)
            if (n.op == Op::Const && n.value == 4.0) return true;
        return false;
    };
    EXPECT_FALSE(has4(a)) << printIr(a);
    EXPECT_TRUE(has4(b)) << printIr(b);
}

TEST(Passes, FoldingKeepsNonFiniteResultsAsOperations) {
    auto p = load("model m { brdf = NoL * (1 / 0) }");
    Function fn = model(*p, "m");
    EXPECT_EQ(count(fn, Op::Div), 1u) << "1/0 has no literal; the division stays";
}

// The pipeline's end state: no operation left whose operands are all constants (folding runs
// again after the passes that make new constant operands: lowering integer powers of a
// specialized parameter, CSE). Only results without a literal (1/0, NaN) stay as operations.
// Checked on every standard model and material, and on a material whose exponent and base
// are both constants, where pow(c, 3) lowers to c·c·c.
TEST(Passes, OptimizedIrHasNoOperationOnConstantsAlone) {
    auto p = load(
        "model m { param a: float in [0, 1] = 0.5\n param n: float in [1, 8] = 3\n"
        "  brdf = NoL * pow(a, n) }\nmaterial cubed = m(a = 0.75, n = 3)");
    auto stdlib = loadProgram({});
    std::vector<Function> fns = {
        optimize(lowerMaterial(*p->materials.at("cubed"), Precision::F32))};
    for (const auto& [name, m] : stdlib->models)
        fns.push_back(optimize(lowerModel(*m, Precision::F32)));
    for (const auto& [name, m] : stdlib->materials)
        fns.push_back(optimize(lowerMaterial(*m, Precision::F32)));
    for (const Function& fn : fns) {
        for (const Node& n : fn.nodes) {
            if (n.op == Op::Const || n.op == Op::Param || n.op == Op::Input) continue;
            auto isConst = [&](uint32_t k) { return k == kNone || fn.nodes[k].op == Op::Const; };
            if (n.a == kNone || !isConst(n.a) || !isConst(n.b) || !isConst(n.c)) continue;
            auto v = [&](uint32_t k) { return k == kNone ? 0.0 : fn.nodes[k].value; };
            const double r = evalOp(Precision::F32, n.op, v(n.a), v(n.b), v(n.c));
            EXPECT_FALSE(std::isfinite(r)) << fn.name << ": an operation on constants alone left "
                                           << "unfolded (it is " << r << ")\n"
                                           << printIr(fn);
        }
    }
}

TEST(Semantics, MinMaxReturnTheNonNanOperand) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(lib::min(nan, 1.0f), 1.0f);
    EXPECT_EQ(lib::min(1.0f, nan), 1.0f);
    EXPECT_EQ(lib::max(nan, 0.0f), 0.0f);
    EXPECT_EQ(lib::max(0.0f, nan), 0.0f);
    EXPECT_TRUE(std::isnan(lib::max(nan, nan)));
    // clamp(NaN, 0, 1) = min(max(NaN, 0), 1) = 0, as lavapipe measured.
    EXPECT_EQ(lib::min(lib::max(nan, 0.0f), 1.0f), 0.0f);
}

TEST(Semantics, PowEdgeCases) {
    EXPECT_EQ(lib::pow(0.0f, 0.0f), 1.0f);
    EXPECT_EQ(lib::pow(0.0f, 2.5f), 0.0f);
    EXPECT_TRUE(std::isinf(lib::pow(0.0f, -1.0f)));
    EXPECT_TRUE(std::isnan(lib::pow(-2.0f, 2.5f)));
    EXPECT_TRUE(std::isnan(lib::pow(1.0f, std::numeric_limits<float>::quiet_NaN())));
    EXPECT_EQ(lib::pow(2.0f, 0.5f), std::pow(2.0f, 0.5f));
}

TEST(Semantics, ErfApproximationWithinItsStatedBound) {
    // Abramowitz & Stegun 7.1.26 states |error| <= 1.5e-7 in exact arithmetic. In float, the
    // result is 1 - poly·exp(-x²) near 1, where one ulp is 2^-23 = 1.19e-7; the polynomial's five
    // roundings, exp's and the final subtraction stay within 4 ulps of 1: 1.5e-7 + 4.8e-7.
    double worst = 0;
    for (int i = -4000; i <= 4000; ++i) {
        double x = i / 1000.0;
        worst = std::max(worst, std::fabs(lib::erf(static_cast<float>(x)) -
                                          std::erf(static_cast<double>(static_cast<float>(x)))));
    }
    EXPECT_LT(worst, 1.5e-7 + 4 * 1.1920929e-7);
}

TEST(Emit, FloatLiteralsRoundTrip) {
    // Every literal the emitters print reads back as the same value (checked here with strtof:
    // the C++ compiler and glslang both parse decimal literals correctly rounded).
    uint32_t bits = 0x3f800000u;
    for (int i = 0; i < 20000; ++i) {
        bits = bits * 1664525u + 1013904223u;
        float f;
        std::memcpy(&f, &bits, sizeof f);
        if (!std::isfinite(f)) continue;
        std::string s = floatLiteral(f, Precision::F32, "");
        std::string t = s[0] == '(' ? s.substr(1, s.size() - 2) : s;
        EXPECT_EQ(std::strtof(t.c_str(), nullptr), f) << s;
        EXPECT_NE(t.find_first_of(".e"), std::string::npos);
        std::string c = floatLiteral(f, Precision::F32, "f");
        EXPECT_EQ(c.back() == ')' ? c[c.size() - 2] : c.back(), 'f') << c;
    }
    EXPECT_EQ(floatLiteral(1.0, Precision::F32, "f"), "1.0f");
    EXPECT_EQ(floatLiteral(1.0, Precision::F64, "f"), "1.0");
    EXPECT_EQ(floatLiteral(0.1, Precision::F64, "f"), "0.1");  // shortest that reads back
    EXPECT_EQ(floatLiteral(-2.5, Precision::F32, ""), "(-2.5)");
}

TEST(Emit, CppFloatVariantHasNoDoubleLiterals) {
    auto prog = loadProgram({});
    std::vector<OutputFile> out = emitUnits(unitsOf(*prog, true), {{"cpp"}});
    ASSERT_EQ(out.size(), 1u);
    const std::string& h = out[0].contents;
    // A digit followed by '.', digits, and then no 'f' would be a double literal.
    size_t bad = 0;
    for (size_t i = 0; i + 1 < h.size(); ++i) {
        if (h[i] != '.' || !std::isdigit(static_cast<unsigned char>(h[i + 1])) || i == 0 ||
            !std::isdigit(static_cast<unsigned char>(h[i - 1])))
            continue;
        size_t j = i + 1;
        while (j < h.size() &&
               (std::isalnum(static_cast<unsigned char>(h[j])) || h[j] == '-' || h[j] == '+'))
            ++j;
        size_t line_start = h.rfind('\n', i);
        std::string line = h.substr(line_start + 1, h.find('\n', i) - line_start - 1);
        bool comment = line.find("//") != std::string::npos && line.find("//") < i - line_start;
        if (!comment && h[j - 1] != 'f') ++bad;
    }
    EXPECT_EQ(bad, 0u);
}

}  // namespace
}  // namespace facet
