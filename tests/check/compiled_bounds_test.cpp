// The compiled running error analysis (the cpp-bounds target) against the IR interpreter
// (evaluateWithBounds, the oracle): the same value (a NaN as any NaN), bound and instability
// flag, bit for bit,
// for every standard model and a model using every IR operation, over the generated samples
// (their edge regions are where the horizon rule's guard and the selects go unstable) and
// records built to break things (NaN, infinities, zero and below-horizon vectors, parameters
// out of range). Both call templates/cpp/facet_bounds.h, so a difference is an emitter bug.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "../support/test_util.h"
#include "facet/runtime/check.h"

namespace facet::rt {
namespace {

using test::bitsOf;

/// The generated samples plus hostile records, `stride` floats each.
std::vector<float> recordsFor(const Function& fn, size_t count) {
    SampleSet s = generateSamples(paramSpecs(fn), count, 7);
    std::vector<float> rec = s.data;
    const uint32_t stride = s.stride;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const float hostile[] = {nan, inf, -inf, 0.0f, -0.0f, 1e-30f, -1.0f, 1e30f, 2.0f, 0.5f};
    // Each hostile value into each lane of a copy of an ordinary record.
    for (uint32_t lane = 0; lane < stride; ++lane)
        for (float h : hostile) {
            const size_t at = rec.size();
            rec.insert(rec.end(), s.data.begin(), s.data.begin() + stride);
            rec[at + lane] = h;
        }
    // Below the horizon, on it, and all zero.
    for (float z : {-0.5f, 0.0f, 1e-8f}) {
        const size_t at = rec.size();
        rec.insert(rec.end(), s.data.begin() + stride, s.data.begin() + 2 * stride);
        rec[at + 3] = 0, rec[at + 4] = 0, rec[at + 5] = z;  // L
        rec[at + 0] = 0, rec[at + 1] = 0, rec[at + 2] = 1;  // N
    }
    rec.insert(rec.end(), stride, 0.0f);
    return rec;
}

struct Tally {
    size_t records = 0, unstable = 0, infinite = 0, transcendental = 0;
    std::set<Op> ops;
};

/// want and got agree bit for bit (a NaN value as any NaN), at most five failures reported.
void expectBatchesEqual(const Function& fn, const std::vector<const UlpTable*>& tables,
                        const BoundsBatch& want, const BoundsBatch& got, size_t n) {
    size_t bad = 0;
    for (size_t i = 0; i < n && bad < 5; ++i) {
        for (int c = 0; c < 3; ++c) {
            const size_t v = i * 3 + c;
            // A NaN value equals any NaN: IEEE 754 leaves the sign and payload of a NaN result
            // unspecified, and a compiler may swap the operands of a commutative operation
            // (which NaN propagates). Only values carry NaN: bounds turn it into +Inf.
            const bool both_nan = std::isnan(want.value[v]) && std::isnan(got.value[v]);
            if (!both_nan && bitsOf(want.value[v]) != bitsOf(got.value[v]))
                ++bad, ADD_FAILURE() << fn.name << " record " << i << " lane " << c << ": value "
                                     << got.value[v] << ", interpreter " << want.value[v];
            for (size_t t = 0; t < tables.size(); ++t)
                if (bitsOf(want.bound[t][v]) != bitsOf(got.bound[t][v]))
                    ++bad, ADD_FAILURE() << fn.name << " record " << i << " lane " << c << " "
                                         << tables[t]->name << ": bound " << got.bound[t][v]
                                         << ", interpreter " << want.bound[t][v];
        }
        for (size_t t = 0; t < tables.size(); ++t)
            if (want.unstable[t][i] != got.unstable[t][i])
                ++bad, ADD_FAILURE() << fn.name << " record " << i << " " << tables[t]->name
                                     << ": unstable " << int(got.unstable[t][i]) << ", interpreter "
                                     << int(want.unstable[t][i]);
    }
}

/// Compares the two analyses of `fn` bit for bit on its records.
void expectSame(const Function& fn, FacetBoundsFn compiled, Tally* tally) {
    ASSERT_TRUE(compiled) << fn.name << ": no compiled bounds";
    const uint32_t stride = RecordLayout::of(fn).floats;
    const std::vector<float> rec = recordsFor(fn, 3000);
    const size_t n = rec.size() / stride;
    const std::vector<const UlpTable*> tables = {&lavapipeUlps(), &glibcUlps()};
    BoundsBatch want;
    interpretBoundsBatch(fn, rec.data(), stride, n, tables, &want);
    // As facet check runs it: a function without transcendentals is analysed for one table and
    // copied to the other, which the interpreter, table by table, checks; and both tables in
    // one pass of the compiled function whatever it reads (its own copy for one that reads no
    // table).
    for (bool reads : {usesTranscendentals(fn), true}) {
        BoundsBatch got;
        evaluateBoundsBatch(compiled, rec.data(), stride, n, tables, &got, 2, reads);
        expectBatchesEqual(fn, tables, want, got, n);
    }
    tally->records += n;
    for (size_t t = 0; t < tables.size(); ++t)
        for (size_t i = 0; i < n; ++i) {
            tally->unstable += want.unstable[t][i];
            for (int c = 0; c < 3; ++c) tally->infinite += std::isinf(want.bound[t][i * 3 + c]);
        }
    tally->transcendental += usesTranscendentals(fn);
    for (const Node& nd : fn.nodes) tally->ops.insert(nd.op);
}

TEST(CompiledBounds, UlpOfIsNextafterMinusTheValue) {
    // The interpreter's former definition (glibc's nextafter), over a stride of all floats and
    // the special ones.
    auto reference = [](float v) {
        const float a = std::fabs(v);
        if (!std::isfinite(a)) return std::numeric_limits<double>::infinity();
        return static_cast<double>(std::nextafter(a, std::numeric_limits<float>::infinity())) - a;
    };
    std::vector<uint32_t> bits = {0,          1,          0x007fffff, 0x00800000,
                                  0x3f800000, 0x7f7fffff, 0x7f800000, 0x7fc00000,
                                  0x80000000, 0xff7fffff, 0xff800000};
    for (uint64_t b = 0; b <= 0xffffffffull; b += 9973) bits.push_back(static_cast<uint32_t>(b));
    for (uint32_t b : bits) {
        float f;
        std::memcpy(&f, &b, sizeof f);
        ASSERT_EQ(bitsOf(errb::ulpOf(f)), bitsOf(reference(f))) << std::hex << b;
    }
}

TEST(CompiledBounds, EveryStandardModelMatchesTheInterpreterBitForBit) {
    auto prog = loadProgram({});
    std::string err;
    UnitCode code;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, true)[0], true, "", &code, &err)) << err;
    ASSERT_GE(code.f64.size(), 15u);
    EXPECT_EQ(code.bounds.size(), code.f64.size());
    Tally tally;
    for (const Function& fn : code.f64) expectSame(fn, code.bounds.find(fn), &tally);
    // The records reach the paths that matter: unstable branches, unbounded results, and the
    // transcendental models.
    EXPECT_GT(tally.unstable, 100u);
    EXPECT_GT(tally.infinite, 0u);
    EXPECT_GE(tally.transcendental, 2u);
}

// Every IR operation, in one model compiled as a user's file (the cached shared object's
// table, found by its symbol). `w` puts library calls downstream of others, where the two
// tables' operand bounds differ and the second table's corners cannot be the first's.
const char* kEveryOp = R"(
model every_op {
    param k: float in [0.01, 4] = 1
    param flag: bool = true
    param tint: rgb in [0, 1] = (0.5, 0.25, 0.75)
    let a = log(1 + k * NoL) + log2(2 + NoV)
    let b = erf(k * (NoL - NoV))
    let c = exp(-k * NoH) * exp2(LoH - 1)
    let d = pow(NoH, k * 8)
    let e = abs(b) + min(a, k) - max(-a, NoV)
    let t = (NoL < 0.5 || !(NoV >= k)) && NoH != LoH && flag && !(VoH == 0.25) && LoH <= 0.9
    let u = (NoL > NoV && t) || (!(NoL > NoV) && (flag || NoV < 0.3))
    let s = u ? sqrt(NoL * NoV) : c / (1 + d)
    let w = pow(exp(-k * NoL), 1.5 + NoV) + sqrt(log(2 + k * NoV)) + erf(exp2(NoH) - 1.5)
    brdf = tint * (s + e * 0.1 + b + w) / PI
}
)";

TEST(CompiledBounds, EveryOperationMatchesTheInterpreterBitForBit) {
    const std::string dir = test::makeTempDir("facet_bounds");
    const std::string path = dir + "/every_op.facet";
    ASSERT_TRUE(test::writeText(path, kEveryOp));
    auto prog = loadProgram({path});
    std::string err;
    UnitCode code;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, false)[0], false, dir + "/cache", &code, &err)) << err;
    ASSERT_EQ(code.f64.size(), 1u);
    Tally tally;
    expectSame(code.f64[0], code.bounds.find(code.f64[0]), &tally);
    // With the standard library's, every operation the IR has is compared somewhere; this
    // model alone has all but the ones listed.
    UnitCode lib;
    auto std_prog = loadProgram({});
    ASSERT_TRUE(prepareUnit(unitsOf(*std_prog, true)[0], true, "", &lib, &err)) << err;
    for (const Function& fn : lib.f64)
        for (const Node& nd : fn.nodes) tally.ops.insert(nd.op);
    for (int op = 0; op <= static_cast<int>(Op::Select); ++op)
        EXPECT_TRUE(tally.ops.count(static_cast<Op>(op))) << opName(static_cast<Op>(op));
    EXPECT_GT(tally.unstable, 0u);
}

TEST(CompiledBounds, AnotherLoweringIsNotFound) {
    auto prog = loadProgram({});
    std::string err;
    UnitCode code;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, true)[0], true, "", &code, &err)) << err;
    Function fn = code.f64[0];
    EXPECT_TRUE(code.bounds.find(fn));
    fn.nodes.push_back(fn.nodes.back());  // not the lowering the table was emitted from
    EXPECT_FALSE(code.bounds.find(fn));
    fn.name = "no such model";
    EXPECT_FALSE(code.bounds.find(fn));
}

}  // namespace
}  // namespace facet::rt
