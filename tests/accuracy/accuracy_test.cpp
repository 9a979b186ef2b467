// Issue 9, "Accuracy": the exact reference (runtime judge/exact.cpp) against closed forms, the
// accuracy rewrites (generator/src/rewrite_accuracy.cpp) against their identities in multiple
// precision, and the avoidable-error judgement (judge/accuracy.cpp) on ggx and ggx_unrewritten.
#include "facet/runtime/accuracy.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>

#include "../support/test_util.h"
#include "facet/driver.h"
#include "facet/lower.h"
#include "facet/passes.h"
#include "facet/program.h"
#include "facet/runtime/cpu.h"
#include "facet/runtime/exact.h"
#include "facet/runtime/samples.h"
#include "facet/semantics.h"

namespace facet::rt {
namespace {

using LD = long double;
constexpr LD kPiL = 3.141592653589793238462643383279502884L;

const Program& stdlib() {
    static std::unique_ptr<Program> p = loadProgram({});
    return *p;
}

Function term(const std::string& name, Precision p) {
    return optimize(lowerTerm(*stdlib().terms.at(name), p, false));
}

/// A term of a test program, lowered without the pipeline, then rewritten with `rules` (or not).
/// The term `t(alpha)` with this body, as lowered (nothing folded or rewritten).
Function loweredTerm(const std::string& body, Precision p) {
    static std::map<std::string, std::unique_ptr<Program>> progs;
    auto& prog = progs[body];
    if (!prog)
        prog = loadProgramFromText(
            "t.facet", "term D t(@role(width) alpha: float in [0, 1]) {\n" + body + "\n}\n");
    return lowerTerm(*prog->terms.at("t"), p, false);
}

/// The term folded, then rewritten by `rules` (none: folded only).
Function testTerm(const std::string& body, Precision p, const AccuracyRewrites* rules) {
    Function f = foldConstants(loweredTerm(body, p));
    return rules ? rewriteForAccuracy(f, *rules) : f;
}

/// A record: N, L, V, T, alpha.
struct Rec {
    float r[13];
};
/// Appends a node of `op` on nodes a and b (kNone for none) to f; its index.
uint32_t addNode(Function* f, Op op, uint32_t a, uint32_t b, double value) {
    Node nd;
    nd.op = op, nd.a = a, nd.b = b, nd.value = value, nd.is_bool = opIsBool(op);
    f->nodes.push_back(nd);
    return static_cast<uint32_t>(f->nodes.size() - 1);
}

/// That the double-double evaluator sends `record` to MPFR, and its sample's value and its value
/// in `mode` are then 1 (a guarded output 1 that a pair would have left unlit).
void expectOneByMpfr(const Function& f, const float* record, ExactMode mode) {
    ExactEvaluator dd(f, kExactBits, ExactArithmetic::DoubleDouble);
    EXPECT_EQ(dd.sample(record).value[0], 1.0);
    EXPECT_EQ(dd.oracleSamples(), 1u);
    double v[3];
    dd.value(record, mode, v);
    EXPECT_EQ(v[0], 1.0);
}

Rec rec(const double n[3], const double l[3], const double v[3], double alpha) {
    Rec x{};
    for (int c = 0; c < 3; ++c) {
        x.r[c] = static_cast<float>(n[c]);
        x.r[3 + c] = static_cast<float>(l[c]);
        x.r[6 + c] = static_cast<float>(v[c]);
    }
    x.r[9] = 1, x.r[12] = static_cast<float>(alpha);
    return x;
}

/// Random unit directions around N = z, near the mirror configuration when `near`.
std::vector<Rec> randomRecords(size_t n, uint64_t seed, bool near) {
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Rec> out;
    for (size_t i = 0; i < n; ++i) {
        auto dir = [&](double max_theta) {
            double t = max_theta * u(g), p = 2 * M_PI * u(g);
            return std::array<double, 3>{std::sin(t) * std::cos(p), std::sin(t) * std::sin(p),
                                         std::cos(t)};
        };
        std::array<double, 3> nn = {0, 0, 1}, l = dir(1.4), v = dir(1.4);
        if (near) v = {-l[0] + 1e-4 * (u(g) - 0.5), -l[1], l[2]};  // L, V mirrored: H ≈ N
        double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        for (double& c : v) c /= len;
        // A random rotation so that no component is special.
        double a = 2 * M_PI * u(g), ca = std::cos(a), sa = std::sin(a);
        for (auto* w : {&nn, &l, &v}) {
            double x = (*w)[0], z = (*w)[2];
            (*w)[0] = ca * x + sa * z, (*w)[2] = -sa * x + ca * z;
        }
        out.push_back(rec(nn.data(), l.data(), v.data(), std::pow(10.0, -4 * u(g))));
    }
    return out;
}

// ---- the exact reference -----------------------------------------------------------------

// Every op kind through the exact evaluator against evalOp in double (facet/semantics.h) on
// operands where double is accurate to a few ulps: the MPFR type's operators and functions
// mean what the op does (the op semantics themselves are one template, semantics_generic.h).
TEST(Exact, EveryOpMatchesEvalOpInDouble) {
    for (ExactArithmetic arith : {ExactArithmetic::Mpfr, ExactArithmetic::DoubleDouble}) {
        const double xs[] = {0.75, -0.5, 2.5, 0.0, 1.0};
        const double ys[] = {0.3, 0.3, -1.25, 0.0, 1.0};
        for (int o = static_cast<int>(Op::Add); o <= static_cast<int>(Op::Select); ++o) {
            const Op op = static_cast<Op>(o);
            for (size_t k = 0; k < 5; ++k) {
                Function fn;
                fn.precision = Precision::F64;
                Builder b(fn, false, false);
                Node in;
                in.op = Op::Input;
                in.index = 0;
                uint32_t x = b.add(in);
                in.index = 1;
                uint32_t y = b.add(in);
                in.index = 2;
                uint32_t z = b.add(in);
                const int ar = opArity(op);
                uint32_t r = b.op(op, x, ar > 1 ? y : kNone, ar > 2 ? z : kNone);
                // A bool result becomes 0 / 1 through a select, as models use it.
                if (fn.nodes[r].is_bool) r = b.op(Op::Select, r, b.constant(1), b.constant(0));
                fn.outputs = {r};
                double rec[12] = {xs[k], ys[k], 7.0};
                ExactEvaluator ex(fn, kExactBits, arith);
                double got[3];
                ex.value(rec, ExactMode::AsGiven, got);
                double want = evalOp(Precision::F64, op, xs[k], ys[k], 7.0);
                if (fn.nodes[fn.outputs[0]].op == Op::Select && op != Op::Select)
                    want = want != 0 ? 1 : 0;
                if (std::isnan(want)) {
                    EXPECT_TRUE(std::isnan(got[0])) << opName(op) << " at " << xs[k];
                    continue;
                }
                if (std::isinf(want)) {
                    EXPECT_EQ(got[0], want) << opName(op) << " at " << xs[k];
                    continue;
                }
                // Erf: the double library's erf is within 1 ulp; pow, exp, log: within 1 ulp.
                EXPECT_NEAR(got[0], want, 4e-16 * std::fabs(want) + 1e-300)
                    << opName(op) << "(" << xs[k] << ", " << ys[k] << ")"
                    << (arith == ExactArithmetic::Mpfr ? " mpfr" : " double-double");
            }
        }
    }
}

// The double-double arithmetic against MPFR, its oracle: every standard model on the stream's
// first samples (the edge regions among them) and near-mirror samples, value, AsGiven value and
// kappa. Values are rounded to double from about 106 bits and from 128: equal but where the
// exact value lies within 2^-106 of a rounding boundary (relative 1e-15 allows 4 ulps). Kappa
// is a quotient of differences at the scale 8 · 2^-24 (relative 1e-9 allows a loss of 2^-74 in
// them); where f is 0 both say +Inf. Kappa in each arithmetic throughout (setKappaInDouble
// off): in double, the two take the same differences (KappaInDoubleAgrees… below).
TEST(Exact, DoubleDoubleAgreesWithMpfrOnEveryStandardModel) {
    size_t models = 0, compared = 0, identical = 0;
    for (const Unit& u : unitsOf(stdlib(), true))
        for (const ModelDecl* m : u.models) {
            const Function f64 = optimize(lowerModel(*m, Precision::F64));
            SampleSet s = generateSamples(f64.params, 400, 3);
            const SampleSet mirror = nearMirrorSamples(f64.params, 100, 3);
            s.data.insert(s.data.end(), mirror.data.begin(), mirror.data.end());
            ExactEvaluator mp(f64), dd(f64, kExactBits, ExactArithmetic::DoubleDouble);
            mp.setKappaInDouble(false);
            dd.setKappaInDouble(false);
            ++models;
            for (size_t i = 0; i < s.count(); ++i) {
                const ExactSample a = mp.sample(s.record(i)), b = dd.sample(s.record(i));
                for (int c = 0; c < 3; ++c) {
                    auto close = [](double x, double y, double rel) {
                        if (std::isnan(x) || std::isnan(y)) return std::isnan(x) && std::isnan(y);
                        if (std::isinf(x) || std::isinf(y)) return x == y;
                        return std::fabs(x - y) <= rel * std::fabs(x) + 1e-300;
                    };
                    ++compared;
                    identical += a.value[c] == b.value[c] && a.kappa[c] == b.kappa[c];
                    EXPECT_TRUE(close(a.value[c], b.value[c], 1e-15))
                        << m->name << " sample " << i << ": " << a.value[c] << " " << b.value[c];
                    EXPECT_TRUE(close(a.as_given[c], b.as_given[c], 1e-15)) << m->name << " " << i;
                    EXPECT_TRUE(close(a.kappa[c], b.kappa[c], 1e-9))
                        << m->name << " sample " << i << ": kappa " << a.kappa[c] << " "
                        << b.kappa[c];
                }
            }
        }
    EXPECT_GE(models, 15u);
    std::printf("%zu values of %zu models: %zu identical in value and kappa\n", compared, models,
                identical);
}

// Kappa's perturbed values in double (the default) against the same in double-double (the
// oracle), on every standard function the checks judge over the stream's first samples and
// near-mirror samples. A difference at the scale h = 2^-21 keeps about 32 of double's 53 bits,
// fewer where the evaluation cancels (a sample whose double value is more than 2^-46 off
// falls back to the exact arithmetic). Models and materials (`facet check`): kappa · u within
// 1e-7 relative or 1e-14 absolute. Terms (`facet lab` judges them too; some cancel at points
// near the sample but not at it: Heidrich–Seidel's sqrt(1 − LoT²) at 0.4 % of kappa): what the
// judgement reads, max(kappa, 1) (accuracy.cpp: avoidable
// above k · max(kappa, 1) · u), within 1 %, or kappa · u at least 1 in both (no float accuracy
// is possible there, whatever kappa). +Inf exactly where the oracle says +Inf.
TEST(Exact, KappaInDoubleAgreesWithKappaInTheExactArithmetic) {
    size_t compared = 0, identical = 0;
    double worst_rel = 0;
    for (const Unit& u : unitsOf(stdlib(), true))
        for (const Function& f64 : functionsOf(u, Precision::F64)) {
            if (f64.kind == Function::Kind::TermVis) continue;  // judged as its G term
            // The unguarded and unrewritten forms, there to show a failure, the lab exempts:
            // their cancellations (sqrt of a rounded −0 in one arithmetic, +0 in the other)
            // make kappa +Inf in one and finite in the other.
            if (!f64.traits.unguarded_of.empty() || !f64.traits.unrewritten_of.empty()) continue;
            const bool term = f64.kind == Function::Kind::Term;
            SampleSet s = generateSamples(f64.params, 2000, 1);
            const SampleSet mirror = nearMirrorSamples(f64.params, 100, 1);
            s.data.insert(s.data.end(), mirror.data.begin(), mirror.data.end());
            ExactEvaluator fast(f64, kExactBits, ExactArithmetic::DoubleDouble);
            ExactEvaluator oracle(f64, kExactBits, ExactArithmetic::DoubleDouble);
            oracle.setKappaInDouble(false);
            for (size_t i = 0; i < s.count(); ++i) {
                const ExactSample a = fast.sample(s.record(i)), b = oracle.sample(s.record(i));
                for (int c = 0; c < 3; ++c) {
                    ++compared;
                    identical += a.kappa[c] == b.kappa[c];
                    if (std::isnan(b.value[c])) {  // kappa is then not a number either
                        EXPECT_TRUE(std::isnan(a.value[c])) << f64.name << " " << i;
                        continue;
                    }
                    EXPECT_EQ(a.value[c], b.value[c]) << f64.name << " " << i;
                    if (std::isinf(b.kappa[c]) || std::isinf(a.kappa[c])) {
                        EXPECT_EQ(a.kappa[c], b.kappa[c]) << f64.name << " sample " << i;
                        continue;
                    }
                    const double ka = a.kappa[c] * kFloatUnitRoundoff,
                                 kb = b.kappa[c] * kFloatUnitRoundoff;
                    if (!term) {
                        if (kb > 1e-7) worst_rel = std::max(worst_rel, std::fabs(ka - kb) / kb);
                        EXPECT_LE(std::fabs(ka - kb), 1e-7 * kb + 1e-14)
                            << f64.name << " sample " << i << " channel " << c << ": kappa·u " << ka
                            << " in double, " << kb << " in double-double";
                        continue;
                    }
                    const double ma = std::max(a.kappa[c], 1.0), mb = std::max(b.kappa[c], 1.0);
                    EXPECT_TRUE(std::fabs(ma - mb) <= 0.01 * mb || (ka >= 1 && kb >= 1))
                        << f64.name << " sample " << i << " channel " << c << ": kappa·u " << ka
                        << " in double, " << kb << " in double-double";
                }
            }
        }
    std::printf(
        "%zu kappas: %zu identical; models and materials: largest relative difference "
        "%.3g\n",
        compared, identical, worst_rel);
}

// kappa's perturbed values by the standard library's compiled double code (one batch a sample,
// ExactEvaluator::setCompiledDouble: what facet check uses where the reference's cross-check
// agreed) are the interpreter's doubles: every ExactSample the same bits, on every model and
// material (the check's functions) over the stream and near-mirror samples.
TEST(Exact, KappaByTheCompiledDoubleCodeIsTheInterpretersToTheBit) {
    size_t compared = 0;
    for (const Unit& u : unitsOf(stdlib(), true))
        for (const Function& f64 : functionsOf(u, Precision::F64)) {
            if (f64.kind != Function::Kind::Model && f64.kind != Function::Kind::Material) continue;
            const CpuModel* m = CpuLibrary::builtin().find(f64.name);
            ASSERT_TRUE(m && m->f64) << f64.name;
            ASSERT_EQ(m->record_floats, RecordLayout::of(f64).floats) << f64.name;
            SampleSet s = generateSamples(f64.params, 300, 1);
            const SampleSet mirror = nearMirrorSamples(f64.params, 50, 1);
            s.data.insert(s.data.end(), mirror.data.begin(), mirror.data.end());
            ExactEvaluator interpreted(f64, kExactBits, ExactArithmetic::DoubleDouble);
            ExactEvaluator compiled(f64, kExactBits, ExactArithmetic::DoubleDouble);
            compiled.setCompiledDouble(m->f64);
            for (size_t i = 0; i < s.count(); ++i) {
                const ExactSample a = interpreted.sample(s.record(i)),
                                  b = compiled.sample(s.record(i));
                for (int c = 0; c < 3; ++c) {
                    ++compared;
                    EXPECT_EQ(std::memcmp(&a.kappa[c], &b.kappa[c], sizeof(double)), 0)
                        << f64.name << " sample " << i << " channel " << c << ": " << a.kappa[c]
                        << " interpreted, " << b.kappa[c] << " compiled";
                    EXPECT_EQ(std::memcmp(&a.value[c], &b.value[c], sizeof(double)), 0);
                    EXPECT_EQ(std::memcmp(&a.as_given[c], &b.as_given[c], sizeof(double)), 0);
                }
            }
        }
    EXPECT_GT(compared, 30000u);
}

// A 0 the double-double evaluator vouches for (below the horizon, a factor 0: exact.cpp's Doubt)
// is MPFR's 0, so such a sample is taken in double-double, not left to MPFR, and is MPFR's
// sample to the bit: value, AsGiven value and kappa (0 or +Inf by whether a perturbed value is
// 0), on every standard function over the stream (its edge regions: grazing, below the
// horizon, parameter endpoints), near-mirror samples and records with zero vectors and zero
// parameters. The samples that still go to MPFR are counted against those the rule before
// (every 0 to MPFR) would have sent: fewer, and not none where an output underflows.
TEST(Exact, ExactZerosNeedNoMpfr) {
    size_t zeros = 0, vouched = 0, functions = 0;
    using test::bitsOf;
    for (const Unit& u : unitsOf(stdlib(), true))
        for (const Function& f64 : functionsOf(u, Precision::F64)) {
            ++functions;
            SampleSet s = generateSamples(f64.params, 600, 2);
            const SampleSet mirror = nearMirrorSamples(f64.params, 50, 2);
            s.data.insert(s.data.end(), mirror.data.begin(), mirror.data.end());
            const RecordLayout layout = RecordLayout::of(f64);
            for (size_t i = 0; i < 40; ++i) {  // a zero vector or a zero parameter each
                std::vector<float> r(s.record(i), s.record(i) + layout.floats);
                const size_t at = i % 2 == 0 ? (i / 2) % 4 * 3 : kGeomFloats + (i / 2) % 8;
                for (size_t c = 0; c < (i % 2 == 0 ? 3u : 1u) && at + c < r.size(); ++c)
                    r[at + c] = 0;
                s.data.insert(s.data.end(), r.begin(), r.end());
            }
            ExactEvaluator dd(f64, kExactBits, ExactArithmetic::DoubleDouble), mp(f64);
            for (size_t i = 0; i < s.count(); ++i) {
                const size_t before = dd.oracleSamples();
                const ExactSample a = dd.sample(s.record(i));
                bool zero = false;
                for (int c = 0; c < 3; ++c) zero = zero || a.value[c] == 0 || a.as_given[c] == 0;
                if (!zero) continue;
                ++zeros;
                if (dd.oracleSamples() != before) continue;  // MPFR's already
                ++vouched;
                const ExactSample b = mp.sample(s.record(i));
                double va[3], vb[3];
                dd.value(s.record(i), ExactMode::Intended, va);
                mp.value(s.record(i), ExactMode::Intended, vb);
                for (int c = 0; c < 3; ++c) {
                    EXPECT_EQ(bitsOf(a.value[c]), bitsOf(b.value[c])) << f64.name << " " << i;
                    EXPECT_EQ(bitsOf(a.as_given[c]), bitsOf(b.as_given[c])) << f64.name << " " << i;
                    EXPECT_EQ(bitsOf(a.kappa[c]), bitsOf(b.kappa[c]))
                        << f64.name << " sample " << i << " lane " << c << ": kappa " << a.kappa[c]
                        << " against MPFR's " << b.kappa[c];
                    EXPECT_EQ(bitsOf(va[c]), bitsOf(vb[c])) << f64.name << " " << i;
                }
            }
        }
    std::printf("%zu functions: %zu samples with a 0, %zu of them vouched for in double-double\n",
                functions, zeros, vouched);
    EXPECT_GT(vouched, zeros / 2);
    EXPECT_LT(vouched, zeros);  // underflows and cancellations still go to MPFR
}

// The other side of the rule: a 0 from an underflow, and a guard decided on one, are doubted
// and so taken in MPFR, which gets them right. f(alpha) = exp(-2000 alpha) at alpha = 1 is
// e^-2000, 0 in a pair and in double but not in MPFR: its kappa is |alpha f'/f| = 2000 by the
// derivative, and the evaluator's step h = 8 u takes the larger side, alpha (1 - h):
// (f(alpha (1 - h)) - f) / (f h) = (e^(2000 h) - 1) / h = 2000.95. And the same value as
// the horizon rule's guard of an output 1 (e^-2000 > 0): the value is 1, which a pair's 0 would
// have left unlit.
TEST(Exact, ADoubtedZeroOrGuardGoesToMpfr) {
    const Function f = testTerm("return exp(-2000 * alpha)", Precision::F64, nullptr);
    Function guarded = f;
    auto add = [&](Op op, uint32_t a, uint32_t b, double value) {
        return addNode(&guarded, op, a, b, value);
    };
    const uint32_t zero = add(Op::Const, kNone, kNone, 0.0);
    guarded.guard = add(Op::Gt, f.outputs[0], zero, 0.0);
    guarded.outputs = {add(Op::Const, kNone, kNone, 1.0)};
    const double n[3] = {0, 0, 1};
    const Rec r = rec(n, n, n, 1.0);
    ExactEvaluator a(f, kExactBits, ExactArithmetic::DoubleDouble);
    const ExactSample s = a.sample(r.r);
    EXPECT_EQ(a.oracleSamples(), 1u);
    EXPECT_EQ(s.value[0], 0.0);  // e^-2000 rounds to 0 in double
    const double h = 8 * kFloatUnitRoundoff;
    EXPECT_NEAR(s.kappa[0], std::expm1(2000 * h) / h, 1e-9 * 2000);
    expectOneByMpfr(guarded, r.r, ExactMode::AsGiven);
}

// The rule's precaution for comparisons: two computed values that are the same pair may be two
// roundings of different exact values. y = 1 + 2^-60 alpha is a pair exactly; x = y + 2^-120
// alpha spans 121 bits, more than a pair's 106, and rounds back to y. At alpha = 1 the pair's
// comparison x > y is false and MPFR's (kExactBits) true, by construction: a guard on it unlights
// the output 1 in a pair and not in MPFR. So the equal comparison is doubted and the sample goes
// to MPFR, whose value is 1.
TEST(Exact, AComparisonOfEqualComputedPairsGoesToMpfr) {
    Function f = testTerm("return alpha", Precision::F64, nullptr);
    const uint32_t alpha = f.outputs[0];
    auto add = [&](Op op, uint32_t a, uint32_t b, double value) {
        return addNode(&f, op, a, b, value);
    };
    const uint32_t one = add(Op::Const, kNone, kNone, 1.0);
    const uint32_t c60 = add(Op::Const, kNone, kNone, std::ldexp(1.0, -60));
    const uint32_t c120 = add(Op::Const, kNone, kNone, std::ldexp(1.0, -120));
    const uint32_t y = add(Op::Add, one, add(Op::Mul, c60, alpha, 0.0), 0.0);
    const uint32_t x = add(Op::Add, y, add(Op::Mul, c120, alpha, 0.0), 0.0);
    f.guard = add(Op::Gt, x, y, 0.0);
    f.outputs = {one};
    const double n[3] = {0, 0, 1};
    const Rec r = rec(n, n, n, 1.0);
    ExactEvaluator mp(f, kExactBits, ExactArithmetic::Mpfr);
    EXPECT_EQ(mp.sample(r.r).value[0], 1.0);  // MPFR tells x from y
    expectOneByMpfr(f, r.r, ExactMode::Intended);
}

// The same on the records where kappa in double, without its fall-back on cancellation (a
// double value more than 2^-46 off), moved most: found by `facet check --count 1000000`
// (seed 1) over the library with that fall-back disabled, 3.4e-5, 3.6e-6, 1.3e-7 and 1.1e-7
// relative; with it they are taken in double-double and agree.
TEST(Exact, KappaInDoubleFallsBackWhereTheEvaluationCancels) {
    struct Case {
        const char* model;
        std::vector<float> record;
    };
    const std::vector<Case> cases = {
        {"brushed_metal",
         {0x1.ad9818p-1f, 0x1.12009ep-1f, -0x1.913e42p-4f, 0x1.fb345p-3f, -0x1.127156p-1f,
          -0x1.9d370ep-1f, 0x1.569a0cp-2f, 0x1.ac14c6p-1f, -0x1.bd2e5ep-2f, 0x1.fb345p-3f,
          -0x1.127156p-1f, -0x1.9d370ep-1f}},
        {"metal",
         {0, 0, -1, -0x1.c45de6p-1f, -0x1.d2f754p-2f, -0x1.b5bc44p-4f, -0x1.18f82p-2f,
          0x1.b024aep-1f, -0x1.d7d938p-2f, 0, -1, 0, 0x1.fffbaap-1f, 0x1.162696p-2f, 0x1.8c7036p-2f,
          0, 0, 0, 0x1.3c8292p-3f}},
        {"brushed_metal",
         {-0x1.c61a9cp-5f, 0x1.feda4ep-1f, -0x1.32ea6p-5f, 0x1.f3fb12p-1f, 0x1.fbe52ep-5f,
          0x1.a67afp-3f, -0x1.27b90ap-2f, 0x1.284a12p-2f, 0x1.d3432ep-1f, -0x1.f3fb12p-1f,
          -0x1.fbe52ep-5f, -0x1.a67afp-3f}},
        {"blinn_phong_schlick",
         {0, -1, 0, -0x1.3594ecp-1f, -0x1.45cbb4p-1f, -0x1.ea8d5p-2f, -0x1.333ce4p-1f,
          -0x1.3fb8bcp-1f, -0x1.fff6fap-2f, 0, 0, -1, 0, 0, 0, 0, 0, 0, 1}},
    };
    size_t found = 0;
    for (const Case& k : cases)
        for (const Unit& u : unitsOf(stdlib(), true))
            for (const Function& f64 : functionsOf(u, Precision::F64)) {
                if (f64.name != k.model) continue;
                ++found;
                ASSERT_EQ(RecordLayout::of(f64).floats, k.record.size()) << k.model;
                ExactEvaluator fast(f64, kExactBits, ExactArithmetic::DoubleDouble);
                ExactEvaluator oracle(f64, kExactBits, ExactArithmetic::DoubleDouble);
                oracle.setKappaInDouble(false);
                const ExactSample a = fast.sample(k.record.data()),
                                  b = oracle.sample(k.record.data());
                for (int c = 0; c < 3; ++c)
                    EXPECT_LE(std::fabs(a.kappa[c] - b.kappa[c]), 1e-7 * b.kappa[c])
                        << k.model << " channel " << c << ": " << a.kappa[c] << " " << b.kappa[c];
            }
    EXPECT_EQ(found, cases.size());
}

// GGX D at NoH = 1 is alpha² / (pi alpha⁴) = 1 / (pi alpha²) (Walter et al. 2007, eq. 33 with
// NoH = 1), evaluated here in long double from the float alpha.
TEST(Exact, GgxAtTheMirrorDirectionIsOneOverPiAlphaSquared) {
    const Function f = term("ggx", Precision::F64);
    ExactEvaluator ex(f);
    const double n[3] = {0, 0, 1};
    for (double alpha : {1.0, 0.5, 0.1, 1e-3, 2e-3}) {
        Rec r = rec(n, n, n, alpha);
        double got[3];
        ex.value(r.r, ExactMode::Intended, got);
        const LD a = r.r[12];
        const LD want = 1 / (kPiL * a * a);
        EXPECT_NEAR(got[0], static_cast<double>(want), 1e-15 * static_cast<double>(want)) << alpha;
    }
}

// Beckmann D at NoH = 1 is exp(0) / (pi alpha²) (Walter et al. 2007, eq. 25).
TEST(Exact, BeckmannAtTheMirrorDirectionIsOneOverPiAlphaSquared) {
    const Function f = term("beckmann", Precision::F64);
    ExactEvaluator ex(f);
    const double n[3] = {0, 0, 1};
    for (double alpha : {1.0, 0.3, 1e-3}) {
        Rec r = rec(n, n, n, alpha);
        double got[3];
        ex.value(r.r, ExactMode::Intended, got);
        const LD a = r.r[12];
        const LD want = 1 / (kPiL * a * a);
        EXPECT_NEAR(got[0], static_cast<double>(want), 1e-15 * static_cast<double>(want));
    }
}

// Intended vs as given: for N = (0.6, 0, 0.8) in float (not unit: 0.6f² + 0.8f² - 1 ≈ 6e-8)
// the as-given NoH differs from the renormalized one; in long double from the floats:
// NoH_given = N·H, NoH_intended = N·H / |N|; GGX's d = 1 - c² + c² a2.
TEST(Exact, IntendedRenormalizesTheDirections) {
    const Function f = term("ggx_unrewritten", Precision::F64);
    ExactEvaluator ex(f);
    const double n[3] = {0.6, 0, 0.8};
    const double alpha = 0.01;
    Rec r = rec(n, n, n, alpha);
    auto D = [&](bool intended) {
        LD N[3] = {r.r[0], r.r[1], r.r[2]};
        LD len = std::sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
        LD c = (N[0] * N[0] + N[1] * N[1] + N[2] * N[2]) / len;  // H = N / |N|
        if (intended) c = 1;
        c = std::min<LD>(c, 1);
        LD a2 = LD(r.r[12]) * r.r[12];
        LD d = (1 - c * c) + c * c * a2;
        return a2 / (kPiL * d * d);
    };
    double given[3], intended[3];
    ex.value(r.r, ExactMode::AsGiven, given);
    ex.value(r.r, ExactMode::Intended, intended);
    EXPECT_NEAR(intended[0], static_cast<double>(D(true)), 1e-14 * intended[0]);
    EXPECT_NEAR(given[0], static_cast<double>(D(false)), 1e-9 * given[0]);
}

// kappa of f(x) = alpha² (a term reading alpha only) is 2 (x f'(x) / f = 2), and of 1 / alpha
// it is 1; by the derivative, independently of the evaluator. The evaluator's difference at
// step h = 8 u (the larger side of ±h) adds h: ((1 + h)² − 1) / h = 2 + h, (1 / (1 − h) − 1) / h
// = 1 + h + O(h²). The differences are taken in double (exact.cpp, kappaInDouble): each value
// rounded to 53 bits, a difference at the scale h = 2^-21 keeps about 32, so kappa is within a
// few 2^-32 (1e-9 allows four), which still resolves the + h (4.8e-7) 480 times over.
TEST(Exact, ConditionNumberOfPowers) {
    Function sq = testTerm("return alpha * alpha", Precision::F64, nullptr);
    Function inv = testTerm("return 1 / alpha", Precision::F64, nullptr);
    const double n[3] = {0, 0, 1};
    Rec r = rec(n, n, n, 0.3);
    const double h = 8 * kFloatUnitRoundoff;
    EXPECT_NEAR(ExactEvaluator(sq).sample(r.r).kappa[0], 2.0 + h, 1e-9);
    EXPECT_NEAR(ExactEvaluator(inv).sample(r.r).kappa[0], 1.0 + h, 1e-9);
}

// ---- the rewrites against their identities --------------------------------------------------

/// The rewritten and the unrewritten function agree in multiple precision (Intended: unit
/// vectors exactly) to double rounding on every record, and the rewrite did apply. The
/// expected value is the identity's other side, evaluated by the same evaluator.
void expectIdentity(const std::string& body, const AccuracyRewrites& rules,
                    const std::vector<Rec>& recs) {
    const Function plain = testTerm(body, Precision::F64, nullptr);
    const Function rewritten = testTerm(body, Precision::F64, &rules);
    ASSERT_NE(printIr(plain), printIr(rewritten)) << "the rule did not apply to: " << body;
    // 512 bits: the unrewritten side's own cancellation (sqrt(1 + x) - 1 at x = 1e-27 loses 90
    // bits) must not show.
    ExactEvaluator a(plain, 512), b(rewritten, 512);
    for (const Rec& r : recs) {
        double x[3], y[3];
        a.value(r.r, ExactMode::Intended, x);
        b.value(r.r, ExactMode::Intended, y);
        if (std::isnan(x[0])) {
            EXPECT_TRUE(std::isnan(y[0])) << body;
            continue;
        }
        EXPECT_NEAR(y[0], x[0], 4e-16 * std::fabs(x[0]) + 1e-300)
            << body << " at n " << r.r[0] << "," << r.r[1] << "," << r.r[2] << " l " << r.r[3]
            << "," << r.r[4] << "," << r.r[5] << " alpha " << r.r[12];
    }
}

std::vector<Rec> identityRecords() {
    std::vector<Rec> recs = randomRecords(300, 7, false);
    for (const Rec& r : randomRecords(300, 8, true)) recs.push_back(r);
    // Edges: the mirror direction exactly, grazing, L = V, L = -V (H undefined: NaN).
    const double n[3] = {0, 0, 1}, g[3] = {1, 0, 1e-7}, m[3] = {-1, 0, 1e-7}, o[3] = {0, 0, -1};
    const double t[3] = {0.6, 0, 0.8};
    for (double a : {0.0, 1e-9, 1e-3, 1.0}) {
        recs.push_back(rec(n, n, n, a));
        recs.push_back(rec(n, g, m, a));
        recs.push_back(rec(n, t, t, a));
        recs.push_back(rec(n, g, g, a));
        recs.push_back(rec(n, n, o, a));
    }
    return recs;
}

TEST(Rewrite, LagrangeIdentity) {
    AccuracyRewrites only;
    only.sqrt1pm1 = only.half_angle = false;
    const std::vector<Rec> recs = identityRecords();
    expectIdentity("return 1 - NoH * NoH", only, recs);
    expectIdentity("return NoL * NoL - 1", only, recs);
    expectIdentity("let c = clamp(NoH, 0, 1)\nreturn 1 - c * c", only, recs);
    expectIdentity("let c = clamp(NoV, 1e-20, 1)\nreturn 1 - c * c", only, recs);
    expectIdentity("let c = max(NoH, 0)\nreturn 1 - c * c + alpha", only, recs);
}

TEST(Rewrite, SplitSquareIdentity) {
    AccuracyRewrites only;
    only.sqrt1pm1 = only.half_angle = false;
    const std::vector<Rec> recs = identityRecords();
    expectIdentity("let a2 = alpha * alpha\nreturn (a2 - 1) * (NoH * NoH) + 1", only, recs);
    expectIdentity("let c = clamp(NoH, 0, 1)\nreturn 1 + c * c * (alpha - 1)", only, recs);
    expectIdentity("let c = max(NoH, 0)\nreturn (alpha - 1) * c * c + 1", only, recs);
    expectIdentity("return 1 - (1 - alpha) * NoH * NoH", only, recs);
    // Not a unit cosine: left as written.
    const Function f = testTerm("return (alpha - 1) * (alpha * alpha) + 1", Precision::F64, &only);
    EXPECT_EQ(printIr(f), printIr(testTerm("return (alpha - 1) * (alpha * alpha) + 1",
                                           Precision::F64, nullptr)));
}

TEST(Rewrite, Sqrt1pm1Identity) {
    AccuracyRewrites only;
    only.lagrange = only.half_angle = false;
    const std::vector<Rec> recs = identityRecords();
    expectIdentity("return sqrt(1 + alpha * alpha * NoL) - 1", only, recs);
    expectIdentity("return sqrt(alpha * (1 - NoV * NoV) / (NoV * NoV) + 1) - 1", only, recs);
}

TEST(Rewrite, Expm1Identity) {
    // Truncated after y^9/10!: below 2.3e-20 of the sum (|y| < 2^-4), an identity to double
    // rounding; the records' alpha in [1e-4, 1] puts y on both sides of 2^-4.
    AccuracyRewrites only;
    only.lagrange = only.half_angle = only.sqrt1pm1 = only.pow_cosine = only.pow_one_minus = false;
    const std::vector<Rec> recs = identityRecords();
    expectIdentity("return 1 - exp(-alpha * NoL)", only, recs);
    expectIdentity("return exp(alpha * NoH * 0.25) - 1", only, recs);
    expectIdentity("return exp(-alpha / max(NoV, 0.01)) - 1", only, recs);
    // exp(y) - 2: left as written.
    const std::string other = "return exp(-alpha * NoL) - 2";
    EXPECT_EQ(printIr(testTerm(other, Precision::F64, &only)),
              printIr(testTerm(other, Precision::F64, nullptr)));
}

TEST(Rewrite, HalfAngleIdentity) {
    AccuracyRewrites only;
    only.lagrange = only.sqrt1pm1 = false;
    std::vector<Rec> recs = identityRecords();
    // Near L = -V (H is then set by the tiny L + V).
    const double n[3] = {0, 0, 1}, l[3] = {0.6, 0, 0.8}, v[3] = {-0.6, 1e-4, -0.8 + 1e-4};
    recs.push_back(rec(n, l, v, 0.5));
    expectIdentity("return VoH", only, recs);
    expectIdentity("return alpha * LoH", only, recs);
}

TEST(Rewrite, RulesTurnOffAndUnrewrittenTermsAreLeft) {
    AccuracyRewrites none;
    none.lagrange = none.sqrt1pm1 = none.half_angle = false;
    const Function plain = testTerm("return 1 - NoH * NoH", Precision::F32, nullptr);
    EXPECT_EQ(printIr(rewriteForAccuracy(plain, none)), printIr(plain));
    // ggx_unrewritten is ggx's text under @unrewritten(ggx): as written, no cross product.
    const Function u =
        optimize(lowerTerm(*stdlib().terms.at("ggx_unrewritten"), Precision::F32, false));
    const Function g = term("ggx", Precision::F32);
    EXPECT_EQ(printIr(u).find("Sub"), printIr(u).rfind("Sub")) << printIr(u);  // one: 1 - c2
    EXPECT_NE(printIr(g), printIr(u));
}

/// The largest float relative error against the exact (Intended) value over the records where
/// the inputs allow it: kappa · u <= 1e-6 (issue 9's goal), beside the largest kappa · u there.
double maxFloatError(const Function& f32, const Function& f64, const std::vector<Rec>& recs) {
    ExactEvaluator ex(f64);
    double worst = 0;
    for (const Rec& r : recs) {
        float got[3];
        evaluateF32(f32, r.r, got);
        const ExactSample e = ex.sample(r.r);
        if (e.value[0] == 0 || !(e.kappa[0] * kFloatUnitRoundoff <= 1e-6)) continue;
        worst = std::max(worst, std::fabs(got[0] - e.value[0]) / std::fabs(e.value[0]));
    }
    return worst;
}

double maxFloatError(const std::string& name, const std::vector<Rec>& recs) {
    return maxFloatError(term(name, Precision::F32), term(name, Precision::F64), recs);
}

/// Near the mirror direction at alpha = 1e-3: H within 3 alpha of N.
std::vector<Rec> nearMirror(double alpha, size_t n) {
    std::vector<ParamSpec> params(1);
    params[0].name = "alpha";
    params[0].role = Role::Width;
    params[0].has_range = true;
    params[0].lo = params[0].hi = alpha;
    SampleSet s = nearMirrorSamples(params, n, 3);
    std::vector<Rec> out(n);
    for (size_t i = 0; i < n; ++i) std::copy(s.record(i), s.record(i) + 13, out[i].r);
    return out;
}

// The goal of issue 9: GGX and Beckmann D in float within 1e-6 of the exact value at alpha
// 1e-3 near the mirror direction (from ~1e-1 before the rewrite).
TEST(Rewrite, GgxAndBeckmannNearTheMirrorInFloat) {
    const std::vector<Rec> recs = nearMirror(1e-3, 400);
    const double ggx = maxFloatError("ggx", recs), ggx_u = maxFloatError("ggx_unrewritten", recs);
    const double bk = maxFloatError("beckmann", recs),
                 bk_u = maxFloatError("beckmann_unrewritten", recs);
    std::printf(
        "alpha 1e-3 near mirror, float vs exact: ggx %.3g (unrewritten %.3g), beckmann "
        "%.3g (unrewritten %.3g)\n",
        ggx, ggx_u, bk, bk_u);
    EXPECT_LE(ggx, 1e-6);
    EXPECT_LE(bk, 1e-6);
    EXPECT_GT(ggx_u, 1e-3);
    EXPECT_GT(bk_u, 1e-3);
}

/// GGX as engines write its denominator, NoH² (α² − 1) + 1 (Walter et al. 2007, eq. 33
/// expanded), a user's term rather than the library's: rule split_square takes it from the
/// unrewritten form's loss to the library ggx's accuracy near the mirror at alpha 1e-3.
const char* kEngineGgx =
    "let a2 = max(alpha * alpha, 1e-18)\nlet c = clamp(NoH, 0, 1)\n"
    "let d = (a2 - 1) * (c * c) + 1\nreturn a2 / (PI * d * d)";

TEST(Rewrite, EngineFormGgxNearTheMirrorInFloat) {
    const std::vector<Rec> recs = nearMirror(1e-3, 400);
    AccuracyRewrites off;
    off.split_square = false;
    const Function f64 = testTerm(kEngineGgx, Precision::F64, nullptr);
    const double on =
        maxFloatError(testTerm(kEngineGgx, Precision::F32, &defaultAccuracyRewrites()), f64, recs);
    const double without = maxFloatError(testTerm(kEngineGgx, Precision::F32, &off), f64, recs);
    std::printf("engine-form ggx near mirror, float vs exact: %.3g (without split_square %.3g)\n",
                on, without);
    EXPECT_LE(on, 1e-6);
    EXPECT_GT(without, 1e-3);
}

/// The identity records and near-mirror ones at four widths (where the pow rules' series
/// applies, s < 2^-4, and at 0.1 on both sides of that bound), alpha 0.5 in each.
std::vector<Rec> seriesRecords() {
    std::vector<Rec> recs = identityRecords();
    for (double width : {1e-3, 1e-2, 4e-2, 1e-1})
        for (const Rec& r : nearMirror(width, 100)) recs.push_back(r);
    for (Rec& r : recs) r.r[12] = 0.5f;
    return recs;
}

TEST(Rewrite, PowCosineAgreesWithPowToItsSeriesTruncation) {
    // log(1 - s) = 2 atanh(s / (s - 2)) is cut after z^11/11: below 1e-19 of the exponent
    // (s < 2^-4), so the result's relative error is below (n s / 2) 1e-19 <= 2.9e-17 here
    // (n <= 9000): an identity to double rounding, as the others.
    AccuracyRewrites only;
    only.lagrange = only.sqrt1pm1 = only.half_angle = false;
    const std::vector<Rec> recs = seriesRecords();  // the exponents below: 5000.5, 9000, 2500.5
    expectIdentity("return pow(max(0, NoH), 5000 + alpha)", only, recs);
    expectIdentity("return pow(clamp(NoH, 0, 1), 18000 * alpha)", only, recs);
    expectIdentity("return pow(max(NoH, 0), 2500.5)", only, recs);
    // V·R, R = 2 (N·L) N − L: a reflection of unit vectors is unit (the Phong lobes).
    expectIdentity("return pow(max(0, VoR), 5000 + alpha)", only, recs);
    // Not a unit cosine (NoH scaled): left as written.
    const std::string scaled = "return pow(max(0, 0.5 * NoH), 5000 + alpha)";
    EXPECT_EQ(printIr(testTerm(scaled, Precision::F64, &only)),
              printIr(testTerm(scaled, Precision::F64, nullptr)));
}

// Issue 9's remaining avoidable loss: a cosine-power lobe at n = 5000 near its peak. A float
// NoH near 1 is known to ~6e-8 and NoH^n multiplies that by n: ~3e-4; from |N x H|^2 the lobe
// is as accurate as exp allows.
TEST(Rewrite, CosinePowerLobeNearItsPeakInFloat) {
    std::vector<Rec> recs = nearMirror(1e-2, 400);
    for (Rec& r : recs) r.r[12] = 5000;
    const std::string body = "return pow(max(0, NoH), alpha)";
    AccuracyRewrites off = defaultAccuracyRewrites();
    off.pow_cosine = false;
    const Function f64 = loweredTerm(body, Precision::F64);
    const double on =
        maxFloatError(testTerm(body, Precision::F32, &defaultAccuracyRewrites()), f64, recs);
    const double without = maxFloatError(testTerm(body, Precision::F32, &off), f64, recs);
    std::printf("NoH^5000 near its peak, float vs exact: %.3g (without pow_cosine %.3g)\n", on,
                without);
    EXPECT_LE(on, 1e-5);
    EXPECT_GT(without, 1e-4);
}

// 1 - exp(-x) near x = 0 in float: exp(-x) near 1 is known to ~6e-8 absolute, so the difference
// is off by ~6e-8 / x (0 below x = 2^-25); by the series it keeps x's accuracy.
TEST(Rewrite, OneMinusExpNearZeroInFloat) {
    std::vector<Rec> recs = identityRecords();
    std::mt19937_64 g(9);
    std::uniform_real_distribution<double> u(0, 1);
    for (Rec& r : recs) r.r[12] = static_cast<float>(std::pow(10.0, -8 + 7 * u(g)));
    const std::string body = "return 1 - exp(-alpha * max(NoL, 0.5))";
    AccuracyRewrites off = defaultAccuracyRewrites();
    off.expm1 = false;
    const Function f64 = loweredTerm(body, Precision::F64);
    const double on =
        maxFloatError(testTerm(body, Precision::F32, &defaultAccuracyRewrites()), f64, recs);
    const double without = maxFloatError(testTerm(body, Precision::F32, &off), f64, recs);
    std::printf("1 - exp(-x) at x in [1e-8, 1e-1], float vs exact: %.3g (without expm1 %.3g)\n", on,
                without);
    EXPECT_LE(on, 1e-6);
    EXPECT_GT(without, 1e-2);
}

TEST(Rewrite, PowOneMinusAgreesWithPowToItsSeriesTruncation) {
    // As pow_cosine's series: the result's relative error is below (n |d|) 1e-19, here at most
    // 3000.5 * 2^-4 * 1e-19 = 1.9e-17 (|d| < 2^-4).
    AccuracyRewrites only;
    only.lagrange = only.sqrt1pm1 = only.half_angle = only.pow_cosine = false;
    const std::vector<Rec> recs = seriesRecords();
    expectIdentity("return pow(max(0, 1 - (1 - NoH) * alpha), 3000 + alpha)", only, recs);
    // d < 0 (a base above 1), small enough not to overflow: 1.001^3000 = e^3.
    expectIdentity("return pow(1 - (NoH - 1) * alpha * 0.001, 3000 + alpha)", only, recs);
    // Not one minus something: left as written.
    const std::string other = "return pow(2 - NoH, 3000 + alpha)";
    EXPECT_EQ(printIr(testTerm(other, Precision::F64, &only)),
              printIr(testTerm(other, Precision::F64, nullptr)));
}

// The Heidrich-Seidel lobe at n = 5000 near its peak (VoT = -LoT): its base as a difference of
// two products near 1 (heidrich_seidel_unguarded, TERMS.md's form) against the library's
// 1 - (lt + vt)^2 / (1 + lt vt + sin_l sin_v) taken through pow_one_minus.
TEST(Rewrite, HeidrichSeidelNearItsPeakInFloat) {
    std::mt19937_64 g(5);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Rec> recs;
    const double nn[3] = {0, 0, 1};
    for (int i = 0; i < 400; ++i) {
        const double t = 1.3 * u(g), p = 2 * M_PI * u(g), d = 0.04 * (u(g) - 0.5);
        const double l[3] = {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
        double v[3] = {-l[0] + d, l[1], l[2]};  // mirrored across the plane normal to T = x
        const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        for (double& c : v) c /= len;
        recs.push_back(rec(nn, l, v, 5000));  // T = (1, 0, 0); the exponent n = 5000
    }
    const double lib = maxFloatError("heidrich_seidel", recs);
    const double as_written = maxFloatError(term("heidrich_seidel_unguarded", Precision::F32),
                                            term("heidrich_seidel", Precision::F64), recs);
    std::printf(
        "heidrich_seidel n = 5000 near its peak, float vs exact: %.3g (as TERMS.md writes "
        "it %.3g)\n",
        lib, as_written);
    EXPECT_LE(lib, 1e-5);
    EXPECT_GT(as_written, 1e-4);
}

// A material of the engine-form GGX bakes alpha in: a2 - 1 is then a constant expression. Folded
// to one float before split_square sees it (the order testTerm takes), its rounding, ~3e-8
// against alpha^2 = 1e-6, is the very cancellation the rule removes; optimize(), the pipeline
// every model and material goes through, rewrites before it folds.
TEST(Rewrite, EngineFormGgxWithAConstantAlphaKeepsItsAccuracyThroughThePipeline) {
    std::string body = kEngineGgx;
    body.replace(body.find("alpha * alpha"), 13, "0.001 * 0.001");
    const std::vector<Rec> recs = nearMirror(1e-3, 400);
    const Function f64 = loweredTerm(body, Precision::F64);
    const double piped = maxFloatError(optimize(loweredTerm(body, Precision::F32)), f64, recs);
    const double folded_first =
        maxFloatError(testTerm(body, Precision::F32, &defaultAccuracyRewrites()), f64, recs);
    std::printf(
        "engine-form ggx, alpha the constant 1e-3, float vs exact: %.3g (folded before "
        "the rewrite %.3g)\n",
        piped, folded_first);
    EXPECT_LE(piped, 1e-6);
    EXPECT_GT(folded_first, 1e-3);
}

// ---- avoidable error -------------------------------------------------------------------------

AccuracyReport judge(const Function& f32, const Function& f64) {
    std::vector<ParamSpec> params = f64.params;
    SampleSet s = nearMirrorSamples(params, 300, 5);
    std::vector<double> got(s.count() * 3);
    for (size_t i = 0; i < s.count(); ++i) {
        float g[3];
        evaluateF32(f32, s.record(i), g);
        for (int c = 0; c < 3; ++c) got[i * 3 + c] = g[c];
    }
    return judgeAccuracy(f64, s, std::vector<std::string>(s.count(), "near_mirror"),
                         {{Backend::Cpu, got}}, AccuracyOptions{});
}

AccuracyReport judge(const std::string& name) {
    return judge(term(name, Precision::F32), term(name, Precision::F64));
}

TEST(Avoidable, FailsOnGgxUnrewrittenAndPassesOnGgx) {
    const AccuracyReport u = judge("ggx_unrewritten"), g = judge("ggx");
    std::printf("%s", accuracyMarkdown({{"ggx_unrewritten", u}, {"ggx", g}}).c_str());
    EXPECT_TRUE(u.fails());
    EXPECT_FALSE(g.fails());
    EXPECT_TRUE(judge("beckmann_unrewritten").fails());
    EXPECT_FALSE(judge("beckmann").fails());
}

TEST(Avoidable, EngineFormGgxPassesOnlyWithSplitSquare) {
    AccuracyRewrites off;
    off.split_square = false;
    const Function f64 = testTerm(kEngineGgx, Precision::F64, nullptr);
    EXPECT_TRUE(judge(testTerm(kEngineGgx, Precision::F32, &off), f64).fails());
    EXPECT_FALSE(
        judge(testTerm(kEngineGgx, Precision::F32, &defaultAccuracyRewrites()), f64).fails());
}

// ---- the terms' own rewrites (their doc comments) ----------------------------------------

/// A record of any length: N, L, V, T, then the parameters in order.
using AnyRec = std::vector<float>;

/// The largest float relative error against the exact value over every channel of `recs` where
/// the inputs allow float accuracy (kappa · u <= 1e-6).
double maxFloatErrorAny(const Function& f32, const Function& f64, const std::vector<AnyRec>& recs) {
    ExactEvaluator ex(f64);
    double worst = 0;
    for (const AnyRec& r : recs) {
        float got[3];
        evaluateF32(f32, r.data(), got);
        const ExactSample e = ex.sample(r.data());
        for (int c = 0; c < 3; ++c) {
            if (e.value[c] == 0 || !(e.kappa[c] * kFloatUnitRoundoff <= 1e-6)) continue;
            worst = std::max(worst, std::fabs(got[c] - e.value[c]) / std::fabs(e.value[c]));
        }
    }
    return worst;
}

/// A term of its own small program (the form a library term had before its rewrite), through
/// the same pipeline as the library's.
Function ownTerm(const std::string& text, const std::string& name, Precision p) {
    static std::map<std::string, std::unique_ptr<Program>> progs;
    auto& prog = progs[text];
    if (!prog) prog = loadProgramFromText("own.facet", text);
    return optimize(lowerTerm(*prog->terms.at(name), p, false));
}

std::array<double, 3> unitOf(std::array<double, 3> v) {
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (double& c : v) c /= len;
    return v;
}

/// N random; L and V just above the horizon at opposite azimuths (elevations and the azimuth
/// gap log-uniform in [1e-7, 1e-2]): L close to -V, both grazing, G near its maximum.
std::vector<AnyRec> grazingOppositeRecords(size_t n, uint64_t seed) {
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> gauss;
    std::vector<AnyRec> out;
    for (size_t i = 0; i < n; ++i) {
        const std::array<double, 3> nn = unitOf({gauss(g), gauss(g), gauss(g)});
        const std::array<double, 3> a = std::fabs(nn[0]) < 0.9 ? std::array<double, 3>{1, 0, 0}
                                                               : std::array<double, 3>{0, 1, 0};
        const std::array<double, 3> t =
            unitOf({nn[1] * a[2] - nn[2] * a[1], nn[2] * a[0] - nn[0] * a[2],
                    nn[0] * a[1] - nn[1] * a[0]});
        const std::array<double, 3> b = {nn[1] * t[2] - nn[2] * t[1], nn[2] * t[0] - nn[0] * t[2],
                                         nn[0] * t[1] - nn[1] * t[0]};
        auto logU = [&] { return std::pow(10.0, -7 + 5 * u(g)); };
        const double phi = 2 * M_PI * u(g), e1 = logU(), e2 = logU();
        const double phi_v = phi + M_PI + (u(g) < 0.5 ? -1 : 1) * logU();
        std::array<double, 3> l, v;
        for (int c = 0; c < 3; ++c) {
            l[c] = std::cos(phi) * t[c] + std::sin(phi) * b[c] + e1 * nn[c];
            v[c] = std::cos(phi_v) * t[c] + std::sin(phi_v) * b[c] + e2 * nn[c];
        }
        l = unitOf(l), v = unitOf(v);
        AnyRec r(12, 0.0f);
        for (int c = 0; c < 3; ++c) {
            r[c] = static_cast<float>(nn[c]);
            r[3 + c] = static_cast<float>(l[c]);
            r[6 + c] = static_cast<float>(v[c]);
            r[9 + c] = static_cast<float>(t[c]);
        }
        out.push_back(r);
    }
    return out;
}

// kelemen's G, NoL NoV / VoH^2, at grazing L ≈ -V: computed as 4 m (N·s - m) / (s·s) it keeps
// float accuracy where G itself is insensitive to its inputs; the form TERMS.md writes (the
// unguarded term) lost 3.4e-4 in the lab there.
// The exact value is the unguarded term's (the formula as TERMS.md writes it, in higher
// precision), so the test also checks the rewrite's identity: both directions are above the
// horizon here, where the guards change nothing.
TEST(TermRewrite, KelemenAtGrazingOppositeDirectionsInFloat) {
    const std::vector<AnyRec> recs = grazingOppositeRecords(2000, 11);
    const Function f64 = term("kelemen_unguarded", Precision::F64);
    const double lib = maxFloatErrorAny(term("kelemen", Precision::F32), f64, recs);
    const double as_written =
        maxFloatErrorAny(term("kelemen_unguarded", Precision::F32), f64, recs);
    std::printf("kelemen at grazing L ~ -V, float vs exact: %.3g (as TERMS.md writes it %.3g)\n",
                lib, as_written);
    EXPECT_LE(lib, 1e-5);
    EXPECT_GT(as_written, 1e-4);
}

/// N = z, H tilted from N, L and V mirrored about H with L·H = c; the parameters after T drawn
/// by `param` (one float at a time).
template <typename C, typename P>
std::vector<AnyRec> halfAngleRecords(size_t n, uint64_t seed, size_t params, C cosine, P param) {
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<AnyRec> out;
    for (size_t i = 0; i < n; ++i) {
        const double th = 0.5 * u(g), ph = 2 * M_PI * u(g);
        const std::array<double, 3> h = {std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                                         std::cos(th)};
        // p: a unit vector normal to h; L = c h + s p, V = c h - s p.
        const std::array<double, 3> p =
            unitOf({std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph), -std::sin(th)});
        const double c = cosine(g), s = std::sqrt(1 - c * c);
        AnyRec r(12 + params, 0.0f);
        r[2] = 1, r[9] = 1;
        for (int k = 0; k < 3; ++k) {
            r[3 + k] = static_cast<float>(c * h[k] + s * p[k]);
            r[6 + k] = static_cast<float>(c * h[k] - s * p[k]);
        }
        for (size_t k = 0; k < params; ++k) r[12 + k] = static_cast<float>(param(g, k));
        out.push_back(r);
    }
    return out;
}

// f82 near c = 1/7, where F = f82 may be small beside schlick(1/7): as written, a difference of
// two values near schlick(1/7) (2.9e-5 in the lab); the term computes f82 plus parts that vanish
// there, exactly factored.
TEST(TermRewrite, F82NearItsPeakInFloat) {
    std::uniform_real_distribution<double> u(0, 1);
    const std::vector<AnyRec> recs = halfAngleRecords(
        3000, 12, 6, [&](std::mt19937_64& g) { return 1.0 / 7 + 0.1 * (u(g) - 0.5); },
        [&](std::mt19937_64& g, size_t k) { return k < 3 ? u(g) : std::pow(u(g), 3.0); });
    const char* hoffman =
        "term F f82_as_written(f0: rgb in [0, 1], f82: rgb in [0, 1]) {\n"
        "    let c = clamp(LoH, 0, 1)\n"
        "    let schlick_c = f0 + (1 - f0) * pow(1 - c, 5)\n"
        "    let schlick_peak = f0 + (1 - f0) * pow(6 / 7, 5)\n"
        "    let a = (schlick_peak - f82) / ((1 / 7) * pow(6 / 7, 6))\n"
        "    return clamp(schlick_c - a * c * pow(1 - c, 6), 0, 1)\n}\n";
    // The exact value is the formula's as written, so that the rearrangement's identity is
    // checked too.
    const Function f64 = ownTerm(hoffman, "f82_as_written", Precision::F64);
    const double lib = maxFloatErrorAny(term("f82", Precision::F32), f64, recs);
    const double as_written =
        maxFloatErrorAny(ownTerm(hoffman, "f82_as_written", Precision::F32), f64, recs);
    std::printf("f82 near c = 1/7, float vs exact: %.3g (as written %.3g)\n", lib, as_written);
    EXPECT_LE(lib, 3e-6);
    EXPECT_GT(as_written, 2e-5);
    // Beyond c = 0.3 the term is the formula as written; over all of [0, 1] still accurate.
    const std::vector<AnyRec> all = halfAngleRecords(
        3000, 13, 6, [&](std::mt19937_64& g) { return u(g); },
        [&](std::mt19937_64& g, size_t k) { return k < 3 ? u(g) : std::pow(u(g), 3.0); });
    EXPECT_LE(maxFloatErrorAny(term("f82", Precision::F32), f64, all), 1e-5);
}

/// The exact conductor as Lagarde's memo and pbrt write it (the library's term before its two
/// rewrites below), a term of its own; c = LoH > 0 in these tests, where the library's guard
/// changes nothing.
const char* kConductorAsWritten =
    "term F conductor_as_written(n: rgb in [0.1, 3], k: rgb in [0, 5]) {\n"
    "    let c = LoH\n"
    "    let c2 = c * c\n"
    "    let s2 = 1 - c2\n"
    "    let t0 = n * n - k * k - s2\n"
    "    let a2b2 = sqrt(t0 * t0 + 4 * n * n * k * k)\n"
    "    let t1 = a2b2 + c2\n"
    "    let a = sqrt(0.5 * (a2b2 + t0))\n"
    "    let t2 = 2 * c * a\n"
    "    let rs = (t1 - t2) / (t1 + t2)\n"
    "    let t3 = c2 * a2b2 + s2 * s2\n"
    "    let t4 = t2 * s2\n"
    "    let rp = rs * (t3 - t4) / (t3 + t4)\n"
    "    return 0.5 * (rp + rs)\n}\n";

/// The library's conductor in float and the formula as written in float, each against the
/// formula as written evaluated exactly (so the rewrites' identity is checked too).
std::pair<double, double> conductorErrors(const std::vector<AnyRec>& recs) {
    const Function f64 = ownTerm(kConductorAsWritten, "conductor_as_written", Precision::F64);
    return {maxFloatErrorAny(term("conductor", Precision::F32), f64, recs),
            maxFloatErrorAny(ownTerm(kConductorAsWritten, "conductor_as_written", Precision::F32),
                             f64, recs)};
}

// conductor where t0 = n^2 - k^2 - s^2 < 0 (n below s, a small k): a^2 + b^2 + t0 cancels as
// written; the term writes it as a sum of non-negative parts.
TEST(TermRewrite, ConductorWithANegativeT0InFloat) {
    std::uniform_real_distribution<double> u(0, 1);
    const std::vector<AnyRec> recs = halfAngleRecords(
        3000, 14, 6, [&](std::mt19937_64& g) { return 0.2 + 0.75 * u(g); },
        [&](std::mt19937_64& g, size_t k) { return k < 3 ? 0.1 + 0.3 * u(g) : 0.1 * u(g); });
    const auto [lib, as_written] = conductorErrors(recs);
    std::printf("conductor with t0 < 0, float vs exact: %.3g (as written %.3g)\n", lib, as_written);
    EXPECT_LE(lib, 2e-6);
    EXPECT_GT(as_written, 4e-6);
}

// conductor near an index-matched metal (n close to 1, k small, c close to 1): F is small, about
// ((n - c)^2 + k^2) / 4, and Rs's numerator a^2 + b^2 + c^2 - 2 a c, as written, is a
// difference of two values near 2 (4.0e-4 relative in the lab, stream v2); the term computes it
// as (a - c)^2 + b^2. k >= 0.03 keeps the samples well conditioned (k^2 above (n - c)^2, kappa
// a few), so that the exact evaluator's filter keeps them.
TEST(TermRewrite, ConductorNearlyIndexMatchedInFloat) {
    std::uniform_real_distribution<double> u(0, 1);
    const std::vector<AnyRec> recs = halfAngleRecords(
        3000, 15, 6, [&](std::mt19937_64& g) { return 1 - 0.02 * u(g); },
        [&](std::mt19937_64& g, size_t k) {
            return k < 3 ? 0.99 + 0.02 * u(g) : 0.03 + 0.03 * u(g);
        });
    const auto [lib, as_written] = conductorErrors(recs);
    std::printf("conductor near index-matched, float vs exact: %.3g (as written %.3g)\n", lib,
                as_written);
    // The samples kept have kappa u <= 1e-6 (kappa <= 17, mostly F's sensitivity to c near
    // n = c); the few ulps by which the float LoH and a miss theirs move F by up to about
    // 2 kappa u there: the limit is 4 kappa u at the largest kappa kept.
    EXPECT_LE(lib, 4e-6);
    EXPECT_GT(as_written, 2e-5);
}

}  // namespace
}  // namespace facet::rt
