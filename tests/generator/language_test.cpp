// The description language end to end: what parses, what it means, what travels into output.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "../support/test_util.h"
#include "facet/driver.h"
#include "facet/emit.h"
#include "facet/lower.h"
#include "facet/passes.h"

namespace facet {
namespace {

TEST(Language, StandardLibraryLoadsWithEveryTermOfTermsMd) {
    auto p = loadProgram({});
    // TERMS.md, table by table.
    for (const char* t : {"lambert",
                          "lommel_seeliger",
                          "oren_nayar",
                          "phong",
                          "phong_normalized",
                          "modified_phong",
                          "blinn_phong",
                          "blinn_phong_normalized",
                          "blinn_phong_normalized_approx",
                          "heidrich_seidel",
                          "blinn_phong_ndf",
                          "beckmann",
                          "ggx",
                          "ggx_aniso",
                          "implicit",
                          "cook_torrance",
                          "kelemen",
                          "neumann",
                          "schlick_beckmann",
                          "schlick_ggx",
                          "smith_beckmann",
                          "smith_beckmann_rational",
                          "smith_ggx",
                          "smith_ggx_correlated",
                          "smith_ggx_correlated_fast",
                          "one",
                          "constant",
                          "schlick",
                          "schlick_f90",
                          "schlick_sg",
                          "dielectric",
                          "conductor",
                          "f82"})
        EXPECT_TRUE(p->terms.count(t)) << t;
    EXPECT_TRUE(p->models.count("standard"));
}

TEST(Language, ImportsResolveRelativeToTheImportingFile) {
    std::string dir = test::makeTempDir("facet_lang");
    mkdir((dir + "/lib").c_str(), 0777);
    test::writeText(dir + "/lib/my_terms.facet",
                    "/// A flat lobe.\nterm specular flat(k: float) { return k }\n");
    test::writeText(dir + "/main.facet",
                    "import \"lib/my_terms.facet\"\nmodel m { brdf = flat(0.5) }\n");
    auto p = loadProgram({dir + "/main.facet"});
    EXPECT_TRUE(p->terms.count("flat"));
    EXPECT_TRUE(p->models.count("m"));
    // Importing the same file twice (by two spellings) loads it once: no duplicate definition.
    test::writeText(dir + "/twice.facet",
                    "import \"lib/my_terms.facet\"\nimport \"./lib/../lib/my_terms.facet\"\n");
    EXPECT_NO_THROW(loadProgram({dir + "/twice.facet"}));
}

TEST(Language, DocCommentsTravelIntoEveryTarget) {
    auto p = loadProgramFromText(
        "doc.facet",
        "/// Sheen-less velvet, for testing docs.\nmodel velvet {\n"
        "  /// The base colour.\n  param c: rgb = (0.5, 0.5, 0.5)\n  brdf = lambert(c) }\n");
    auto out = emitUnits(unitsOf(*p, false), {});
    ASSERT_FALSE(out.empty());
    for (const auto& f : out) {
        if ((f.path.find("velvet") != std::string::npos ||
             f.path.find("doc") != std::string::npos) &&
            f.path.find("_abi.cpp") == std::string::npos) {
            EXPECT_NE(f.contents.find("Sheen-less velvet"), std::string::npos) << f.path;
        }
    }
    EXPECT_EQ(p->models.at("velvet")->params[0].doc, "The base colour.");
}

TEST(Language, FloatBroadcastsToRgbAndChannelsSelect) {
    auto p = loadProgramFromText("mix.facet",
                                 "model m { param c: rgb = (0.25, 0.5, 0.75)\n"
                                 "  let x = c * 2 + 1\n  brdf = (x.r, x.g * NoL, c.b) }");
    Function fn = optimize(lowerModel(*p->models.at("m"), Precision::F64));
    EXPECT_EQ(fn.outputs.size(), 3u);
    EXPECT_EQ(fn.params.size(), 1u);
    EXPECT_EQ(fn.params[0].default_value[2], 0.75);
}

TEST(Language, MaterialsTakeDefaultsForUnnamedParameters) {
    auto p = loadProgramFromText(
        "mat.facet",
        "model m { param a: float in [0, 1] = 0.25\n param b: float in [0, 1] = 0.5\n"
        "  brdf = a + b }\nmaterial half = m(b = 1)\n"
        "scene s { materials = [half]\n tolerance = 0.01 }");
    Function fn = optimize(lowerMaterial(*p->materials.at("half"), Precision::F64));
    // brdf = 0.25 + 1 folds to one constant.
    bool found = false;
    for (const Node& n : fn.nodes) found |= n.op == Op::Const && n.value == 1.25;
    EXPECT_TRUE(found) << printIr(fn);
    EXPECT_EQ(p->scenes.at("s")->tolerance, 0.01);
}

TEST(Language, BoolParametersConditionalsAndComparisons) {
    auto p = loadProgramFromText("b.facet",
                                 "model m { param two: bool = true\n param k: float in [0, 2] = 1\n"
                                 "  brdf = two && k > 0.5 ? k : select(!two, 0.25, NoL) }");
    auto out = emitUnits(unitsOf(*p, false), {});
    EXPECT_FALSE(out.empty());
}

TEST(Language, CommentsAndOptionalSemicolons) {
    EXPECT_NO_THROW(loadProgramFromText("c.facet",
                                        "/* block\n comment */ model m { // line\n"
                                        "  let a = 1; let b = a * 2;\n brdf = b * NoL; }"));
}

}  // namespace
}  // namespace facet
