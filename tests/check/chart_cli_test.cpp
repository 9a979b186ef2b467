// facet chart through the command line: the JSON covers every family, every term and model of
// the standard library on every backend with finite figures; each point's reference follows
// the terms' own @approximates declarations; the Pareto marks are the non-dominated points; a
// normalization's error equals its closed form. No timing is asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "../support/test_util.h"
#include "facet/program.h"
#include "facet/runtime/check.h"

namespace facet::rt {
namespace {

std::string facet() {
    return FACET_BINARY;
}

const char* kBackendNames[] = {"cpu", "vulkan", "reference"};

struct Chart {
    std::string dir;
    nlohmann::json j;
};

// One run shared by the tests (about 10 s at this count on 2 cores).
const Chart& chart() {
    static const Chart c = [] {
        Chart r;
        r.dir = test::makeTempDir("facet_chart");
        std::string out;
        const int rc = test::runCommand(
            facet() + " chart --count 2048 --repetitions 1 -o " + r.dir + "/c", &out);
        EXPECT_EQ(rc, 0) << out;
        r.j = nlohmann::json::parse(test::readText(r.dir + "/c/chart.json"), nullptr, false);
        return r;
    }();
    return c;
}

// The family a declaration belongs to, from its kind (independently of facet chart's table).
std::string familyOfKind(const std::string& kind) {
    static const std::map<std::string, std::string> m = {{"F", "fresnel"},
                                                         {"G", "geometry"},
                                                         {"D", "distribution"},
                                                         {"specular", "specular"},
                                                         {"diffuse", "diffuse"}};
    return m.at(kind);
}

TEST(ChartCli, CoversEveryTermAndModelOnEveryBackendWithFiniteFigures) {
    const nlohmann::json& j = chart().j;
    ASSERT_TRUE(j.is_object());
    auto prog = loadProgram({});
    const Unit u = unitsOf(*prog, true)[0];
    // What must be there: every term but the @unguarded forms, by kind; every model.
    std::map<std::string, std::set<std::string>> want;
    std::map<std::string, const TermDecl*> terms;
    for (const TermDecl* t : u.terms) {
        terms[t->name] = t;
        if (t->traits.unguarded_of.empty())
            want[familyOfKind(termKindName(t->kind))].insert(t->name);
    }
    for (const ModelDecl* m : u.models) want["models"].insert(m->name);
    std::map<std::string, std::set<std::string>> got;
    for (const auto& f : j["families"]) {
        for (const auto& p : f["points"]) {
            got[f["id"]].insert(p["function"].get<std::string>());
            EXPECT_GT(p["spirv_instructions"].get<double>(), 0) << p.dump();
            for (const char* b : kBackendNames) {
                const auto& c = p["backends"][b];
                ASSERT_TRUE(c.is_object()) << b << " " << p.dump();
                for (const char* k : {"ns_per_eval", "error_max", "error_p99", "edge_error_max",
                                      "edge_error_p99"}) {
                    ASSERT_TRUE(c[k].is_number()) << k << " " << p.dump();
                    EXPECT_TRUE(std::isfinite(c[k].get<double>())) << k << " " << p.dump();
                    EXPECT_GE(c[k].get<double>(), 0) << k << " " << p.dump();
                }
                EXPECT_LE(c["error_p99"].get<double>(), c["error_max"].get<double>());
            }
            // lavapipe's device sweep of the function (the evaluation alone, no transfers).
            const auto& v = p["backends"]["vulkan"];
            ASSERT_TRUE(v["sweep_ns_per_eval"].is_number()) << p.dump();
            EXPECT_GT(v["sweep_ns_per_eval"].get<double>(), 0) << p.dump();
            EXPECT_TRUE(std::isfinite(v["sweep_ns_per_eval"].get<double>())) << p.dump();
            // The reference: the end of the term's @approximates / @unrewritten chain.
            auto it = terms.find(p["function"]);
            if (it == terms.end()) continue;
            const TermDecl* t = it->second;
            while (true) {
                const std::string& next = !t->traits.approximates.empty()
                                              ? t->traits.approximates
                                              : t->traits.unrewritten_of;
                if (next.empty() || !terms.count(next)) break;
                t = terms[next];
            }
            EXPECT_EQ(p["reference"], t->name) << p.dump();
        }
    }
    EXPECT_EQ(got, want);
    // One SVG and one PNG per family.
    for (const auto& f : j["families"]) {
        const std::string id = f["id"];
        const std::string svg = test::readText(chart().dir + "/c/" + id + ".svg");
        EXPECT_EQ(svg.rfind("<svg", 0), 0u) << id;
        for (const auto& p : f["points"])
            EXPECT_NE(svg.find(p["label"].get<std::string>()), std::string::npos) << id;
        const std::string png = test::readText(chart().dir + "/c/" + id + ".png");
        EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << id;
    }
}

TEST(ChartCli, ParetoMarksAreTheNonDominatedPoints) {
    for (const auto& f : chart().j["families"])
        for (const char* b : kBackendNames)
            for (const auto& p : f["points"]) {
                const double cp = p["backends"][b]["ns_per_eval"],
                             ep = p["backends"][b]["error_max"];
                bool dominated = false;
                for (const auto& q : f["points"]) {
                    const double cq = q["backends"][b]["ns_per_eval"],
                                 eq = q["backends"][b]["error_max"];
                    if (&q != &p && cq <= cp && eq <= ep && (cq < cp || eq < ep)) dominated = true;
                }
                EXPECT_EQ(p["backends"][b]["pareto"].get<bool>(), !dominated)
                    << f["id"] << " " << p["label"] << " " << b;
            }
}

// blinn_phong_normalized_approx(n, k) = (n + k) / (8 pi) times the lobe, against the exact
// factor (n + 2)(n + 4) / (8 pi (2^(-n/2) + n)) (Giesen 2009): their ratio does not depend on the
// geometry, so the largest relative error over the domain is the largest over n in [1, 10^4] of
// |(n + k)(n + 2^(-n/2)) / ((n + 2)(n + 4)) - 1|, here on a fine grid in double. The chart's
// samples cover n log-uniformly (relative steps of ~0.5 % at this count), so its maximum lies
// within 1 % below the closed form's (and above it by float rounding at most).
TEST(ChartCli, NormalizationErrorIsTheClosedForm) {
    std::map<double, double> got;
    for (const auto& f : chart().j["families"])
        for (const auto& p : f["points"])
            if (p["function"] == "blinn_phong_normalized_approx")
                for (double k : {2.0, 4.0, 8.0})
                    if (p["label"] == "blinn_phong_normalized_approx (k = " +
                                          std::to_string(static_cast<int>(k)) + ")")
                        got[k] = p["backends"]["reference"]["error_max"];
    ASSERT_EQ(got.size(), 3u);
    for (auto [k, e] : got) {
        double want = 0;
        for (int i = 0; i <= 400000; ++i) {
            const double n = std::pow(10.0, 4.0 * i / 400000);
            want = std::max(want,
                            std::fabs((n + k) * (n + std::exp2(-n / 2)) / ((n + 2) * (n + 4)) - 1));
        }
        EXPECT_LE(e, want * (1 + 1e-6)) << "k = " << k;
        EXPECT_GE(e, want * 0.99) << "k = " << k;
    }
}

TEST(ChartCli, BadOptions) {
    std::string out;
    EXPECT_EQ(test::runCommand(facet() + " chart --count 100", &out), 2) << out;
    EXPECT_NE(out.find("needs -o DIR"), std::string::npos) << out;
    EXPECT_EQ(test::runCommand(facet() + " chart --json x -o d", &out), 2) << out;
    const std::string dir = test::makeTempDir("facet_chart_bad");
    EXPECT_EQ(test::runCommand(facet() + " chart --family nope -o " + dir + "/x", &out), 1) << out;
    EXPECT_NE(out.find("no family 'nope'"), std::string::npos) << out;
    EXPECT_TRUE(test::readText(dir + "/x/chart.json").empty());
}

}  // namespace
}  // namespace facet::rt
