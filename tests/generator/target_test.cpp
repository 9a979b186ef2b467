// The target registry (facet/target.h): a new target is one registration, and it sees the same
// lowered functions as the generator's own targets.
#include "facet/target.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "facet/program.h"

namespace facet {
namespace {

TEST(Targets, TheGeneratorRegistersItsThreeInOrder) {
    ASSERT_GE(targets().size(), 3u);
    EXPECT_EQ(targets()[0].name, "glsl");
    EXPECT_EQ(targets()[1].name, "cpp");
    EXPECT_EQ(targets()[2].name, "cpp-double");
    EXPECT_NE(findTarget("cpp"), nullptr);
    EXPECT_EQ(findTarget("fortran"), nullptr);
}

TEST(Targets, ARegisteredTargetIsEmittedWithNoOtherChange) {
    // A toy target writing one line per function: its name and node count in each precision.
    registerTarget({"count",
                    "node counts (test)",
                    {"count_reserved"},
                    [](UnitFunctions& u, const std::vector<std::string>&,
                       std::vector<OutputFile>* out, std::string* summary) {
                        std::string text;
                        const auto& f32 = u.of(Precision::F32);
                        const auto& f64 = u.of(Precision::F64);
                        for (size_t i = 0; i < f32.size(); ++i)
                            text += f32[i].name + " " + std::to_string(f32[i].nodes.size()) + " " +
                                    std::to_string(f64[i].nodes.size()) + "\n";
                        out->push_back({"count/" + u.unit().name + ".txt", text});
                        if (summary) *summary += "count: done\n";
                    }});
    auto prog = loadProgramFromText(
        "t.facet", "model m { param count_reserved: float = 1\n brdf = count_reserved * NoL }");
    std::string summary;
    auto out = emitUnits(unitsOf(*prog, false), {{"count"}}, &summary);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].path, "count/t.txt");
    EXPECT_NE(out[0].contents.find("m "), std::string::npos);
    EXPECT_EQ(summary, "count: done\n");
    // Its reserved word now renames a parameter in every target, so names agree everywhere.
    auto cpp = emitUnits(unitsOf(*prog, false), {{"cpp"}});
    EXPECT_NE(cpp[0].contents.find("count_reserved_v"), std::string::npos);
    // `all` (no list) includes it, after the generator's own.
    auto all = emitUnits(unitsOf(*prog, false), {});
    EXPECT_EQ(all.back().path, "count/t.txt");
    // Gone again for the other tests of this process.
    EXPECT_TRUE(unregisterTarget("count"));
    EXPECT_EQ(findTarget("count"), nullptr);
}

TEST(Targets, AnUnknownTargetIsRefused) {
    auto prog = loadProgramFromText("t.facet", "model m { brdf = NoL }");
    EXPECT_THROW(emitUnits(unitsOf(*prog, false), {{"fortran"}}), std::invalid_argument);
}

}  // namespace
}  // namespace facet
