// The stability matrix (issue 4): the guarded standard library is clean on every backend, and
// every failure of an unguarded variant is reproduced on the backend where it occurs; what
// each guard costs in SPIR-V instructions. FACET_STABILITY_OUT=DIR also writes the report
// (stability.md, stability.json, heatmaps/*.png).
#include "facet/lab/stability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include "../support/test_util.h"
#include "facet/emit.h"
#include "facet/layout.h"
#include "facet/runtime/spirv.h"

namespace facet::rt {
namespace {

struct Lab {
    std::unique_ptr<Program> prog;
    UnitCode code;
    std::unique_ptr<Checker> checker;
    StabilityMatrix matrix;
    std::string error;
};

// The standard library's matrix, run once for the whole suite (~3 s).
Lab& lab() {
    static Lab* l = [] {
        Lab* x = new Lab();
        x->prog = loadProgram({});
        if (!prepareUnit(unitsOf(*x->prog, true)[0], true, "", &x->code, &x->error, true)) return x;
        x->checker = Checker::create(CheckOptions{}, &x->error);
        if (!x->checker) return x;
        StabilityOptions so;
        so.samples_per_region = 256;
        if (!runStability(*x->checker, x->code, so, &x->matrix, &x->error)) return x;
        if (const char* dir = std::getenv("FACET_STABILITY_OUT")) {
            std::vector<HeatMap> maps;
            for (size_t i = 0; i < x->code.f32.size(); ++i) {
                const Function& fn = x->code.f32[i];
                if (fn.kind != Function::Kind::Term && fn.kind != Function::Kind::TermVis) continue;
                HeatMap h;
                if (!stabilityHeatMap(x->code, i, &h, &x->error)) return x;
                maps.push_back(std::move(h));
            }
            if (!writeStabilityReport(dir, x->matrix, maps, &x->error)) return x;
        }
        return x;
    }();
    return *l;
}

bool isUnguarded(const std::string& name) {
    return name.find("_unguarded") != std::string::npos;
}

TEST(Stability, GuardedLibraryIsClean) {
    Lab& l = lab();
    ASSERT_TRUE(l.error.empty()) << l.error;
    ASSERT_EQ(l.matrix.backends, (std::vector<std::string>{"vulkan", "cpu", "reference"}));
    size_t cells = 0, models = 0;
    for (const StabilityCell& c : l.matrix.cells) {
        if (isUnguarded(c.function)) continue;
        ++cells;
        models += c.kind == "model";
        EXPECT_TRUE(c.clean()) << c.function << " " << c.region << " " << c.backend << ": " << c.nan
                               << " NaN, " << c.inf << " Inf, " << c.negative << " negative of "
                               << c.values;
        EXPECT_EQ(c.samples, 256u);
    }
    EXPECT_GT(cells, 2000u);
    EXPECT_GT(models, 500u);
}

// A regression record, not a derivation: every failure of an unguarded variant that the matrix
// found on this machine when the guards were written (function, region, the backends where it
// occurs, the kinds of failure: at least one value of each), kept so that a change in what
// fails is seen. Counts differ between backends (lavapipe flushes subnormals, its pow differs
// from glibc's); kinds are what is pinned. Where a row follows from the formula alone, the
// derivation is in UnguardedFailuresFollowFromTheirFormulas below, which evaluates the exact
// inputs of the derivation instead of the matrix's regions.
struct Expected {
    const char* function;
    const char* region;
    const char* backends;
    const char* kinds;  // "nan", "inf", "neg"
};
const Expected kUnguardedFailures[] = {
    {"lommel_seeliger_unguarded", "both_0", "vulkan cpu reference", "inf neg"},
    {"lommel_seeliger_unguarded", "opposite", "vulkan cpu reference", "inf neg"},
    {"oren_nayar_unguarded", "both_0", "vulkan cpu reference", "nan inf neg"},
    {"oren_nayar_unguarded", "opposite", "vulkan cpu reference", "nan"},
    {"blinn_phong_ndf_unguarded", "both_0", "vulkan cpu reference", "nan"},
    {"blinn_phong_ndf_unguarded", "opposite", "vulkan cpu reference", "nan"},
    {"beckmann_unguarded", "both_0", "vulkan cpu reference", "nan"},
    {"beckmann_unguarded", "alpha_0", "vulkan cpu reference", "nan inf"},
    {"beckmann_unguarded", "alpha_1e-10", "vulkan cpu reference", "inf"},
    {"beckmann_unguarded", "mirror", "vulkan cpu reference", "nan inf"},
    {"beckmann_unguarded", "opposite", "vulkan cpu reference", "nan"},
    {"ggx_unguarded", "alpha_0", "vulkan cpu reference", "nan"},
    {"ggx_unguarded", "alpha_1e-10", "vulkan cpu reference", "inf"},
    {"ggx_unguarded", "alpha_1e-4", "vulkan cpu", "inf"},
    {"ggx_unguarded", "mirror", "vulkan cpu reference", "nan"},
    {"ggx_unguarded", "opposite", "vulkan cpu reference", "nan"},
    {"ggx_aniso_unguarded", "alpha_0", "vulkan cpu reference", "nan"},
    {"ggx_aniso_unguarded", "mirror", "vulkan cpu reference", "nan"},
    {"ggx_aniso_unguarded", "opposite", "vulkan cpu reference", "nan"},
    {"schlick_unguarded", "opposite", "vulkan cpu reference", "nan"},
    {"schlick_f90_unguarded", "opposite", "vulkan cpu reference", "nan neg"},
    {"schlick_sg_unguarded", "opposite", "vulkan cpu reference", "nan"},
    {"dielectric_unguarded", "opposite", "vulkan cpu reference", "nan"},
    {"dielectric_unguarded", "ior_1", "vulkan cpu reference", "inf"},
    {"conductor_unguarded", "opposite", "vulkan cpu reference", "nan"},
    {"implicit_unguarded", "nol_0", "vulkan cpu reference", "neg"},
    {"implicit_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"implicit_unguarded", "nov_0", "vulkan cpu reference", "neg"},
    {"implicit_unguarded", "nov_neg", "vulkan cpu reference", "neg"},
    {"implicit_unguarded", "both_0", "vulkan cpu reference", "neg"},
    {"implicit_unguarded", "opposite", "vulkan cpu reference", "neg"},
    {"cook_torrance_unguarded", "nol_0", "vulkan cpu reference", "neg"},
    {"cook_torrance_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"cook_torrance_unguarded", "nov_0", "vulkan cpu reference", "neg"},
    {"cook_torrance_unguarded", "nov_neg", "vulkan cpu reference", "neg"},
    {"cook_torrance_unguarded", "both_0", "vulkan cpu reference", "neg"},
    {"cook_torrance_unguarded", "opposite", "vulkan cpu reference", "neg"},
    {"kelemen_unguarded", "nol_0", "vulkan cpu reference", "neg"},
    {"kelemen_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"kelemen_unguarded", "nov_0", "vulkan cpu reference", "neg"},
    {"kelemen_unguarded", "nov_neg", "vulkan cpu reference", "neg"},
    {"kelemen_unguarded", "both_0", "vulkan cpu reference", "neg"},
    {"kelemen_unguarded", "opposite", "vulkan cpu reference", "nan neg"},
    {"kelemen_unguarded_vis", "opposite", "vulkan cpu reference", "nan"},
    {"neumann_unguarded", "nol_0", "vulkan cpu reference", "neg"},
    {"neumann_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"neumann_unguarded", "nov_0", "vulkan cpu reference", "neg"},
    {"neumann_unguarded", "nov_neg", "vulkan cpu reference", "neg"},
    {"neumann_unguarded", "both_0", "vulkan cpu reference", "nan neg"},
    {"neumann_unguarded", "opposite", "vulkan cpu reference", "nan neg"},
    {"schlick_beckmann_unguarded", "nol_0", "vulkan cpu reference", "neg"},
    {"schlick_beckmann_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"schlick_beckmann_unguarded", "nov_0", "vulkan cpu reference", "neg"},
    {"schlick_beckmann_unguarded", "nov_neg", "vulkan cpu reference", "neg"},
    {"schlick_beckmann_unguarded", "both_0", "vulkan cpu reference", "neg"},
    {"schlick_beckmann_unguarded", "opposite", "vulkan cpu reference", "neg"},
    {"schlick_ggx_unguarded", "nol_0", "vulkan cpu reference", "neg"},
    {"schlick_ggx_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"schlick_ggx_unguarded", "nov_0", "vulkan cpu reference", "neg"},
    {"schlick_ggx_unguarded", "nov_neg", "vulkan cpu reference", "neg"},
    {"schlick_ggx_unguarded", "both_0", "vulkan cpu reference", "neg"},
    {"schlick_ggx_unguarded", "opposite", "vulkan cpu reference", "neg"},
    {"smith_beckmann_unguarded", "nol_0", "vulkan cpu reference", "neg"},
    {"smith_beckmann_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"smith_beckmann_unguarded", "nov_0", "vulkan cpu reference", "neg"},
    {"smith_beckmann_unguarded", "nov_neg", "vulkan cpu reference", "neg"},
    {"smith_beckmann_unguarded", "both_0", "vulkan cpu", "inf neg"},
    {"smith_beckmann_unguarded", "both_0", "reference", "neg"},
    {"smith_beckmann_unguarded", "mirror", "vulkan cpu reference", "nan"},
    {"smith_beckmann_unguarded", "opposite", "vulkan cpu reference", "nan inf neg"},
    {"smith_ggx_unguarded", "nol_0", "vulkan cpu reference", "neg"},
    {"smith_ggx_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"smith_ggx_unguarded", "nov_0", "vulkan cpu reference", "neg"},
    {"smith_ggx_unguarded", "nov_neg", "vulkan cpu reference", "neg"},
    {"smith_ggx_unguarded", "both_0", "vulkan cpu reference", "neg"},
    {"smith_ggx_unguarded", "opposite", "vulkan cpu reference", "neg"},
    {"smith_ggx_correlated_unguarded_vis", "both_0", "vulkan cpu reference", "inf neg"},
    {"smith_ggx_correlated_unguarded_vis", "opposite", "vulkan cpu reference", "inf neg"},
    {"smith_ggx_correlated_fast_unguarded", "nol_0", "vulkan cpu reference", "neg"},
    {"smith_ggx_correlated_fast_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"smith_ggx_correlated_fast_unguarded", "nov_0", "vulkan cpu reference", "neg"},
    {"smith_ggx_correlated_fast_unguarded", "nov_neg", "vulkan cpu reference", "neg"},
    {"smith_ggx_correlated_fast_unguarded", "both_0", "vulkan cpu", "nan inf neg"},
    {"smith_ggx_correlated_fast_unguarded", "both_0", "reference", "nan neg"},
    {"smith_ggx_correlated_fast_unguarded", "opposite", "vulkan cpu", "nan inf"},
    {"smith_ggx_correlated_fast_unguarded", "opposite", "reference", "nan"},
    {"smith_ggx_correlated_fast_unguarded_vis", "both_0", "vulkan cpu reference", "inf neg"},
    {"smith_ggx_correlated_fast_unguarded_vis", "opposite", "vulkan cpu reference", "inf neg"},
    {"phong_unguarded", "nol_0", "vulkan cpu reference", "nan inf neg"},
    {"phong_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"phong_unguarded", "both_0", "vulkan cpu reference", "nan inf neg"},
    {"phong_unguarded", "opposite", "vulkan cpu reference", "inf neg"},
    {"phong_normalized_unguarded", "nol_0", "vulkan cpu reference", "nan inf neg"},
    {"phong_normalized_unguarded", "nol_neg", "vulkan cpu reference", "neg"},
    {"phong_normalized_unguarded", "both_0", "vulkan cpu reference", "nan inf neg"},
    {"phong_normalized_unguarded", "opposite", "vulkan cpu reference", "inf neg"},
};

std::set<std::string> words(const std::string& s) {
    std::istringstream in(s);
    std::set<std::string> out;
    for (std::string w; in >> w;) out.insert(w);
    return out;
}

std::set<std::string> kindsOf(const StabilityCell& c) {
    std::set<std::string> k;
    if (c.nan) k.insert("nan");
    if (c.inf) k.insert("inf");
    if (c.negative) k.insert("neg");
    return k;
}

TEST(Stability, EveryUnguardedFailureIsReproduced) {
    Lab& l = lab();
    ASSERT_TRUE(l.error.empty()) << l.error;
    std::set<std::string> listed;  // "function region backend"
    for (const Expected& e : kUnguardedFailures) {
        for (const std::string& b : words(e.backends)) {
            listed.insert(std::string(e.function) + " " + e.region + " " + b);
            const StabilityCell* c = l.matrix.find(e.function, e.region, b);
            ASSERT_NE(c, nullptr) << e.function << " " << e.region << " " << b;
            EXPECT_EQ(kindsOf(*c), words(e.kinds))
                << e.function << " " << e.region << " on " << b << ": " << c->nan << " NaN, "
                << c->inf << " Inf, " << c->negative << " negative";
        }
    }
    // And nothing fails that the table does not list.
    for (const StabilityCell* c : l.matrix.failures())
        EXPECT_TRUE(listed.count(c->function + " " + c->region + " " + c->backend))
            << "unlisted failure: " << c->function << " " << c->region << " " << c->backend << ": "
            << c->nan << " NaN, " << c->inf << " Inf, " << c->negative << " negative";
}

// Where an unguarded form must fail, derived from its formula (TERMS.md, the term files) at
// one exact input, N = (0, 0, 1), on each backend:
struct Derived {
    const char* function;
    std::vector<float> params;
    float L[3], V[3];
    const char* float_kind;  // lavapipe and the CPU float variant: "nan", "inf", "neg"
    const char* ref_kind;    // the double reference, or "finite"
    const char* why;
};
const Derived kDerived[] = {
    {"ggx_unguarded",
     {0},
     {0, 0, 1},
     {0, 0, 1},
     "nan",
     "nan",
     "alpha = 0, NoH = 1: d = 1 (0 - 1) + 1 = 0, D = 0 / (pi 0^2) = 0/0"},
    {"ggx_unguarded",
     {1e-10f},
     {0, 0, 1},
     {0, 0, 1},
     "inf",
     "inf",
     "alpha^2 = 1e-20 is below half an ulp of 1 in float and double: d = 0, D = 1e-20 / 0"},
    {"ggx_unguarded",
     {1e-4f},
     {0, 0, 1},
     {0, 0, 1},
     "inf",
     "finite",
     "alpha^2 = 1e-8 < 2^-24 (half an ulp of 1 in float) but > 2^-53: float d = 0, "
     "double d = alpha^2, D = 1 / (pi alpha^2)"},
    {"beckmann_unguarded",
     {0},
     {0, 0, 1},
     {0, 0, 1},
     "nan",
     "nan",
     "alpha = 0, NoH = 1: the exponent (1 - 1) / (0 1) = 0/0"},
    {"smith_ggx_correlated_unguarded_vis",
     {0.5f},
     {1, 0, 0},
     {0, 1, 0},
     "inf",
     "inf",
     "NoL = NoV = 0: Vis = 0.5 / (0 + 0)"},
    {"smith_ggx_correlated_fast_unguarded_vis",
     {0.5f},
     {1, 0, 0},
     {0, 1, 0},
     "inf",
     "inf",
     "NoL = NoV = 0: Vis = 0.5 / (0 + 0)"},
    {"lommel_seeliger_unguarded",
     {0.8f, 0.8f, 0.8f},
     {1, 0, 0},
     {0, 1, 0},
     "inf",
     "inf",
     "NoL = NoV = 0: albedo / (4 pi 0)"},
    {"implicit_unguarded",
     {},
     {0.6f, 0, -0.8f},
     {0, 0, 1},
     "neg",
     "neg",
     "NoL = -0.8 below the horizon: G = NoL NoV < 0"},
    {"phong_unguarded",
     {2},
     {1, 0, 0},
     {-0.6f, 0, 0.8f},
     "inf",
     "inf",
     "NoL = 0: R = 2 NoL N - L = -L, VoR = 0.6, 0.36 / 0"},
    {"schlick_unguarded",
     {0.04f, 0.04f, 0.04f},
     {0.6f, 0, 0.8f},
     {-0.6f, 0, -0.8f},
     "nan",
     "nan",
     "L = -V: H = normalize(0) = 0/0, LoH NaN"},
    {"blinn_phong_ndf_unguarded",
     {10},
     {0.6f, 0, 0.8f},
     {-0.6f, 0, -0.8f},
     "nan",
     "nan",
     "L = -V: NoH NaN, pow(NaN, n) NaN"},
};

std::string kindOf(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return "inf";
    return v < 0 ? "neg" : "finite";
}

TEST(Stability, UnguardedFailuresFollowFromTheirFormulas) {
    Lab& l = lab();
    ASSERT_TRUE(l.error.empty()) << l.error;
    for (const Derived& d : kDerived) {
        size_t idx = l.code.f32.size();
        for (size_t i = 0; i < l.code.f32.size(); ++i)
            if (l.code.f32[i].name == d.function) idx = i;
        ASSERT_LT(idx, l.code.f32.size()) << d.function;
        const Function& fn = l.code.f32[idx];
        SampleSet s;
        s.stride = 12 + static_cast<uint32_t>(d.params.size());
        ASSERT_EQ(RecordLayout::of(fn).floats, s.stride) << d.function;
        s.data = {0, 0, 1, d.L[0], d.L[1], d.L[2], d.V[0], d.V[1], d.V[2], 1, 0, 0};
        s.data.insert(s.data.end(), d.params.begin(), d.params.end());
        s.region = {static_cast<uint8_t>(Region::User)};
        for (const char* backend : {"vulkan", "cpu", "reference"}) {
            std::vector<double> out;
            std::string err;
            ASSERT_TRUE(l.checker->eval(l.code, idx, s, backend, &out, &err)) << err;
            const std::string want =
                std::string(backend) == "reference" ? d.ref_kind : d.float_kind;
            EXPECT_EQ(kindOf(out[0]), want) << d.function << " on " << backend << ": " << d.why;
            if (std::string(d.function) == "ggx_unguarded" && want == "finite") {
                const double a2 = static_cast<double>(d.params[0]) * d.params[0];
                EXPECT_NEAR(out[0], 1 / (3.14159265358979323846 * a2), 1e-6 / a2);
            }
            if (std::string(d.function) == "implicit_unguarded") {
                EXPECT_EQ(out[0], -0.8f);
            }
        }
    }
}

// Every guarded term keeps its unguarded form, with the same parameters.
TEST(Stability, EveryGuardKeepsItsUnguardedForm) {
    Lab& l = lab();
    ASSERT_TRUE(l.error.empty()) << l.error;
    std::map<std::string, const Function*> byName;
    for (const Function& f : l.code.f32) byName[f.name] = &f;
    size_t pairs = 0;
    for (const Expected& e : kUnguardedFailures) {
        std::string u = e.function;
        std::string g = u.substr(0, u.find("_unguarded")) + u.substr(u.find("_unguarded") + 10);
        ASSERT_TRUE(byName.count(g)) << g;
        ASSERT_EQ(byName[g]->params.size(), byName[u]->params.size()) << g;
        for (size_t p = 0; p < byName[g]->params.size(); ++p)
            EXPECT_EQ(byName[g]->params[p].name, byName[u]->params[p].name);
        ++pairs;
    }
    EXPECT_GT(pairs, 20u);
}

// Before the guards, the standard models themselves failed (the lead's cases: GGX 0 / 0 at
// alpha = 0 on a tilted mirror, Inf where float rounds NoH to 1; Beckmann NaN at alpha = 0;
// the Cook-Torrance G negative for L close to -V). The same models built from the unguarded
// terms reproduce it, on every backend (a user file: its C++ is compiled once and cached).
const char* kUnguardedModels = R"(
model standard_unguarded {
    param base_color: rgb in [0, 1] = (0.8, 0.8, 0.8)
    param metallic: float in [0, 1] = 0
    @role(roughness)
    param roughness: float in [0.045, 1] = 0.5
    let alpha = roughness * roughness
    let f0 = mix(0.04, base_color, metallic)
    brdf = lambert(base_color) * (1 - metallic) + microfacet(ggx_unguarded(alpha), smith_ggx_correlated_unguarded(alpha), schlick_unguarded(f0))
}
model cook_torrance_beckmann_unguarded {
    param albedo: rgb in [0, 1] = (0.8, 0.8, 0.8)
    param f0: rgb in [0, 1] = (0.04, 0.04, 0.04)
    @role(roughness)
    param roughness: float in [0.045, 1] = 0.5
    let alpha = roughness * roughness
    brdf = lambert(albedo) + microfacet(beckmann_unguarded(alpha), cook_torrance_unguarded(), schlick_unguarded(f0))
}
)";

TEST(Stability, UnguardedModelsFail) {
    Lab& l = lab();
    ASSERT_TRUE(l.error.empty()) << l.error;
    const std::string dir = test::makeTempDir("facet_stability");
    ASSERT_FALSE(dir.empty());
    std::string path = dir + "/unguarded_models.facet";
    ASSERT_TRUE(test::writeText(path, kUnguardedModels));
    auto prog = loadProgram({path});
    UnitCode code;
    std::string err;
    ASSERT_TRUE(prepareUnit(unitsOf(*prog, false)[0], false, "", &code, &err)) << err;
    StabilityMatrix m;
    ASSERT_TRUE(runStability(*l.checker, code, StabilityOptions{}, &m, &err)) << err;
    const Expected expected[] = {
        {"standard_unguarded", "alpha_0", "vulkan cpu reference", "nan"},
        {"standard_unguarded", "alpha_1e-10", "vulkan cpu reference", "inf"},
        {"standard_unguarded", "alpha_1e-4", "vulkan cpu",
         "inf"},  // float only: alpha^2 - 1 rounds to -1
        {"standard_unguarded", "mirror", "vulkan cpu reference", "nan"},
        {"cook_torrance_beckmann_unguarded", "alpha_0", "vulkan cpu reference", "nan inf"},
        {"cook_torrance_beckmann_unguarded", "alpha_1e-10", "vulkan cpu reference", "inf"},
        {"cook_torrance_beckmann_unguarded", "mirror", "vulkan cpu reference", "nan inf"},
        // cook_torrance_beckmann_unguarded at "opposite" is no longer negative: V·H is written
        // |L + V| / 2 by the accuracy pass (rule half_angle, docs/ACCURACY.md) for every term.
        // float only: a half vector near the horizon, NoH^4 underflows to 0 and D = 0 / 0
        {"cook_torrance_beckmann_unguarded", "both_0", "vulkan cpu", "nan"},
    };
    std::set<std::string> listed;
    for (const Expected& e : expected)
        for (const std::string& b : words(e.backends)) {
            listed.insert(std::string(e.function) + " " + e.region + " " + b);
            const StabilityCell* c = m.find(e.function, e.region, b);
            ASSERT_NE(c, nullptr) << e.function << " " << e.region << " " << b;
            EXPECT_EQ(kindsOf(*c), words(e.kinds)) << e.function << " " << e.region << " on " << b;
        }
    for (const StabilityCell* c : m.failures())
        EXPECT_TRUE(listed.count(c->function + " " + c->region + " " + c->backend))
            << "unlisted failure: " << c->function << " " << c->region << " " << c->backend << ": "
            << c->nan << " NaN, " << c->inf << " Inf, " << c->negative << " negative; first at "
            << c->first_failure_value;
}

// What each guard costs: the compute harness of a model that is the guarded term alone
// against the same model on the unguarded term, in SPIR-V instructions (glslang's output and
// after spirv-opt's performance passes). Printed as a table; asserted to stay small.
TEST(Stability, GuardCostInSpirv) {
    Lab& l = lab();
    ASSERT_TRUE(l.error.empty()) << l.error;
    std::ostringstream text;
    std::vector<std::pair<std::string, std::string>> pairs;  // guarded model, unguarded model
    auto model = [&](const std::string& name, const TermDecl& t, const std::string& call) {
        text << "model " << name << " {\n";
        for (const TermParam& p : t.params) {
            double lo = p.has_range ? p.lo : 0, hi = p.has_range ? p.hi : 1;
            double mid = 0.5 * (lo + hi);
            text << "    param " << p.name << ": " << (p.type == Type::Rgb ? "rgb" : "float")
                 << " in [" << lo << ", " << hi << "] = ";
            if (p.type == Type::Rgb)
                text << "(" << mid << ", " << mid << ", " << mid << ")\n";
            else
                text << mid << "\n";
        }
        text << "    brdf = " << call << "\n}\n";
    };
    for (const TermDecl* t : l.code.unit.terms) {
        if (isUnguarded(t->name) || !l.prog->terms.count(t->name + "_unguarded")) continue;
        std::string args;
        for (const TermParam& p : t->params) args += (args.empty() ? "" : ", ") + p.name;
        auto call = [&](const std::string& n) { return n + "(" + args + ")"; };
        model("cost_" + t->name, *t, call(t->name));
        model("cost_" + t->name + "_unguarded", *t, call(t->name + "_unguarded"));
        pairs.push_back({"cost_" + t->name, "cost_" + t->name + "_unguarded"});
        if (t->kind == TermKind::G && t->vis) {  // the visibility form, as microfacet() uses it
            model("cost_" + t->name + "_vis", *t,
                  "microfacet(ggx_unguarded(0.5), " + call(t->name) + ", one())");
            model("cost_" + t->name + "_vis_unguarded", *t,
                  "microfacet(ggx_unguarded(0.5), " + call(t->name + "_unguarded") + ", one())");
            pairs.push_back({"cost_" + t->name + "_vis", "cost_" + t->name + "_vis_unguarded"});
        }
    }
    // Whole standard models against the same models on the unguarded terms.
    text << kUnguardedModels;
    pairs.push_back({"standard", "standard_unguarded"});
    pairs.push_back({"cook_torrance_beckmann", "cook_torrance_beckmann_unguarded"});
    auto prog = loadProgramFromText("guard_cost.facet", text.str());
    std::map<std::string, Function> fns;
    for (const Unit& u : unitsOf(*prog, false))
        for (Function& f : functionsOf(u, Precision::F32)) fns[f.name] = std::move(f);
    for (Function& f : functionsOf(unitsOf(*prog, true)[0], Precision::F32))
        if (f.kind == Function::Kind::Model) fns[f.name] = std::move(f);
    auto count = [&](const std::string& name, SpirvModule* mod) {
        ASSERT_TRUE(fns.count(name)) << name;
        std::string err;
        ASSERT_TRUE(compileGlsl(emitGlslCompute(fns[name]), name + ".comp", true, mod, &err))
            << err;
    };
    std::printf("%-44s %22s %22s\n", "guard cost (SPIR-V instructions)", "glslang (guarded/not)",
                "optimized (guarded/not)");
    for (const auto& [g, u] : pairs) {
        SpirvModule mg, mu;
        count(g, &mg);
        count(u, &mu);
        std::printf("%-44s %10zu / %-10zu %10zu / %-10zu %+d\n", g.c_str(),
                    mg.instructions_unoptimized, mu.instructions_unoptimized, mg.instructions,
                    mu.instructions,
                    static_cast<int>(mg.instructions) - static_cast<int>(mu.instructions));
        // + 100: the guarded form also carries the accuracy rewrites (|N × H|², |N × L|², ~16 each
        // instructions; the @unguarded form is left as written, docs/ACCURACY.md).
        EXPECT_LE(mg.instructions, mu.instructions + 100)
            << g << ": a guard should cost a few instructions";
    }
}

TEST(Stability, HeatMapsShowTheFailures) {
    Lab& l = lab();
    ASSERT_TRUE(l.error.empty()) << l.error;
    std::map<std::string, HeatMap> maps;
    for (size_t i = 0; i < l.code.f32.size(); ++i) {
        const std::string& n = l.code.f32[i].name;
        if (n != "ggx_aniso" && n != "ggx_aniso_unguarded" && n != "beckmann_unguarded") continue;
        HeatMap h;
        std::string err;
        ASSERT_TRUE(stabilityHeatMap(l.code, i, &h, &err)) << err;
        EXPECT_EQ(h.rgb.size(), 128u * 128 * 3);
        maps[n] = std::move(h);
    }
    ASSERT_EQ(maps.size(), 3u);
    EXPECT_EQ(maps["ggx_aniso"].nan + maps["ggx_aniso"].inf + maps["ggx_aniso"].negative, 0u);
    EXPECT_GE(maps["ggx_aniso_unguarded"].nan, 128u);  // the alpha = 0 row
    EXPECT_GE(maps["beckmann_unguarded"].nan, 128u);
    // The bottom row (alpha = 0) is magenta.
    const HeatMap& h = maps["ggx_aniso_unguarded"];
    size_t at = (127 * 128 + 5) * 3;
    EXPECT_EQ(h.rgb[at], 255);
    EXPECT_EQ(h.rgb[at + 1], 0);
    EXPECT_EQ(h.rgb[at + 2], 255);

    // The picture a person reads (heatMapSvg): title, both axes, the colour bar, and a NaN
    // marker beside the one failing row (alpha = 0, the bottom one: y = 44 + 127 * 3, the
    // layout's top margin and scale), none beside the guarded form's rows.
    const std::string svg = heatMapSvg(h);
    EXPECT_NE(svg.find("ggx_aniso_unguarded (D)"), std::string::npos);
    EXPECT_NE(svg.find(h.x_axis), std::string::npos);
    EXPECT_NE(svg.find(h.y_axis), std::string::npos);
    EXPECT_NE(svg.find("log10 rel. error"), std::string::npos);
    EXPECT_NE(svg.find("href=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos);
    const std::string row_marker =
        "y=\"" + std::to_string(44 + 127 * 3) + "\" width=\"10\" height=\"3\" fill=\"#ff00ff\"";
    EXPECT_NE(svg.find(row_marker), std::string::npos) << "no NaN marker at the alpha = 0 row";
    const std::string guarded = heatMapSvg(maps["ggx_aniso"]);
    EXPECT_EQ(guarded.find("width=\"10\" height=\"3\""), std::string::npos);
}

}  // namespace
}  // namespace facet::rt
