// A brand-new D term with its own Smith G and a model using them, written to a temporary
// .facet file only (no C++ names them), gets from its traits what a library term gets: it is
// listed, emitted for every target, agrees across backends, has its own rows and heat maps in
// the stability matrix (cells outside its declared domain reported apart), a D normalization
// result, a D x G furnace case and an E(theta) chart; the quadrature follows its declared
// width.
#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/test_util.h"
#include "facet/program.h"
#include "facet/source.h"

namespace {

using nlohmann::json;

// The Trowbridge-Reitz distribution in its slope form, D = 1 / (PI a^2 c^4 (1 + t^2 / a^2)^2),
// t^2 = (1 - c^2) / c^2, and the height-correlated Smith G of the same distribution written
// with its Lambda, (sqrt(1 + a^2 t^2) - 1) / 2 (Walter et al. 2007, eqs. 33 and 72; Heitz
// 2014, eq. 99). Neither is spelled as the library's ggx / smith_ggx_correlated, and neither is
// guarded at alpha = 0: the domain they declare starts at 0.002.
const char* kUserFile = R"(
/// A user's slope-form Trowbridge-Reitz distribution.
@claims(normalized)
@pairs(my_smith)
term D my_tr(@role(width) a: float in [0.002, 1]) {
    let c = clamp(NoH, 0, 1)
    let c2 = c * c
    let t2 = (1 - c2) / max(c2, 1e-30)
    let q = 1 + t2 / (a * a)
    return c2 > 0 ? 1 / (PI * a * a * c2 * c2 * q * q) : 0
}

/// Its height-correlated Smith G.
term G my_smith(@role(width) a: float in [0.002, 1]) {
    let tl = (1 - NoL * NoL) / (NoL * NoL)
    let tv = (1 - NoV * NoV) / (NoV * NoV)
    let ll = (sqrt(1 + a * a * tl) - 1) / 2
    let lv = (sqrt(1 + a * a * tv) - 1) / 2
    return 1 / (1 + ll + lv)
}

/// A metal made of them.
@lobe(half_vector)
@claims(conserves, "its own Smith G with a normalized D")
@furnace
model my_metal {
    /// Perceptual roughness.
    @role(roughness)
    param r: float in [0.045, 1] = 0.5
    brdf = microfacet(my_tr(r * r), my_smith(r * r), one())
}
)";

bool exists(const std::string& p) {
    struct stat st;
    return stat(p.c_str(), &st) == 0;
}

class UserTraits : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = facet::test::makeTempDir("facet_traits");
        file_ = dir_ + "/mine.facet";
        ASSERT_TRUE(facet::test::writeText(file_, kUserFile));
    }
    static std::string run(const std::string& args, int* rc) {
        std::string out;
        *rc = facet::test::runCommand(std::string(FACET_BINARY) + " " + args + " 2>&1", &out);
        return out;
    }
    static std::string dir_, file_;
};
std::string UserTraits::dir_, UserTraits::file_;

TEST_F(UserTraits, TraitsAreReadFromTheDeclarations) {
    auto prog = facet::loadProgramFromText("mine.facet", kUserFile);
    const facet::TermDecl& d = *prog->terms.at("my_tr");
    EXPECT_EQ(d.traits.claim, facet::ClaimTrait::Normalized);
    ASSERT_EQ(d.traits.pairs.size(), 1u);
    EXPECT_EQ(d.traits.pairs[0], "my_smith");
    EXPECT_EQ(d.params[0].role, facet::Role::Width);
    EXPECT_EQ(prog->models.at("my_metal")->params[0].role, facet::Role::Roughness);
}

TEST_F(UserTraits, ListedEmittedAndAgreeing) {
    int rc = 0;
    std::string out = run("list " + file_, &rc);
    ASSERT_EQ(rc, 0) << out;
    for (const char* n : {"my_tr", "my_smith", "my_metal"})
        EXPECT_NE(out.find(n), std::string::npos);
    out = run("emit " + file_ + " --target all -o " + dir_ + "/emit", &rc);
    ASSERT_EQ(rc, 0) << out;
    // One folder per target, each with at least one file; the source targets name the model.
    for (const char* target : {"cpp", "cpp-double", "glsl", "spirv"}) {
        const std::string sub = dir_ + "/emit/" + target;
        bool any = false, named = false;
        if (DIR* dd = opendir(sub.c_str())) {
            while (dirent* e = readdir(dd)) {
                if (e->d_name[0] == '.') continue;
                any = true;
                named |=
                    facet::test::readText(sub + "/" + e->d_name).find("my_tr") != std::string::npos;
            }
            closedir(dd);
        }
        EXPECT_TRUE(any) << "nothing emitted for " << target;
        if (std::string(target) != "spirv") {
            EXPECT_TRUE(named) << target << " never names my_tr";
        }
    }
    out = run("check " + file_ + " --count 200 --no-vulkan", &rc);
    EXPECT_EQ(rc, 0) << out;
}

TEST_F(UserTraits, LabDerivesEveryCaseFromTheTraits) {
    int rc = 0;
    const std::string lab = dir_ + "/lab";
    std::string out =
        run("lab " + file_ + " -o " + lab + " --no-vulkan --samples-per-region 64", &rc);
    // Exit 0: no failure in a guarded function. my_tr is NaN at a = 0 (0 / 0), but a = 0 lies
    // outside its declared domain [0.002, 1]: those cells are reported apart.
    EXPECT_EQ(rc, 0) << out;

    // The stability matrix: the user's functions with their own heat maps.
    const std::string st = lab + "/stability/mine";
    json sj = json::parse(facet::test::readText(st + "/stability.json"));
    bool d_rows = false, outside_alpha0 = false;
    for (const json& c : sj["cells"]) {
        if (c["function"] == "my_tr") d_rows = true;
        if (c["function"] == "my_tr" && c["region"] == "alpha_0") {
            EXPECT_TRUE(c.value("outside_domain", false));
            outside_alpha0 = c["nan"].get<int>() > 0;
        }
        if (c["function"] == "my_tr" && c["region"] == "random") {
            EXPECT_FALSE(c.value("outside_domain", false));
            EXPECT_EQ(c["nan"].get<int>() + c["inf"].get<int>() + c["negative"].get<int>(), 0);
        }
    }
    EXPECT_TRUE(d_rows);
    EXPECT_TRUE(outside_alpha0) << "alpha_0 is a = 0: 0 / 0 in my_tr, expected NaN there";
    EXPECT_EQ(sj["totals"]["failing_cells"].get<int>(), 0);
    EXPECT_GT(sj["totals"]["outside_domain_cells"].get<int>(), 0);
    const std::string md = facet::test::readText(st + "/stability.md");
    EXPECT_NE(md.find("## Outside a declared domain"), std::string::npos);
    EXPECT_TRUE(exists(st + "/heatmaps/my_tr.png"));
    EXPECT_TRUE(exists(st + "/heatmaps/my_smith.png"));

    // Energy: the D normalization over its declared width's sweep, to its stated error.
    json ej = json::parse(facet::test::readText(lab + "/energy/energy.json"));
    int dn = 0;
    for (const json& d : ej["d_normalization"]) {
        if (d["d"] != "my_tr") continue;
        ++dn;
        const double v = d["value"], integral = d["integral"], err = d["error"];
        // Expected 1: the Trowbridge-Reitz D is normalized, integral of D NoH dw = 1 (Walter
        // et al. 2007, eq. 33, a closed form). The quadrature's stated error stays within its
        // tolerance 1e-6 also at a = 0.002, because the lobe width comes from @role(width).
        EXPECT_LE(err, 1e-6) << "a = " << v;
        EXPECT_NEAR(integral, 1.0, 4 * err + 1e-9) << "a = " << v;
    }
    EXPECT_EQ(dn, 9);  // the width role's sweep: 0.002 .. 1

    // The D x G furnace case (the D's own Smith G: claimed conserving), and the model's.
    bool dg = false, model = false, defaults = false;
    for (const json& e : ej["energy"]) {
        if (e["name"] == "my_tr + my_smith") {
            dg = true;
            EXPECT_EQ(e["claim"], "conserves");
            EXPECT_TRUE(e["conserves"].get<bool>()) << e["max_E"];  // single scattering: E <= 1
            EXPECT_TRUE(e["error_ok"].get<bool>()) << e["max_error"];
            ASSERT_TRUE(e.contains("svg"));
            EXPECT_TRUE(
                exists(lab + "/energy/" + e["svg"].get<std::string>()));  // the E(theta) chart
        }
        // Every case has its E(theta) chart, a user's model at its defaults included.
        ASSERT_TRUE(e.contains("svg")) << e["name"];
        EXPECT_TRUE(exists(lab + "/energy/" + e["svg"].get<std::string>())) << e["svg"];
        if (e["name"] == "my_metal (defaults)") defaults = true;
        if (e["name"] == "my_metal") {
            model = true;
            EXPECT_EQ(e["sweep"], "r");
            EXPECT_TRUE(e["conserves"].get<bool>());
            EXPECT_TRUE(e["error_ok"].get<bool>()) << e["max_error"];  // width r^2 at r = 0.045
        }
    }
    EXPECT_TRUE(dg);
    EXPECT_TRUE(model);
    EXPECT_TRUE(defaults);
}

}  // namespace
