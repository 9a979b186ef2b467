// Scenes (docs/SCENES.md): the variants' lowering against closed forms, the choice's
// properties (a tighter budget never selects a cheaper variant; a variant built to exceed the
// budget is never chosen), `facet emit --scene` (only the functions the scene uses,
// byte-identical output) and `facet check --scene` on lavapipe and the CPU. Sample counts are
// small: the suite runs in seconds.
#include "facet/runtime/scene.h"

#include <dirent.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "../support/test_util.h"
#include "facet/lower.h"
#include "facet/passes.h"
#include "facet/program.h"
#include "facet/runtime/judge.h"

namespace facet::rt {
namespace {

std::string facet() {
    return FACET_BINARY;
}

const std::string kExamples = std::string(FACET_SOURCE_DIR) + "/examples/scenes/";

// A model with an exact dielectric Fresnel under GGX and a Lambert base, and a user term that
// declares @approximates(dielectric) but is far off: F = 0.5 everywhere (the exact dielectric
// at normal incidence is ((ior - 1) / (ior + 1))^2 = 0.04 for ior 1.5). It is the cheapest F.
const char* kBadFresnel = R"(
@approximates(dielectric)
term F flat_half(@role(reflectance) f0: rgb in [0, 1]) {
    return 0.5
}

model coated {
    param albedo: rgb in [0, 1] = (0.5, 0.5, 0.5)
    param ior: float in [1, 3] = 1.5
    @role(roughness)
    param roughness: float in [0.045, 1] = 0.5
    let alpha = roughness * roughness
    brdf = lambert(albedo) + microfacet(ggx(alpha), smith_ggx_correlated(alpha), dielectric(ior))
}

material coated_white = coated(albedo = (0.8, 0.8, 0.8), roughness = 0.4)
material clear_coat = coated(albedo = (0, 0, 0), roughness = 0.3)

scene s {
    materials = [coated_white, clear_coat]
    tolerance = 0.01
    domain { NoV >= 0.1  NoL >= 0.1 }
}
)";

SceneOptions small() {
    SceneOptions o;
    o.samples = 512;
    return o;
}

// One record: N = z, L and V in the xz plane at the given angles from N (radians), T = x.
std::vector<double> record(double theta_l, double theta_v) {
    return {
        0, 0, 1, std::sin(theta_l), 0, std::cos(theta_l), -std::sin(theta_v), 0, std::cos(theta_v),
        1, 0, 0};
}

const Expr* findCall(const Expr& e, const std::string& name) {
    if (e.kind == Expr::Kind::Call && e.name == name) return &e;
    for (const auto& a : e.args)
        if (const Expr* f = findCall(*a, name)) return f;
    return nullptr;
}

// The variant's lowering: dielectric(ior) swapped for schlick(f0) takes f0 = ((ior - 1) / (ior +
// 1))^2, so at L = V = N (LoH = 1, where Schlick's F is f0 exactly) the specular term of the
// variant equals the full model's: the exact dielectric Fresnel at normal incidence is that same
// f0 (Born & Wolf). Dropping lobe 1 (lambert) removes exactly albedo / PI.
TEST(SceneVariant, SwapConvertsIorToF0AndDropRemovesTheLobe) {
    auto prog = loadProgramFromText("t.facet", kBadFresnel);
    const MaterialDecl& m = *prog->materials.at("coated_white");
    const ModelDecl& model = *m.resolved;
    const Expr* diel = findCall(*model.brdf, "dielectric");
    ASSERT_NE(diel, nullptr);
    ModelVariant swap;
    swap.swaps.push_back({diel, prog->terms.at("schlick"), 1, {}});
    ModelVariant drop;
    drop.dropped.push_back(topLevelLobes(model).at(0));
    const Function full = optimize(lowerMaterial(m, Precision::F64));
    const Function sw = optimize(lowerMaterialVariant(m, Precision::F64, &swap));
    const Function dr = optimize(lowerMaterialVariant(m, Precision::F64, &drop));
    const std::vector<double> normal = record(0, 0);
    double f[3], s[3], d[3];
    evaluateF64(full, normal.data(), f);
    evaluateF64(sw, normal.data(), s);
    evaluateF64(dr, normal.data(), d);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(s[c], f[c], 1e-12 * f[c]) << c;
        EXPECT_NEAR(f[c] - d[c], 0.8 / M_PI, 1e-12) << c;
    }
    // Away from normal incidence Schlick differs from the exact Fresnel: the swap is real.
    const std::vector<double> oblique = record(1.3, 1.3);
    evaluateF64(full, oblique.data(), f);
    evaluateF64(sw, oblique.data(), s);
    EXPECT_GT(std::fabs(s[0] - f[0]), 1e-4 * f[0]);
}

// The cheapest F (flat_half) is far outside the budget: at L = V = N the full model's specular
// has F = 0.04 and the variant's 0.5, so its relative error on the clear coat (no diffuse) is at
// least (0.5 - 0.04) / 0.04 = 11.5 there. It is measured so and never chosen.
TEST(ScenePlan, AVariantOutsideTheBudgetIsNeverChosen) {
    auto prog = loadProgramFromText("t.facet", kBadFresnel);
    ScenePlan plan;
    std::string err;
    ASSERT_TRUE(planScene(*prog, "s", small(), &plan, &err)) << err;
    ASSERT_EQ(plan.entries.size(), 2u);
    for (const SceneEntry& e : plan.entries) {
        bool seen = false;
        for (const SceneCandidate& c : e.candidates) {
            if (c.name.find("flat_half") == std::string::npos) continue;
            seen = true;
            EXPECT_FALSE(c.within) << e.name << ": " << c.name;
            if (e.name == "clear_coat" && c.name == "dielectric -> flat_half") {
                EXPECT_GE(c.error, 11.5 * 0.999) << c.name;
            }
        }
        EXPECT_TRUE(seen) << e.name << ": flat_half not enumerated";
        const SceneCandidate& chosen = e.candidates[e.chosen];
        EXPECT_TRUE(chosen.within) << e.name;
        EXPECT_LE(chosen.error, plan.tolerance) << e.name;
        EXPECT_EQ(chosen.name.find("flat_half"), std::string::npos) << e.name;
    }
    // The clear coat's diffuse lobe is zero by construction: dropping it costs no error.
    const SceneEntry& clear = plan.entries[1];
    EXPECT_NE(clear.candidates[clear.chosen].name.find("drop lobe 1 (lambert)"), std::string::npos)
        << clear.candidates[clear.chosen].name;
}

// A term called in a `let` is swapped too, and combined with each dropped lobe (it lies in none).
// Expected: one option as written plus one per term declaring @approximates(dielectric) (found
// here from the program's traits, not from facet's enumeration), each with no lobe dropped and
// with lobe 1 dropped; with lobe 2 dropped the let is dead, so its swaps give the same IR as the
// drop alone and merge into it: (1 + k) * 2 + 1 candidates.
TEST(ScenePlan, ACallInALetIsSwappedAndCombinedWithEveryDrop) {
    auto prog = loadProgramFromText("t.facet", R"(
model let_coat {
    param ior: float in [1, 3] = 1.5
    let fr = dielectric(ior)
    brdf = lambert(0.5) + fr * ggx(0.25)
}
material let_coat_m = let_coat()
scene s {
    materials = [let_coat_m]
    domain { NoV >= 0.1  NoL >= 0.1 }
}
)");
    std::vector<std::string> approx;
    for (const TermDecl* t : prog->term_order)
        if (t->traits.approximates == "dielectric" && t->params.size() == 1)
            approx.push_back(t->name);
    ASSERT_FALSE(approx.empty());
    ScenePlan plan;
    std::string err;
    ASSERT_TRUE(planScene(*prog, "s", small(), &plan, &err)) << err;
    std::set<std::string> names;
    for (const SceneCandidate& c : plan.entries[0].candidates) names.insert(c.name);
    EXPECT_EQ(names.size(), (1 + approx.size()) * 2 + 1);
    EXPECT_TRUE(names.count("drop lobe 2 (ggx)"));
    for (const std::string& a : approx) {
        EXPECT_TRUE(names.count("dielectric -> " + a)) << a;
        EXPECT_TRUE(names.count("dielectric -> " + a + "; drop lobe 1 (lambert)")) << a;
        EXPECT_FALSE(names.count("dielectric -> " + a + "; drop lobe 2 (ggx)")) << a;
    }
}

// A tighter budget never selects a cheaper variant than a looser one: the example scenes'
// materials planned at budgets from 1e-4 to 0.2, the chosen cost (SPIR-V instructions, then IR
// operations) never rises as the budget loosens.
TEST(ScenePlan, ATighterBudgetNeverSelectsACheaperVariant) {
    auto prog = loadProgram({kExamples + "mobile.facet"});
    SceneDecl& sc = const_cast<SceneDecl&>(*prog->scenes.at("mobile"));
    std::map<std::string, std::pair<size_t, size_t>> last;
    size_t changes = 0;
    for (double budget : {1e-4, 1e-3, 1e-2, 5e-2, 0.2}) {
        sc.tolerance = budget;
        sc.has_tolerance = true;
        ScenePlan plan;
        std::string err;
        ASSERT_TRUE(planScene(*prog, "mobile", small(), &plan, &err)) << err;
        for (const SceneEntry& e : plan.entries) {
            const SceneCandidate& c = e.candidates[e.chosen];
            const std::pair<size_t, size_t> cost = {c.spirv, c.ops};
            if (last.count(e.name)) {
                EXPECT_LE(cost, last[e.name]) << e.name << " at " << budget << ": " << c.name;
                changes += cost != last[e.name];
            }
            last[e.name] = cost;
        }
    }
    EXPECT_GT(changes, 0u) << "no budget changed any choice: the test shows nothing";
}

std::vector<std::string> filesUnder(const std::string& dir, const std::string& rel = "") {
    std::vector<std::string> out;
    DIR* d = opendir((dir + "/" + rel).c_str());
    if (!d) return out;
    while (dirent* e = readdir(d)) {
        const std::string n = e->d_name;
        if (n == "." || n == "..") continue;
        const std::string r = rel.empty() ? n : rel + "/" + n;
        if (e->d_type == DT_DIR) {
            for (const std::string& f : filesUnder(dir, r)) out.push_back(f);
        } else {
            out.push_back(r);
        }
    }
    closedir(d);
    std::sort(out.begin(), out.end());
    return out;
}

// `facet emit --scene` twice gives byte-identical files; the GLSL library defines a function for
// each listed material and nothing else (no term, no other material or model of the library:
// the names checked are the program's own declarations).
TEST(SceneEmit, OnlyWhatTheSceneUsesAndByteIdentical) {
    const std::string dir = test::makeTempDir("facet_scene_emit");
    std::string out;
    const std::string file = kExamples + "product.facet";
    ASSERT_EQ(
        test::runCommand(facet() + " emit " + file + " --scene product -o " + dir + "/a", &out), 0)
        << out;
    ASSERT_EQ(
        test::runCommand(facet() + " emit " + file + " --scene product -o " + dir + "/b", &out), 0)
        << out;
    const std::vector<std::string> a = filesUnder(dir + "/a"), b = filesUnder(dir + "/b");
    ASSERT_EQ(a, b);
    ASSERT_FALSE(a.empty());
    for (const std::string& f : a)
        EXPECT_EQ(test::readText(dir + "/a/" + f), test::readText(dir + "/b/" + f)) << f;
    EXPECT_TRUE(std::count(a.begin(), a.end(), "scene.json"));
    EXPECT_TRUE(std::count(a.begin(), a.end(), "scene.md"));

    auto prog = loadProgram({file});
    const SceneDecl& sc = *prog->scenes.at("product");
    std::set<std::string> listed;
    for (const auto& [n, loc] : sc.materials) listed.insert(n);
    const std::string glsl = test::readText(dir + "/a/glsl/product.glsl");
    ASSERT_FALSE(glsl.empty());
    for (const auto& [name, t] : prog->terms)
        EXPECT_EQ(glsl.find("facet_term_" + name + "("), std::string::npos) << name;
    for (const auto& [name, m] : prog->models)
        EXPECT_EQ(glsl.find("facet_" + name + "("), std::string::npos) << name;
    for (const auto& [name, m] : prog->materials)
        EXPECT_EQ(glsl.find("facet_material_" + name + "(") != std::string::npos,
                  listed.count(name) == 1)
            << name;
    // One compute and one fragment shader per listed material, nothing more.
    size_t comps = 0;
    for (const std::string& f : a)
        comps += f.rfind("glsl/", 0) == 0 && f.find(".comp") != std::string::npos;
    EXPECT_EQ(comps, listed.size());
}

// `facet check --scene` passes for both example scenes on lavapipe and the CPU (the rows name
// both backends): the mobile one as one shader per material, the product one as one shader per
// model (two compiles: the suite stays fast).
TEST(SceneCheck, EveryChosenVariantPassesOnLavapipeAndTheCpu) {
    const std::pair<const char*, const char*> runs[] = {{"mobile", "per-material"},
                                                        {"product", "per-model"}};
    for (const auto& [scene, mode] : runs) {
        std::string out;
        const std::string file = kExamples + scene + ".facet";
        const int rc = test::runCommand(facet() + " check " + file + " --scene " + scene +
                                            " --scene-shaders " + mode + " --count 4096",
                                        &out);
        EXPECT_EQ(rc, 0) << scene << " " << mode << "\n" << out;
        EXPECT_NE(out.find(" vulkan "), std::string::npos) << out;
        EXPECT_NE(out.find(" cpu "), std::string::npos) << out;
        EXPECT_NE(out.find("every chosen variant inside the budget"), std::string::npos) << out;
    }
}

// Bad command lines are usage errors; an unknown scene is an error in the input.
TEST(SceneCli, BadOptionsAndUnknownScene) {
    std::string out;
    const std::string file = kExamples + "mobile.facet";
    EXPECT_EQ(test::runCommand(facet() + " emit " + file + " --scene nope -o /tmp/x_never", &out),
              1)
        << out;
    EXPECT_NE(out.find("no scene 'nope' (scenes: mobile, mobile_high)"), std::string::npos) << out;
    EXPECT_EQ(test::runCommand(
                  facet() + " emit " + file + " --scene mobile --scene-shaders all -o /tmp/x_never",
                  &out),
              2)
        << out;
    EXPECT_EQ(test::runCommand(facet() + " check " + file + " --scene-shaders per-model", &out), 2)
        << out;
    EXPECT_EQ(test::runCommand(facet() + " lab " + file + " --scene mobile -o /tmp/x_never", &out),
              2)
        << out;
    EXPECT_NE(out.find("does not apply to 'lab'"), std::string::npos) << out;
}

// A scene's `targets` naming no registered target is a positioned error at the name.
TEST(SceneCli, UnknownTargetIsPositioned) {
    const std::string dir = test::makeTempDir("facet_scene_target");
    const std::string file = dir + "/t.facet";
    ASSERT_TRUE(test::writeText(file,
                                "scene s {\n    materials = [gold]\n    targets = [glsl, "
                                "hlsl]\n}\n"));
    std::string out;
    EXPECT_EQ(test::runCommand(facet() + " emit " + file + " --scene s -o " + dir + "/o", &out), 1)
        << out;
    EXPECT_NE(out.find(file + ":3:22: error: unknown target 'hlsl'"), std::string::npos) << out;
}

}  // namespace
}  // namespace facet::rt
