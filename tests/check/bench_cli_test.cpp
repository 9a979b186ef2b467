// facet bench through the command line: its JSON names every model on every backend asked,
// with finite figures, and a ratio for the one model that has a hand-written baseline; bad
// options are usage errors (exit 2). No timing is asserted.
#include <gtest/gtest.h>

#include <cmath>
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

// Every model and material of the standard library, named independently of facet bench: by the
// program's declarations.
std::set<std::string> stdlibModels() {
    auto prog = loadProgram({});
    std::set<std::string> names;
    const Unit u = unitsOf(*prog, true)[0];
    for (const ModelDecl* m : u.models) names.insert(m->name);
    for (const MaterialDecl* m : u.materials) names.insert(m->name);
    return names;
}

void expectFinite(const nlohmann::json& row, const char* key) {
    ASSERT_TRUE(row.contains(key)) << key;
    ASSERT_TRUE(row[key].is_number()) << row.dump();
    EXPECT_TRUE(std::isfinite(row[key].get<double>())) << row.dump();
    EXPECT_GT(row[key].get<double>(), 0) << row.dump();
}

TEST(BenchCli, JsonHasEveryModelOnEveryBackendAskedAndNoNaN) {
    const std::string dir = test::makeTempDir("facet_bench");
    std::string out;
    ASSERT_EQ(test::runCommand(facet() +
                                   " bench --backend cpu,reference,vulkan --count 3000 "
                                   "--repetitions 1 --json " +
                                   dir + "/b.json --chart " + dir + "/b.svg",
                               &out),
              0)
        << out;
    const nlohmann::json j = nlohmann::json::parse(test::readText(dir + "/b.json"));
    EXPECT_EQ(j["count"], 3000);
    EXPECT_EQ(j["backends"], nlohmann::json({"cpu", "reference", "vulkan"}));
    const std::set<std::string> models = stdlibModels();
    ASSERT_GE(models.size(), 15u);
    std::map<std::string, std::set<std::string>> seen;
    for (const auto& row : j["rows"]) {
        seen[row["name"]].insert(row["backend"].get<std::string>());
        for (const char* k : {"median_s", "min_s", "max_s", "meval_per_s", "ns_per_eval"})
            expectFinite(row, k);
        // The device sweep: measured for lavapipe's rows alone, against the row's own run.
        if (row["backend"] == "vulkan") {
            ASSERT_TRUE(row["device_sweep"].is_object()) << row.dump();
            expectFinite(row["device_sweep"], "meval_per_s");
            expectFinite(row["device_sweep"], "ratio");
            EXPECT_EQ(row["device_sweep"]["stream_version"], 1) << row.dump();
        } else {
            EXPECT_TRUE(row["device_sweep"].is_null()) << row.dump();
        }
        if (row["name"] == "standard" && row["backend"] != "vulkan") {
            ASSERT_TRUE(row["baseline"].is_object()) << row.dump();
            expectFinite(row["baseline"], "ratio");
            expectFinite(row["baseline"], "median_s");
        }
    }
    for (const std::string& m : models)
        EXPECT_EQ(seen[m], (std::set<std::string>{"cpu", "reference", "vulkan"})) << m;
    EXPECT_EQ(seen.size(), models.size());
    const std::string svg = test::readText(dir + "/b.svg");
    EXPECT_EQ(svg.rfind("<svg", 0), 0u);
    EXPECT_NE(svg.find("standard (cpu)"), std::string::npos);
}

TEST(BenchCli, OneModelOneBackendAndATerm) {
    const std::string dir = test::makeTempDir("facet_bench");
    std::string out;
    ASSERT_EQ(test::runCommand(facet() +
                                   " bench --model moon --backend cpu --count 2000 "
                                   "--repetitions 2 --threads 1 --json " +
                                   dir + "/m.json",
                               &out),
              0)
        << out;
    nlohmann::json j = nlohmann::json::parse(test::readText(dir + "/m.json"));
    ASSERT_EQ(j["rows"].size(), 1u);
    EXPECT_EQ(j["rows"][0]["name"], "moon");
    EXPECT_TRUE(j["rows"][0]["baseline"].is_null());
    EXPECT_EQ(j["threads"], 1);
    ASSERT_EQ(test::runCommand(facet() +
                                   " bench --term ggx --backend cpu,reference --count 2000 "
                                   "--repetitions 1 --json " +
                                   dir + "/t.json",
                               &out),
              0)
        << out;
    j = nlohmann::json::parse(test::readText(dir + "/t.json"));
    ASSERT_EQ(j["rows"].size(), 2u) << j.dump();
    for (const auto& row : j["rows"]) {
        EXPECT_EQ(row["kind"], "term");
        expectFinite(row, "ns_per_eval");
    }
}

TEST(BenchCli, BadOptionsAreUsageErrors) {
    std::string out;
    for (const char* args : {"--model standard --term ggx", "--backend gpu", "--count 0",
                             "--count -5", "--repetitions 0", "--threads x", "--cpu-arch avx9",
                             "--frobnicate", "--count", "a.facet b.facet", "--samples x.csv"}) {
        EXPECT_EQ(test::runCommand(facet() + " bench " + args, &out), 2) << args << "\n" << out;
        EXPECT_NE(out.find("facet: "), std::string::npos) << args;
    }
    // Not a usage error: a model that is not there (exit 1), and nothing written.
    const std::string dir = test::makeTempDir("facet_bench");
    EXPECT_EQ(test::runCommand(
                  facet() + " bench --model nope --backend cpu --json " + dir + "/x.json", &out),
              1)
        << out;
    EXPECT_NE(out.find("no model or material 'nope'"), std::string::npos) << out;
    EXPECT_TRUE(test::readText(dir + "/x.json").empty());
}

}  // namespace
}  // namespace facet::rt
