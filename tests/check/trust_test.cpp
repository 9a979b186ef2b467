// Issue 13, "Trust": the derived error bound rejects. (1) evaluateWithBounds against errors
// derived by hand for expressions built with the Builder: the bound covers the true float
// error (float evaluation against long double, here) and is within a stated factor of the
// worst case, so a bound made 10x looser fails. (2) For transcendental models, an error injected
// just above a pair's allowance (CheckOptions::test_perturb) fails that pair, just below passes,
// for vulkan-cpu, cpu-reference and vulkan-reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>

#include "facet/runtime/check.h"
#include "facet/runtime/judge.h"

namespace facet::rt {
namespace {

// ---- (1) evaluateWithBounds on hand-derivable expressions -------------------------------

/// One ulp of a float magnitude, written here independently of judge.h's ulpOf: 2^(e - 23)
/// for a normal float of exponent e, 2^-149 below 2^-126.
long double ulpF(long double v) {
    v = std::fabs(v);
    if (v < 0x1p-126L) return 0x1p-149L;
    int e = 0;
    std::frexp(static_cast<double>(static_cast<float>(v)), &e);  // v in [2^(e-1), 2^e)
    return std::ldexp(1.0L, e - 1 - 23);
}

struct Expr {
    Function fn;
    Builder b{fn, false, false};
    Expr() {
        fn.name = "expr";
        fn.precision = Precision::F64;
    }
    uint32_t in(uint32_t k) {
        Node n;
        n.op = Op::Input;
        n.index = k;
        return b.add(n);
    }
    LaneBounds bounds(const float record[12], uint32_t out) {
        fn.outputs = {out};
        const std::vector<const UlpTable*> tables = {&glibcUlps(), &lavapipeUlps()};
        LaneBounds lb;
        evaluateWithBounds(fn, record, tables, &lb);
        return lb;
    }
};

uint32_t leftToRightSum(Expr& e, int n) {
    uint32_t s = e.in(0);
    for (int k = 1; k < n; ++k) s = e.b.op(Op::Add, s, e.in(static_cast<uint32_t>(k)));
    return s;
}

// Recursive summation of n floats: each + rounds by at most half an ulp of its result, so to
// first order |float sum - exact sum| <= W = sum_k ulp(S_k) / 2 over the partial sums S_k
// (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., sec. 4.2). With 1 followed
// by eleven 2^-24, every addition is a tie that rounds to even (back to 1): the float sum is 1
// and the error is exactly 11 * 2^-24 = W, so W is attained and the bound can be no smaller.
TEST(Bounds, SumOfTiesAttainsTheBound) {
    Expr e;
    const uint32_t s = leftToRightSum(e, 12);
    float rec[12];
    rec[0] = 1;
    for (int k = 1; k < 12; ++k) rec[k] = 0x1p-24f;
    volatile float f = rec[0];
    long double exact = rec[0];
    for (int k = 1; k < 12; ++k) f = f + rec[k], exact += rec[k];
    const long double true_err = std::fabs(static_cast<long double>(f) - exact);
    ASSERT_EQ(true_err, 11 * 0x1p-24L);  // every step a tie to even
    const LaneBounds lb = e.bounds(rec, s);
    for (int t = 0; t < 2; ++t) {  // no transcendental: both tables give the same bound
        EXPECT_GE(lb.bound[t][0], true_err) << t;
        EXPECT_LE(lb.bound[t][0], 1.25 * true_err) << t;  // the worst case, attained
        EXPECT_FALSE(lb.unstable[t]);
    }
    EXPECT_DOUBLE_EQ(lb.value[0], 1 + 11 * 0x1p-24);
}

// An unstable select: (x * y < z) ? 1 : 5 with x = y = 1 + 2^-23, z = 1 + 2^-22. The exact
// product 1 + 2^-22 + 2^-46 exceeds z by 2^-46, less than the product's rounding bound (half
// an ulp, 2^-23 / 2), so a float evaluation may take either branch (this one's product rounds
// to z exactly): the bound must cover the jump |1 - 5| = 4 between the branches, whose own
// errors are 0. Taking the branch's error alone would give 0.
TEST(Bounds, AnUnstableSelectCoversTheJumpBetweenItsBranches) {
    Expr e;
    const uint32_t cond = e.b.op(Op::Lt, e.b.op(Op::Mul, e.in(0), e.in(1)), e.in(2));
    const uint32_t r = e.b.op(Op::Select, cond, e.in(3), e.in(4));
    const float x = 1 + 0x1p-23f;
    float rec[12] = {x, x, 1 + 0x1p-22f, 1, 5};
    ASSERT_EQ(x * x, 1 + 0x1p-22f);  // the float product is z: the float comparison is false
    const LaneBounds lb = e.bounds(rec, r);
    for (int t = 0; t < 2; ++t) {
        EXPECT_TRUE(lb.unstable[t]) << t;
        EXPECT_GE(lb.bound[t][0], 4.0) << t;
        EXPECT_LE(lb.bound[t][0], 4.0 * (1 + 1e-12)) << t;
    }
    // Far from the edge (z = 2) the select is stable and the taken branch's error, 0, is all.
    rec[2] = 2;
    const LaneBounds far = e.bounds(rec, r);
    EXPECT_FALSE(far.unstable[0]);
    EXPECT_EQ(far.bound[0][0], 0.0);
}

// Random positive terms: the bound is within 1% of W (the first-order worst case written
// above) and never below the true error of a float evaluation.
TEST(Bounds, SumOfRandomTermsIsWithinOnePercentOfTheWorstCase) {
    Expr e;
    const uint32_t s = leftToRightSum(e, 12);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.5f, 2.0f);
    for (int trial = 0; trial < 2000; ++trial) {
        float rec[12];
        for (float& x : rec) x = u(rng);
        volatile float f = rec[0];
        long double exact = rec[0], w = 0;
        for (int k = 1; k < 12; ++k) {
            f = f + rec[k];
            exact += rec[k];  // exact: 12 floats of [0.5, 2) fit in 64 bits of mantissa
            w += ulpF(exact) / 2;
        }
        const LaneBounds lb = e.bounds(rec, s);
        ASSERT_GE(lb.bound[0][0], std::fabs(static_cast<long double>(f) - exact)) << trial;
        ASSERT_GE(lb.bound[0][0], 0.99 * w) << trial;
        ASSERT_LE(lb.bound[0][0], 1.01 * w) << trial;
    }
}

// exp of an exact input: the only error is the implementation's, the table's ulps of the
// result (glibc: 1 ulp; lavapipe: 64 ulp, plus 2^-126 for its flush of subnormal results).
// The bound is that, exactly (factor 1): looser fails. glibc's expf is within it everywhere.
TEST(Bounds, ExpOfAnInputIsTheTablesUlps) {
    Expr e;
    const uint32_t r = e.b.op(Op::Exp, e.in(0));
    for (float x = -100; x <= 88; x += 0.37f) {
        float rec[12] = {x};
        const long double exact = std::exp(static_cast<long double>(x));
        const LaneBounds lb = e.bounds(rec, r);
        const long double glibc = ulpF(exact), lavapipe = 64 * ulpF(exact) + 0x1p-126L;
        EXPECT_NEAR(lb.bound[0][0], glibc, 1e-9 * glibc) << x;
        EXPECT_NEAR(lb.bound[1][0], lavapipe, 1e-9 * lavapipe) << x;
        EXPECT_LE(std::fabs(std::exp(x) - exact), lb.bound[0][0]) << x;
    }
}

// exp(a * b): the product rounds by at most ulp(p)/2, which exp amplifies by e^p (to first
// order: d exp(p) = e^p dp), plus exp's own error. Hand bound:
//   e^p * ulp(p) / 2 + table ulps * ulp(e^p) (+ 2^-126 under lavapipe).
// Within 0.1% of it, and the float evaluation (glibc's expf of the rounded product) is within
// the glibc bound. At p near 80 the propagated term is 2^17 ulp of the result.
TEST(Bounds, ExpOfAProductPropagatesTheProductsRounding) {
    Expr e;
    const uint32_t r = e.b.op(Op::Exp, e.b.op(Op::Mul, e.in(0), e.in(1)));
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-9.0f, 9.0f);
    for (int trial = 0; trial < 2000; ++trial) {
        float rec[12] = {u(rng), u(rng)};
        const long double p = static_cast<long double>(rec[0]) * rec[1], ep = std::exp(p);
        const long double prop = ep * ulpF(p) / 2;
        const long double hand[2] = {prop + ulpF(ep), prop + 64 * ulpF(ep) + 0x1p-126L};
        const LaneBounds lb = e.bounds(rec, r);
        for (int t = 0; t < 2; ++t) {
            ASSERT_GE(lb.bound[t][0], 0.999 * hand[t]) << trial;
            ASSERT_LE(lb.bound[t][0], 1.001 * hand[t]) << trial;
        }
        volatile float prod = rec[0] * rec[1];
        ASSERT_LE(std::fabs(std::exp(static_cast<float>(prod)) - ep), lb.bound[0][0]) << trial;
    }
}

// (x / y) * z: three relative errors of at most u = 2^-24 each... of which x, y, z are exact:
// |float - exact| <= |r| * (ulp(q)/2 / |q| + ulp(r)/2 / |r|) to first order, q = x / y.
TEST(Bounds, QuotientTimesFactorAddsRelativeErrors) {
    Expr e;
    const uint32_t r = e.b.op(Op::Mul, e.b.op(Op::Div, e.in(0), e.in(1)), e.in(2));
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.1f, 10.0f);
    for (int trial = 0; trial < 2000; ++trial) {
        float rec[12] = {u(rng), u(rng), u(rng)};
        const long double q = static_cast<long double>(rec[0]) / rec[1], v = q * rec[2];
        const long double hand = std::fabs(v) * (ulpF(q) / 2 / q) + ulpF(v) / 2;
        const LaneBounds lb = e.bounds(rec, r);
        ASSERT_GE(lb.bound[0][0], 0.999 * hand) << trial;
        ASSERT_LE(lb.bound[0][0], 1.001 * hand) << trial;
        volatile float fq = rec[0] / rec[1];
        volatile float fr = fq * rec[2];
        ASSERT_LE(std::fabs(fr - v), lb.bound[0][0]) << trial;
    }
}

// The closed-form spreads of exp, exp2, log, log2 and pow with an exact exponent
// (facet_bounds.h, each derived in its comment) against the exact spread over [x - ea, x + ea]:
// the larger distance of f at the interval's two ends from f(x) (each f is monotone there),
// computed here in long double from the C library's expl, exp2l, logl, log2l and powl. They
// must never be below it (they are bounds), and above it by no more than the second order
// their derivations drop: with ea (exp, exp2) or ea / x (log, log2), and |y - 1| ea / x (pow),
// at most 1e-3 here, within 0.25 %. The long double spread itself is good to about 1e-10
// relative here, far inside both margins. Where a closed form's conditions fail (a wide
// interval, a value or a bound that underflows) the bound is the corners', bit for bit.
TEST(Bounds, ClosedFormSpreadsBoundTheExactSpreadToSecondOrder) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> unit(0, 1);
    auto spread = [](long double (*f)(long double), long double x, long double ea) {
        const long double r = f(x);
        return std::max(std::fabs(f(x - ea) - r), std::fabs(f(x + ea) - r));
    };
    // Below 2^-1000 the closed forms give way to the corners (their bound would be subnormal),
    // which this test does not judge.
    auto expect = [](double bound, long double exact, const char* what, double x, double ea) {
        if (exact < 0x1p-1000L) return;
        ASSERT_GE(bound, static_cast<double>(exact) * (1 - 1e-9))
            << what << " x " << x << " ea " << ea;
        ASSERT_LE(bound, static_cast<double>(exact) * 1.0025) << what << " x " << x << " ea " << ea;
    };
    for (int trial = 0; trial < 20000; ++trial) {
        // exp and exp2 at x in [-60, 60], ea in [1e-7, 1e-3]
        const double xe = -60 + 120 * unit(rng), ee = std::pow(10.0, -7 + 4 * unit(rng));
        expect(errb::spreadExp(xe, ee, std::exp(xe)),
               spread([](long double v) { return expl(v); }, xe, ee), "exp", xe, ee);
        expect(errb::spreadExp2(xe, ee, std::exp2(xe)),
               spread([](long double v) { return exp2l(v); }, xe, ee), "exp2", xe, ee);
        // log and log2 at x in 2^[-30, 30], ea / x in [1e-7, 1e-3]
        const double xl = std::ldexp(1 + unit(rng), static_cast<int>(60 * unit(rng)) - 30);
        const double el = xl * std::pow(10.0, -7 + 4 * unit(rng));
        expect(errb::spreadLog(xl, el, std::log(xl)),
               spread([](long double v) { return logl(v); }, xl, el), "log", xl, el);
        expect(errb::spreadLog2(xl, el, std::log2(xl)),
               spread([](long double v) { return log2l(v); }, xl, el), "log2", xl, el);
        // pow(x, y) at x in (0, 1] (a cosine to a shininess), y in [-40, 4000], exact; the
        // interval so that |y - 1| ea / x is in [1e-7, 1e-3]
        const double xp = 1e-3 + (1 - 1e-3) * unit(rng), y = std::floor(-40 + 4040 * unit(rng));
        const double ep = xp * std::pow(10.0, -7 + 4 * unit(rng)) / std::max(std::fabs(y - 1), 1.0);
        const long double lx = xp, le = ep, rp = powl(lx, y);
        const long double exact_pow =
            std::max(std::fabs(powl(lx - le, y) - rp), std::fabs(powl(lx + le, y) - rp));
        if (y == 0) {
            EXPECT_EQ(errb::propPow(xp, y, ep, 0.0, std::pow(xp, y)), 0.0);
            continue;
        }
        expect(errb::propPow(xp, y, ep, 0.0, std::pow(xp, y)), exact_pow, "pow", xp, ep);
    }
    // Outside the conditions: the corners.
    EXPECT_EQ(errb::spreadExp(-800, 1e-3, std::exp(-800.0)),
              errb::spread1(errb::expD, -800, 1e-3, std::exp(-800.0)));  // r underflows
    EXPECT_EQ(errb::spreadExp(3, 0.7, std::exp(3.0)),
              errb::spread1(errb::expD, 3, 0.7, std::exp(3.0)));
    EXPECT_EQ(errb::spreadLog(1e-3, 6e-4, std::log(1e-3)),
              errb::spread1(errb::logD, 1e-3, 6e-4, std::log(1e-3)));  // ea > x / 2
    const double r = std::pow(0.5, 1000.0);  // |y - 1| ea / (x - ea) = 2 > 1/2
    EXPECT_EQ(
        errb::propPow(0.5, 1000, 1e-3, 0.0, r),
        std::max(std::fabs(std::pow(0.499, 1000.0) - r), std::fabs(std::pow(0.501, 1000.0) - r)));
}

// ---- (2) the Checker rejects an error just above its allowance ---------------------------

struct StdLib {
    std::unique_ptr<Program> prog;
    UnitCode code;
    std::string error;
};

StdLib& stdlib() {
    static StdLib* s = [] {
        StdLib* x = new StdLib();
        x->prog = loadProgram({});
        prepareUnit(unitsOf(*x->prog, true)[0], true, "", &x->code, &x->error);
        return x;
    }();
    return *s;
}

size_t indexOf(const UnitCode& c, const std::string& name) {
    for (size_t i = 0; i < c.f32.size(); ++i)
        if (c.f32[i].name == name) return i;
    ADD_FAILURE() << "no model " << name;
    return 0;
}

// The allowance the Checker gives each value (check.cpp: twice the first-order bound of each
// float backend against the reference, the sum of both between the two float backends), and
// the values where it is a finite, positive, stable tolerance on a nonzero value.
struct Allowance {
    std::vector<double> cpu_ref, vk_ref, vk_cpu;
    std::vector<size_t> targets;
};

Allowance allowanceOf(const Function& f64, const SampleSet& s) {
    Allowance a;
    const std::vector<const UlpTable*> tables = {&glibcUlps(), &lavapipeUlps()};
    for (size_t i = 0; i < s.count(); ++i) {
        LaneBounds b;
        evaluateWithBounds(f64, s.record(i), tables, &b);
        for (int c = 0; c < 3; ++c) {
            a.cpu_ref.push_back(2 * b.bound[0][c]);
            a.vk_ref.push_back(2 * b.bound[1][c]);
            a.vk_cpu.push_back(2 * (b.bound[0][c] + b.bound[1][c]));
        }
        const bool ok = !b.unstable[0] && !b.unstable[1] && std::isfinite(b.value[0]) &&
                        b.value[0] != 0 && std::isfinite(b.bound[1][0]) && b.bound[0][0] > 0;
        if (ok && a.targets.size() < 200 && i % 7 == 0) a.targets.push_back(i * 3);
    }
    return a;
}

void expectTheBoundRejects(const std::string& model) {
    StdLib& L = stdlib();
    ASSERT_TRUE(L.error.empty()) << L.error;
    const size_t idx = indexOf(L.code, model);
    ASSERT_TRUE(usesTranscendentals(L.code.f32[idx])) << model;
    CheckOptions o;
    o.count = 3000;
    std::map<std::string, std::vector<double>> seen;  // an unperturbed run's values
    o.test_perturb = [&](const std::string& backend, std::vector<double>* v) {
        seen[backend] = *v;
    };
    std::string err;
    auto checker = Checker::create(o, &err);
    ASSERT_TRUE(checker) << err;
    ModelCheck base;
    ASSERT_TRUE(checker->check(L.code, idx, &base, &err)) << err;
    ASSERT_TRUE(base.pass()) << formatWorstSamples(base);
    ASSERT_EQ(seen.size(), 3u);
    // The same sample stream the Checker generated (samples.h: deterministic per seed, count).
    const Allowance a =
        allowanceOf(L.code.f64[idx], generateSamples(paramSpecs(L.code.f32[idx]), o.count, o.seed));
    ASSERT_GE(a.targets.size(), 100u) << model;
    // A size check independent of the bound: a model of ~100 float operations with at most
    // 128-ulp transcendentals is, at a typical sample, within far less than 1e-3 of its value
    // (2^-24 x 128 x 100 = 8e-4 even if every error added up); a bound that is not that tight
    // (e.g. padded by a constant) fails here.
    std::vector<double> rel;
    for (size_t i : a.targets) rel.push_back(a.vk_cpu[i] / std::fabs(seen["reference"][i]));
    std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
    EXPECT_LT(rel[rel.size() / 2], 1e-3) << model << ": the median allowance, relative";

    struct Pair {
        const char* perturbed;
        const char* other;
        const std::vector<double>* allow;
        Backend a, b;
    };
    const Pair pairs[] = {{"vulkan", "cpu", &a.vk_cpu, Backend::Vulkan, Backend::Cpu},
                          {"cpu", "reference", &a.cpu_ref, Backend::Cpu, Backend::Reference},
                          {"vulkan", "reference", &a.vk_ref, Backend::Vulkan, Backend::Reference}};
    for (const Pair& p : pairs)
        for (double factor : {1.001, 0.999, -1.001, -0.999}) {
            // The perturbed backend's value := the other's + factor x the allowance.
            CheckOptions po = o;
            po.test_perturb = [&](const std::string& backend, std::vector<double>* v) {
                if (backend != p.perturbed) return;
                for (size_t i : a.targets) (*v)[i] = seen[p.other][i] + factor * (*p.allow)[i];
            };
            auto pc = Checker::create(po, &err);
            ASSERT_TRUE(pc) << err;
            ModelCheck c;
            ASSERT_TRUE(pc->check(L.code, idx, &c, &err)) << err;
            ASSERT_NE(c.pair(p.a, p.b), nullptr);
            const PairReport& r = *c.pair(p.a, p.b);
            const std::string what = model + ": " + p.perturbed + " - " + p.other + " at " +
                                     std::to_string(factor) + " x the allowance";
            EXPECT_EQ(r.nonfinite_mismatch, 0u) << what;
            if (std::fabs(factor) > 1)
                EXPECT_EQ(r.over_tolerance, a.targets.size()) << what;
            else
                EXPECT_TRUE(r.pass()) << what << "\n" << formatWorstSamples(c);
        }
}

TEST(BoundRejects, CookTorranceBeckmannOnEveryPair) {
    expectTheBoundRejects("cook_torrance_beckmann");
}

TEST(BoundRejects, LambertBlinnPhongOnEveryPair) {
    expectTheBoundRejects("lambert_blinn_phong");
}

}  // namespace
}  // namespace facet::rt
