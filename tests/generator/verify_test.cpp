// The IR verifier (facet/verify.h): every standard function passes it after every pass, and
// each invariant, broken on purpose in a small hand-built function, is reported.
#include "facet/verify.h"

#include <gtest/gtest.h>

#include "facet/driver.h"
#include "facet/passes.h"

namespace facet {
namespace {

// f(x) = select(NoL > 0, NoL * 2, 0) over the Input N.x: the smallest function that has every
// kind of node the invariants speak of (leaf, arithmetic, comparison, select, guard).
Function small() {
    Function fn;
    fn.name = "small";
    Builder b(fn, false, false);
    Node in;
    in.op = Op::Input;
    in.index = 0;
    uint32_t x = b.add(in);
    uint32_t two = b.constant(2);
    uint32_t zero = b.constant(0);
    uint32_t prod = b.op(Op::Mul, x, two);
    uint32_t pos = b.op(Op::Gt, x, zero);
    uint32_t sel = b.op(Op::Select, pos, prod, zero);
    fn.outputs = {sel};
    fn.guard = pos;
    return fn;
}

TEST(Verify, AWellFormedFunctionPasses) {
    EXPECT_EQ(verifyFunction(small()), "");
}

TEST(Verify, EveryStandardFunctionPassesAfterEveryPass) {
    auto prog = loadProgram({});
    size_t checked = 0;
    for (Precision p : {Precision::F32, Precision::F64})
        for (const Function& fn : functionsOf(unitsOf(*prog, true)[0], p)) {
            Function f = fn;
            for (auto pass : {foldConstants, lowerIntegerPowers, eliminateCommonSubexpressions,
                              eliminateDeadCode}) {
                f = pass(f);
                ASSERT_EQ(verifyFunction(f), "") << fn.name;
            }
            ++checked;
        }
    EXPECT_GT(checked, 100u);  // every term, Vis form, model and material, in both precisions
}

// Each case breaks one invariant of small() and names the words the report must contain.
struct Broken {
    const char* what;
    void (*breakIt)(Function&);
    const char* expected;
};

TEST(Verify, EachBrokenInvariantIsReported) {
    const Broken cases[] = {
        {"operand after its user", [](Function& f) { f.nodes[3].a = 5; }, "does not precede"},
        {"dangling operand", [](Function& f) { f.nodes[3].b = 99; }, "does not precede"},
        {"a select without its third operand", [](Function& f) { f.nodes[5].c = kNone; },
         "operand 2 missing"},
        {"an operand beyond the arity", [](Function& f) { f.nodes[3].c = 0; }, "beyond its arity"},
        {"a bool read as a float",
         [](Function& f) {
             f.nodes[5].op = Op::Mul;  // gt * mul
             f.nodes[5].b = 3, f.nodes[5].a = 4, f.nodes[5].c = kNone;
         },
         "reads a bool"},
        {"branches of two types", [](Function& f) { f.nodes[5].b = 4; }, "different types"},
        {"a select on a float", [](Function& f) { f.nodes[5].a = 3; }, "not a bool"},
        {"a comparison not marked bool", [](Function& f) { f.nodes[4].is_bool = false; },
         "not marked"},
        {"an input beyond the geometry", [](Function& f) { f.nodes[0].index = 12; },
         "geometry floats"},
        {"a parameter that does not exist", [](Function& f) { f.nodes[0].op = Op::Param; },
         "parameter lane"},
        {"two outputs", [](Function& f) { f.outputs.push_back(3); }, "2 outputs"},
        {"a bool output", [](Function& f) { f.outputs = {4}; }, "is a bool"},
        {"a float guard", [](Function& f) { f.guard = 3; }, "guard"},
    };
    for (const Broken& c : cases) {
        Function f = small();
        c.breakIt(f);
        std::string got = verifyFunction(f);
        EXPECT_NE(got.find(c.expected), std::string::npos) << c.what << ": got '" << got << "'";
        EXPECT_THROW(verifyOrThrow(f, "test"), IrError) << c.what;
    }
}

}  // namespace
}  // namespace facet
