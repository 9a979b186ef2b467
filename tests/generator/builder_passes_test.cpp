// Negative tests of the Builder (ir.cpp) and of every pass of passes.cpp: what each must NOT
// merge, fold, drop or reorder. Functions are built node by node, and their values checked
// with the test's own interpreter (tests/support/ir_interp.h) and arithmetic written here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "../support/ir_interp.h"
#include "facet/driver.h"
#include "facet/lower.h"
#include "facet/passes.h"

namespace facet {
namespace {

using test::evalFunction;
using test::IrInputs;

/// A function with `n_float` parameters p0.. (p0 an rgb, the others floats) and `n_bool` bool
/// parameters b0.. after them. Param index = param * 3 + lane.
Function makeFn(Precision prec = Precision::F32, int n_float = 2, int n_bool = 1) {
    Function fn;
    fn.name = "t";
    fn.precision = prec;
    for (int i = 0; i < n_float; ++i) {
        IrParam p;
        p.name = "p" + std::to_string(i);
        p.type = i == 0 ? Type::Rgb : Type::Float;
        fn.params.push_back(p);
    }
    for (int i = 0; i < n_bool; ++i) {
        IrParam p;
        p.name = "b" + std::to_string(i);
        p.type = Type::Bool;
        fn.params.push_back(p);
    }
    return fn;
}

uint32_t param(Builder& b, uint32_t index) {
    Node n;
    n.op = Op::Param;
    n.index = index;
    return b.add(n);
}
uint32_t input(Builder& b, uint32_t index) {
    Node n;
    n.op = Op::Input;
    n.index = index;
    return b.add(n);
}

size_t count(const Function& fn, Op op) {
    size_t n = 0;
    for (const Node& node : fn.nodes) n += node.op == op;
    return n;
}

// ---- CSE: nodes that differ in anything must stay apart --------------------------------------

TEST(BuilderCse, MergesIdenticalNodes) {  // the control: the table does find equal nodes
    Function fn = makeFn();
    Builder b(fn, true, false);
    const uint32_t x = input(b, 0), y = input(b, 1);
    EXPECT_EQ(input(b, 0), x);
    EXPECT_EQ(b.op(Op::Add, x, y), b.op(Op::Add, x, y));
    EXPECT_EQ(b.constant(0.5), b.constant(0.5));
    EXPECT_EQ(param(b, 1), param(b, 1));
}

TEST(BuilderCse, KeepsApartEachOperand) {
    Function fn = makeFn();
    Builder b(fn, true, false);
    const uint32_t x = input(b, 0), y = input(b, 1), z = input(b, 2);
    const uint32_t c = b.op(Op::Gt, x, y), d = b.op(Op::Gt, y, x);
    EXPECT_NE(b.op(Op::Add, x, y), b.op(Op::Add, z, y)) << "operand a ignored";
    EXPECT_NE(b.op(Op::Add, x, y), b.op(Op::Add, x, z)) << "operand b ignored";
    EXPECT_NE(b.op(Op::Sub, x, y), b.op(Op::Sub, y, x)) << "operand order ignored";
    EXPECT_NE(b.op(Op::Select, c, x, y), b.op(Op::Select, d, x, y)) << "select's a ignored";
    EXPECT_NE(b.op(Op::Select, c, x, y), b.op(Op::Select, c, z, y)) << "select's b ignored";
    EXPECT_NE(b.op(Op::Select, c, x, y), b.op(Op::Select, c, x, z)) << "select's c ignored";
}

TEST(BuilderCse, KeepsApartEachOp) {
    Function fn = makeFn();
    Builder b(fn, true, false);
    const uint32_t x = input(b, 0), y = input(b, 1);
    std::vector<uint32_t> seen;
    for (Op o : {Op::Add, Op::Sub, Op::Mul, Op::Div, Op::Pow, Op::Min, Op::Max, Op::Lt, Op::Le,
                 Op::Gt, Op::Ge, Op::Eq, Op::Ne})
        seen.push_back(b.op(o, x, y));
    for (Op o : {Op::Neg, Op::Sqrt, Op::Exp, Op::Exp2, Op::Log, Op::Log2, Op::Erf, Op::Abs})
        seen.push_back(b.op(o, x));
    for (size_t i = 0; i < seen.size(); ++i)
        for (size_t j = i + 1; j < seen.size(); ++j)
            EXPECT_NE(seen[i], seen[j])
                << opName(fn.nodes[seen[i]].op) << " merged with " << opName(fn.nodes[seen[j]].op);
}

TEST(BuilderCse, KeepsApartConstantsBitForBit) {
    for (Precision prec : {Precision::F32, Precision::F64}) {
        Function fn = makeFn(prec);
        Builder b(fn, true, false);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const double inf = std::numeric_limits<double>::infinity();
        const uint32_t pz = b.constant(0.0), nz = b.constant(-0.0);
        EXPECT_NE(pz, nz) << "0.0 and -0.0 compare equal but are different constants";
        EXPECT_TRUE(std::signbit(fn.nodes[nz].value));
        const uint32_t qn = b.constant(nan);
        for (double v : {0.0, -0.0, 1.0, inf, -inf})
            EXPECT_NE(qn, b.constant(v)) << "NaN merged with " << v;
        EXPECT_TRUE(std::isnan(fn.nodes[qn].value));
        EXPECT_NE(b.constant(1.0), b.constant(1.5));
        // Neighbours in the function's precision stay apart.
        const double one_up = prec == Precision::F32
                                  ? static_cast<double>(std::nextafter(1.0f, 2.0f))
                                  : std::nextafter(1.0, 2.0);
        EXPECT_NE(b.constant(1.0), b.constant(one_up));
    }
}

TEST(BuilderCse, KeepsApartParamAndInputIndices) {
    Function fn = makeFn();
    Builder b(fn, true, false);
    EXPECT_NE(param(b, 0), param(b, 1)) << "lanes of one parameter";
    EXPECT_NE(param(b, 0), param(b, 3)) << "two parameters";
    for (uint32_t i = 0; i < kGeomFloats; ++i)
        for (uint32_t j = i + 1; j < kGeomFloats; ++j) EXPECT_NE(input(b, i), input(b, j));
    EXPECT_NE(param(b, 0), input(b, 0)) << "a param and an input with the same index";
    EXPECT_NE(b.constant(0), input(b, 0));
}

TEST(BuilderCse, KeepsApartBoolAndFloatConstants) {
    Function fn = makeFn();
    Builder b(fn, true, false);
    const uint32_t f = b.constant(1.0);
    Node t;
    t.op = Op::Const;
    t.value = 1.0;
    t.is_bool = true;
    const uint32_t bt = b.add(t);
    EXPECT_NE(f, bt) << "true and 1.0 merged";
    EXPECT_TRUE(fn.nodes[bt].is_bool);
    EXPECT_FALSE(fn.nodes[f].is_bool);
}

// The CSE pass on a function built without CSE: every pair above, through rebuild(), checked
// by value. A pass that merges select(c, x, y) with select(c, x, z) returns x's lane twice.
TEST(PassCse, KeepsApartWhatDiffersAndPreservesValues) {
    Function fn = makeFn(Precision::F32, 3, 1);
    Builder b(fn, false, false);
    const uint32_t x = input(b, 0), y = input(b, 1), z = input(b, 2);
    const uint32_t on = param(b, 9);  // b0
    const uint32_t pz = b.constant(0.0), nz = b.constant(-0.0);
    const uint32_t one_f = b.constant(1.0);
    Node t;
    t.op = Op::Const;
    t.value = 1.0;
    t.is_bool = true;
    const uint32_t one_b = b.add(t);
    fn.outputs = {
        b.op(Op::Select, on, pz, x),    // 0: the model `off ? 0 : tint`, three lanes
        b.op(Op::Select, on, pz, y),    // 1
        b.op(Op::Select, on, pz, z),    // 2
        b.op(Op::Div, one_f, pz),       // 3: +Inf
        b.op(Op::Div, one_f, nz),       // 4: -Inf (merging the zeros gives +Inf)
        b.op(Op::Sub, x, y),            // 5
        b.op(Op::Sub, y, x),            // 6
        b.op(Op::Add, param(b, 0), x),  // 7
        b.op(Op::Add, param(b, 3), x),  // 8
        b.op(Op::Select, one_b, x, y),  // 9
        b.op(Op::Mul, one_f, y),        // 10
        b.op(Op::Add, x, x),            // 11, and twice more: these merge
        b.op(Op::Add, x, x),            // 12
    };
    const size_t before = fn.nodes.size();
    const Function cse = eliminateCommonSubexpressions(fn);
    EXPECT_EQ(cse.nodes.size(), before - 1) << "exactly one duplicate (x + x)\n" << printIr(cse);
    EXPECT_EQ(cse.outputs[11], cse.outputs[12]);
    IrInputs in;
    in.v[0] = 0.25;
    in.v[1] = 0.5;
    in.v[2] = 0.75;
    std::vector<double> params(12, 0.0);
    params[0] = 2;
    params[3] = 3;
    for (double on_value : {0.0, 1.0}) {
        params[9] = on_value;
        const std::vector<float> want = evalFunction<float>(fn, params, in);
        const std::vector<float> got = evalFunction<float>(cse, params, in);
        ASSERT_EQ(want.size(), got.size());
        for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(got[i], want[i]) << "output " << i;
    }
    // And the values themselves, written out (on = 0): the three lanes stay distinct.
    params[9] = 0;
    const std::vector<float> got = evalFunction<float>(cse, params, in);
    EXPECT_EQ(got[0], 0.25f);
    EXPECT_EQ(got[1], 0.5f);
    EXPECT_EQ(got[2], 0.75f);
    EXPECT_EQ(got[3], std::numeric_limits<float>::infinity());
    EXPECT_EQ(got[4], -std::numeric_limits<float>::infinity());
    EXPECT_EQ(got[5], -0.25f);
    EXPECT_EQ(got[6], 0.25f);
    EXPECT_EQ(got[7], 2.25f);
    EXPECT_EQ(got[8], 3.25f);
    EXPECT_EQ(got[9], 0.25f);
}

// End to end: `off ? 0 : tint` through the whole pipeline keeps three distinct channels.
TEST(PassCse, SelectOfRgbKeepsItsChannels) {
    auto p = loadProgramFromText("sel.facet",
                                 "model m { param off: bool = false\n"
                                 "  param tint: rgb in [0, 1] = (0.2, 0.5, 0.7)\n"
                                 "  brdf = off ? 0 : tint }");
    for (Precision prec : {Precision::F32, Precision::F64}) {
        const Function fn = optimize(lowerModel(*p->models.at("m"), prec));
        IrInputs in;  // N = L = V = z: above the horizon
        std::vector<double> params = test::defaultParams(fn);
        const std::vector<double> got = evalFunction<double>(fn, params, in);
        ASSERT_EQ(got.size(), 3u);
        EXPECT_EQ(got[0], 0.2) << printIr(fn);  // the parameter values, passed in double
        EXPECT_EQ(got[1], 0.5) << printIr(fn);
        EXPECT_EQ(got[2], 0.7) << printIr(fn);
        params[0] = 1;  // off
        for (double v : evalFunction<double>(fn, params, in)) EXPECT_EQ(v, 0.0);
    }
}

// ---- Folding: in the function's precision, exact identities only --------------------------

// ((0.1 + 0.2) * 0.3 + 0.7) / 0.9 - 0.11: five operations. Folded in float (each step rounded
// to float) it is not the double evaluation of the same float-rounded constants rounded once
// at the end, nor the double evaluation of the decimal constants: the test checks that the
// three differ, so that it can tell which one the folder did.
TEST(BuilderFold, ChainRoundsEachStepInTheFunctionsPrecision) {
    const float a = 0.1f, b = 0.2f, c = 0.3f, d = 0.7f, e = 0.9f, f = 0.11f;
    const float in_float = ((a + b) * c + d) / e - f;
    const double float_inputs_in_double =
        ((double(a) + double(b)) * double(c) + double(d)) / double(e) - double(f);
    const double in_double = ((0.1 + 0.2) * 0.3 + 0.7) / 0.9 - 0.11;
    ASSERT_NE(in_float, static_cast<float>(float_inputs_in_double)) << "the chain cannot tell";
    ASSERT_NE(static_cast<double>(in_float), in_double);
    const std::string text = "model m { brdf = NoL * (((0.1 + 0.2) * 0.3 + 0.7) / 0.9 - 0.11) }";
    auto p = loadProgramFromText("fold.facet", text);
    for (Precision prec : {Precision::F32, Precision::F64}) {
        const Function fn = optimize(lowerModel(*p->models.at("m"), prec));
        const double want = prec == Precision::F32 ? static_cast<double>(in_float) : in_double;
        bool found = false;
        for (const Node& n : fn.nodes) found |= n.op == Op::Const && !n.is_bool && n.value == want;
        EXPECT_TRUE(found) << (prec == Precision::F32 ? "f32" : "f64") << " wants " << want << "\n"
                           << printIr(fn);
        EXPECT_EQ(count(fn, Op::Div), 0u) << printIr(fn);
    }
    // The Builder alone, node by node, in float: each fold is the float operation.
    Function fn = makeFn();
    Builder bf(fn, false, true);
    const uint32_t s = bf.op(Op::Add, bf.constant(0.1), bf.constant(0.2));
    const uint32_t m = bf.op(Op::Mul, s, bf.constant(0.3));
    const uint32_t q = bf.op(Op::Div, bf.op(Op::Add, m, bf.constant(0.7)), bf.constant(0.9));
    const uint32_t r = bf.op(Op::Sub, q, bf.constant(0.11));
    ASSERT_EQ(fn.nodes[r].op, Op::Const);
    EXPECT_EQ(fn.nodes[r].value, static_cast<double>(in_float));
}

// What the F32 function folds a chain of constants to has the float error of every step, not one
// rounding: the F64 function's folded constant carries a bound on it (fold_err) that the error
// analysis uses. Here the chain of ChainRoundsEachStepInTheFunctionsPrecision and the Lambert
// factor 0.45 / PI (examples/gallery.facet's lambert_albedo, whose green channel was 1 ulp off
// against a bound of 0.6 ulp): the float fold, computed here with float arithmetic, lies within
// fold_err of the double fold, and fold_err is not loose (at most 8 half-ulps of the result).
TEST(BuilderFold, TheDoubleFoldBoundsWhatTheFloatFoldLost) {
    struct Case {
        const char* text;
        double float_fold;
    };
    const float a = 0.1f, b = 0.2f, c = 0.3f, d = 0.7f, e = 0.9f, f = 0.11f;
    const float pi = 3.14159265358979323846f;
    const Case cases[] = {
        {"((0.1 + 0.2) * 0.3 + 0.7) / 0.9 - 0.11", ((a + b) * c + d) / e - f},
        {"0.45 / PI", 0.45f / pi},
        {"sqrt(0.45 / PI) * 3 - 0.5", std::sqrt(0.45f / pi) * 3.0f - 0.5f},
    };
    for (const Case& k : cases) {
        auto p = loadProgramFromText("fold.facet",
                                     std::string("model m { brdf = NoL * (") + k.text + ") }");
        const Function fn = optimize(lowerModel(*p->models.at("m"), Precision::F64));
        const Node* folded = nullptr;
        for (const Node& n : fn.nodes)
            if (n.op == Op::Const && !n.is_bool && n.fold_err >= 0) folded = &n;
        ASSERT_NE(folded, nullptr) << k.text << "\n" << printIr(fn);
        const double lost = std::fabs(k.float_fold - folded->value);
        EXPECT_LE(lost, folded->fold_err) << k.text;
        const float fv = static_cast<float>(folded->value);
        const double half_ulp = 0.5 * (double(std::nextafter(fv, 2 * fv)) - double(fv));
        EXPECT_LE(folded->fold_err, 8 * half_ulp) << k.text;
        EXPECT_GT(lost, 0.0) << k.text << ": the case cannot tell";
    }
}

TEST(BuilderFold, ConstantsAreRoundedToTheFunctionsPrecision) {
    Function f32 = makeFn(Precision::F32), f64 = makeFn(Precision::F64);
    Builder b32(f32, false, false), b64(f64, false, false);
    EXPECT_EQ(f32.nodes[b32.constant(0.1)].value, static_cast<double>(0.1f));
    EXPECT_EQ(f64.nodes[b64.constant(0.1)].value, 0.1);
    Node n;
    n.op = Op::Const;
    n.value = 0.1;
    EXPECT_EQ(f32.nodes[b32.add(n)].value, static_cast<double>(0.1f)) << "add() rounds too";
}

TEST(BuilderFold, OnlyExactIdentitiesAreApplied) {
    Function fn = makeFn();
    Builder b(fn, false, true);
    const uint32_t x = input(b, 0);
    const uint32_t zero = b.constant(0), nzero = b.constant(-0.0), one = b.constant(1),
                   mone = b.constant(-1);
    // The exact ones: x * 1, 1 * x, x / 1, x - 0, -(-x).
    EXPECT_EQ(b.op(Op::Mul, x, one), x);
    EXPECT_EQ(b.op(Op::Mul, one, x), x);
    EXPECT_EQ(b.op(Op::Div, x, one), x);
    EXPECT_EQ(b.op(Op::Sub, x, zero), x);
    EXPECT_EQ(b.op(Op::Neg, b.op(Op::Neg, x)), x);
    // Not identities for every x: x + 0 is +0 at x = -0; x - (-0) is x + 0; x * 0 is NaN at
    // x = Inf and -0 at x < 0; 0 / x, x / x, x - x are NaN at 0 or Inf; x * -1 is -x but a
    // different node; 0 * x likewise; 1 / (1 / x) rounds.
    for (uint32_t r : {b.op(Op::Add, x, zero), b.op(Op::Add, zero, x), b.op(Op::Sub, x, nzero),
                       b.op(Op::Mul, x, zero), b.op(Op::Mul, zero, x), b.op(Op::Div, zero, x),
                       b.op(Op::Div, x, x), b.op(Op::Sub, x, x), b.op(Op::Mul, x, mone),
                       b.op(Op::Div, one, b.op(Op::Div, one, x)), b.op(Op::Mul, x, nzero)}) {
        EXPECT_NE(r, x);
        EXPECT_NE(fn.nodes[r].op, Op::Const) << printIr(fn);
    }
}

TEST(BuilderFold, SelectOnAConstantPicksTheRightBranch) {
    Function fn = makeFn();
    Builder b(fn, false, true);
    const uint32_t x = input(b, 0), y = input(b, 1);
    const uint32_t t = b.op(Op::Lt, b.constant(1), b.constant(2));
    const uint32_t f = b.op(Op::Lt, b.constant(2), b.constant(1));
    ASSERT_EQ(fn.nodes[t].op, Op::Const);
    ASSERT_EQ(fn.nodes[f].op, Op::Const);
    EXPECT_TRUE(fn.nodes[t].is_bool);
    EXPECT_EQ(fn.nodes[t].value, 1.0);
    EXPECT_EQ(fn.nodes[f].value, 0.0);
    EXPECT_EQ(b.op(Op::Select, t, x, y), x);
    EXPECT_EQ(b.op(Op::Select, f, x, y), y);
    EXPECT_EQ(b.op(Op::Select, b.op(Op::Not, t), x, y), y);
    // A select on a non-constant condition stays.
    const uint32_t c = b.op(Op::Gt, x, y);
    EXPECT_EQ(fn.nodes[b.op(Op::Select, c, x, y)].op, Op::Select);
}

TEST(BuilderFold, ComparisonsWithNanFoldAsIeee) {
    Function fn = makeFn();
    Builder b(fn, false, true);
    const uint32_t nan = b.constant(std::numeric_limits<double>::quiet_NaN());
    const uint32_t one = b.constant(1);
    // Every ordered comparison with NaN is false; != is true (IEEE 754, 5.11).
    struct Case {
        Op op;
        double want;
    };
    for (Case c : {Case{Op::Lt, 0}, Case{Op::Le, 0}, Case{Op::Gt, 0}, Case{Op::Ge, 0},
                   Case{Op::Eq, 0}, Case{Op::Ne, 1}}) {
        const uint32_t r = b.op(c.op, nan, one);
        ASSERT_EQ(fn.nodes[r].op, Op::Const) << opName(c.op);
        EXPECT_EQ(fn.nodes[r].value, c.want) << opName(c.op);
        EXPECT_TRUE(fn.nodes[r].is_bool);
    }
    // Arithmetic on NaN is not folded (no literal spells NaN): the operation stays.
    EXPECT_EQ(fn.nodes[b.op(Op::Add, nan, one)].op, Op::Add);
}

TEST(BuilderFold, FoldsWithTheLanguagesPowAndMinMax) {
    Function fn = makeFn();
    Builder b(fn, false, true);
    auto folded = [&](uint32_t i) {
        EXPECT_EQ(fn.nodes[i].op, Op::Const) << printIr(fn);
        return fn.nodes[i].value;
    };
    EXPECT_EQ(folded(b.op(Op::Pow, b.constant(0), b.constant(0))), 1.0);  // pow(0, 0) = 1
    EXPECT_EQ(folded(b.op(Op::Pow, b.constant(0), b.constant(2.5))), 0.0);
    EXPECT_EQ(folded(b.op(Op::Pow, b.constant(2), b.constant(0.5))),
              static_cast<double>(std::pow(2.0f, 0.5f)));
    // pow(-2, 2) is NaN in the language (x < 0): not folded to 4.
    EXPECT_EQ(fn.nodes[b.op(Op::Pow, b.constant(-2), b.constant(2))].op, Op::Pow);
    EXPECT_EQ(folded(b.op(Op::Min, b.constant(3), b.constant(-1))), -1.0);
    EXPECT_EQ(folded(b.op(Op::Max, b.constant(3), b.constant(-1))), 3.0);
    EXPECT_EQ(folded(b.op(Op::Sub, b.constant(1), b.constant(3))), -2.0);
    EXPECT_EQ(folded(b.op(Op::Div, b.constant(3), b.constant(4))), 0.75);
}

// ---- Integer powers: x^k as the multiplications the pass documents -------------------------

/// The exponent of x that node i computes, following Mul (adds) and 1 / r (negates), or a
/// sentinel where the node is something else. Independent of the pass: it reads the result.
long exponentOf(const Function& fn, uint32_t i, uint32_t x, bool* ok) {
    const Node& n = fn.nodes[i];
    if (i == x) return 1;
    if (n.op == Op::Const && n.value == 1) return 0;
    if (n.op == Op::Mul) return exponentOf(fn, n.a, x, ok) + exponentOf(fn, n.b, x, ok);
    if (n.op == Op::Div && fn.nodes[n.a].op == Op::Const && fn.nodes[n.a].value == 1)
        return -exponentOf(fn, n.b, x, ok);
    *ok = false;
    return 0;
}

/// x^k by binary powering, low bit first (passes.h): squares s_0 = x, s_{i+1} = s_i s_i,
/// result = the product of the s_i of k's set bits, multiplied in from the lowest; k < 0 is
/// 1 / x^|k|. Written here from the comment, in T.
template <typename T>
T binaryPower(T x, long k) {
    const long m = k < 0 ? -k : k;
    if (m == 0) return T(1);
    std::vector<T> squares{x};
    for (long bit = 2; bit <= m; bit *= 2) squares.push_back(squares.back() * squares.back());
    bool first = true;
    T r = T(0);
    for (size_t i = 0; i < squares.size(); ++i)
        if ((m >> i) & 1) {
            r = first ? squares[i] : r * squares[i];
            first = false;
        }
    return k < 0 ? T(1) / r : r;
}

int bitLength(long m) {
    int n = 0;
    while (m > 0) ++n, m >>= 1;
    return n;
}
int popCount(long m) {
    int n = 0;
    for (; m > 0; m >>= 1) n += m & 1;
    return n;
}

template <typename T>
void checkPowers(Precision prec) {
    const T u = std::numeric_limits<T>::epsilon() / 2;
    for (long k = -64; k <= 64; ++k) {
        Function fn = makeFn(prec, 0, 0);
        Builder b(fn, false, false);
        const uint32_t x = input(b, 0);
        fn.outputs = {b.op(Op::Pow, x, b.constant(static_cast<double>(k)))};
        const Function low = lowerIntegerPowers(fn);
        ASSERT_EQ(count(low, Op::Pow), 0u) << "k = " << k << "\n" << printIr(low);
        const long m = k < 0 ? -k : k;
        // The shape: floor(log2 m) squarings and popcount(m) - 1 products, one division for
        // k < 0, and nothing else (k = 0: the constant 1).
        const size_t muls = m == 0 ? 0 : static_cast<size_t>(bitLength(m) - 1 + popCount(m) - 1);
        EXPECT_EQ(count(low, Op::Mul), muls) << "k = " << k << "\n" << printIr(low);
        EXPECT_EQ(count(low, Op::Div), k < 0 ? 1u : 0u) << "k = " << k;
        bool ok = true;
        const uint32_t out = low.outputs[0];
        const long e = m == 0
                           ? (low.nodes[out].op == Op::Const && low.nodes[out].value == 1 ? 0 : 99)
                           : exponentOf(low, out, 0, &ok);
        EXPECT_TRUE(ok) << "k = " << k << ": not a product of x\n" << printIr(low);
        EXPECT_EQ(e, k) << printIr(low);
        // The value, bit for bit, against the multiplications in the documented order; and
        // against powl within the bound of the rounding: squaring doubles a relative error, so
        // x^m from binary powering is within (2m - 1) u of the exact power (first order).
        for (T xv : {T(1.1), T(0.9), T(-1.3), T(3.7), T(0.01)}) {
            IrInputs in;
            in.v[0] = static_cast<double>(xv);
            const T got = evalFunction<T>(low, {}, in)[0];
            EXPECT_EQ(got, binaryPower<T>(xv, k)) << "x = " << xv << ", k = " << k;
            const long double exact = std::pow(static_cast<long double>(xv), k);
            // Skip where x^|k| (and so a square or product on the way) over- or underflows
            // T's normal range (x = 0.01, 3.7 at large |k|): no relative bound holds there.
            const long double xm = std::pow(std::fabs(static_cast<long double>(xv)), m);
            if (xm > std::numeric_limits<T>::max() || xm < std::numeric_limits<T>::min() ||
                std::fabs(exact) > std::numeric_limits<T>::max() ||
                std::fabs(exact) < std::numeric_limits<T>::min())
                continue;
            const long double tol = (2.0L * m + 1) * u * std::fabs(exact);
            EXPECT_LE(std::fabs(static_cast<long double>(got) - exact), tol)
                << "x = " << xv << ", k = " << k;
        }
    }
}

TEST(PassIntegerPowers, EveryExponentFromMinus64To64InFloat) {
    checkPowers<float>(Precision::F32);
}
TEST(PassIntegerPowers, EveryExponentFromMinus64To64InDouble) {
    checkPowers<double>(Precision::F64);
}

TEST(PassIntegerPowers, LeavesOtherExponentsAlone) {
    for (double k : {65.0, -65.0, 2.5, -0.5, 64.5, 1e10}) {
        Function fn = makeFn(Precision::F32, 1, 0);
        Builder b(fn, false, false);
        fn.outputs = {b.op(Op::Pow, input(b, 0), b.constant(k)),
                      b.op(Op::Pow, input(b, 1), param(b, 0))};  // a non-constant exponent
        const Function low = lowerIntegerPowers(fn);
        EXPECT_EQ(count(low, Op::Pow), 2u) << "k = " << k;
        EXPECT_EQ(count(low, Op::Mul), 0u) << "k = " << k;
    }
    // -0 is the integer 0: x^-0 = 1.
    Function fn = makeFn(Precision::F32, 0, 0);
    Builder b(fn, false, false);
    fn.outputs = {b.op(Op::Pow, input(b, 0), b.constant(-0.0))};
    const Function low = lowerIntegerPowers(fn);
    EXPECT_EQ(low.nodes[low.outputs[0]].op, Op::Const);
    EXPECT_EQ(low.nodes[low.outputs[0]].value, 1.0);
}

// ---- Dead-code elimination: the guard and the outputs stay, only the dead goes ------------

TEST(PassDce, KeepsGuardAndOutputsAndDropsOnlyDeadNodes) {
    Function fn = makeFn(Precision::F32, 1, 0);
    Builder b(fn, false, false);
    const uint32_t x = input(b, 0);
    const uint32_t dead1 = b.op(Op::Sqrt, input(b, 11));  // dead, with its input
    const uint32_t y = input(b, 4);                       // read by the guard only
    const uint32_t z = input(b, 8);                       // read as a select's c only
    const uint32_t k = param(b, 0);
    const uint32_t dead2 = b.op(Op::Add, x, k);  // dead
    const uint32_t cond = b.op(Op::Gt, x, b.constant(0.5));
    const uint32_t sel = b.op(Op::Select, cond, b.op(Op::Mul, x, k), z);
    fn.guard = b.op(Op::Gt, y, b.constant(0));
    const uint32_t dead3 = b.op(Op::Mul, sel, sel);  // dead, after the live ones
    fn.outputs = {sel, x};
    (void)dead1;
    (void)dead2;
    (void)dead3;
    const Function d = eliminateDeadCode(fn);
    // Live: x, y, z, k, 0.5, 0, cond, x*k, sel, guard: 10 of 14 nodes.
    EXPECT_EQ(d.nodes.size(), 10u) << printIr(d);
    EXPECT_EQ(count(d, Op::Sqrt), 0u);
    EXPECT_EQ(count(d, Op::Add), 0u);
    EXPECT_EQ(count(d, Op::Mul), 1u);
    ASSERT_NE(d.guard, kNone);
    EXPECT_EQ(d.nodes[d.guard].op, Op::Gt);
    const std::vector<bool> used = d.input_used();
    EXPECT_TRUE(used[0]);
    EXPECT_TRUE(used[4]) << "the guard's input was dropped";
    EXPECT_TRUE(used[8]) << "the select's c was dropped";
    EXPECT_FALSE(used[11]);
    // Topological order kept: every operand precedes its user.
    for (size_t i = 0; i < d.nodes.size(); ++i)
        for (uint32_t o : {d.nodes[i].a, d.nodes[i].b, d.nodes[i].c})
            if (o != kNone) {
                EXPECT_LT(o, i);
            }
    // The same values, guard true and false, both select branches.
    for (double xv : {0.25, 0.75})
        for (double yv : {-1.0, 1.0}) {
            IrInputs in;
            in.v[0] = xv;
            in.v[4] = yv;
            in.v[8] = 0.125;
            const std::vector<double> params = {3, 0, 0};
            EXPECT_EQ(evalFunction<float>(d, params, in), evalFunction<float>(fn, params, in));
            const std::vector<float> got = evalFunction<float>(d, params, in);
            // Written out: guard y > 0; sel = x > 0.5 ? 3x : 0.125; outputs (sel, x).
            const float want_sel = yv > 0 ? (xv > 0.5 ? float(3 * xv) : 0.125f) : 0.0f;
            EXPECT_EQ(got[0], want_sel);
            EXPECT_EQ(got[1], yv > 0 ? float(xv) : 0.0f);
        }
}

// ---- Parameter specialization ---------------------------------------------------------------

TEST(PassSpecialize, BakesEachLaneOfEachParameter) {
    auto p = loadProgramFromText("spec.facet",
                                 "model m { param k: float in [0, 10] = 2\n"
                                 "  param c: rgb in [0, 1] = (0.5, 0.5, 0.5)\n"
                                 "  param on: bool = true\n"
                                 "  brdf = on ? c * k * NoL : c }");
    for (Precision prec : {Precision::F32, Precision::F64}) {
        const Function fn = lowerModel(*p->models.at("m"), prec);
        ASSERT_EQ(fn.params.size(), 3u);
        for (double on : {0.0, 1.0}) {
            // param * 3 + lane: k, -, -, c.r, c.g, c.b, on, -, -
            const std::vector<double> values = {3, 0, 0, 0.125, 0.25, 0.375, on, 0, 0};
            const Function s = specializeParams(fn, values);
            EXPECT_TRUE(s.params.empty());
            EXPECT_EQ(count(s, Op::Param), 0u);
            bool found_bool = false;
            for (const Node& n : s.nodes)
                found_bool |= n.op == Op::Const && n.value == on && n.is_bool;
            EXPECT_TRUE(found_bool) << "the bool parameter is no bool constant\n" << printIr(s);
            const Function o = optimize(s);
            EXPECT_EQ(count(o, Op::Select), 0u) << "a constant condition is folded\n" << printIr(o);
            IrInputs in;
            in.v[2] = 1;                   // N = z
            in.v[3] = 0.6, in.v[5] = 0.8;  // L: NoL = 0.8
            in.v[8] = 1;                   // V = z
            for (const Function* f : {&s, &o}) {
                const std::vector<double> got = evalFunction<double>(*f, {}, in);
                ASSERT_EQ(got.size(), 3u);
                const double c[3] = {0.125, 0.25, 0.375};
                for (int lane = 0; lane < 3; ++lane) {
                    const double nol = roundTo(prec, 0.8);  // NoL = 0 * 0.6 + 0 * 0 + 1 * 0.8
                    const double want = on != 0 ? c[lane] * 3 * nol : c[lane];
                    EXPECT_NEAR(got[lane], want, 4e-7 * want) << "lane " << lane << " on " << on;
                }
            }
        }
    }
}

}  // namespace
}  // namespace facet
