// facet eval and facet check through the command line: round trips, bad CSV, no device.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../support/test_util.h"
#include "facet/runtime/check.h"

namespace facet::rt {
namespace {

const char* kHeader =
    "n.x,n.y,n.z,l.x,l.y,l.z,v.x,v.y,v.z,base_color.r,base_color.g,base_color.b,metallic,"
    "roughness\n";

std::string goodCsv() {
    return std::string(kHeader) +
           "0,0,1,0.6,0,0.8,0,0.6,0.8,0.9,0.5,0.1,0,0.5\n"
           "0,0,1,0,0,1,0,0,1,0.5,0.5,0.5,1,0.045\n"
           "0,0,1,0.8,0,0.6,-0.8,0,0.6,0.2,0.3,0.4,0.5,1\n"
           "0,0,1,0.6,0,0.8,0,0.6,-0.8,0.9,0.5,0.1,0,0.5\n";
}

TEST(Cli, EvalWritesWhatReadsBackForEveryBackend) {
    std::string dir = test::makeTempDir("facet_cli"), out;
    std::ofstream(dir + "/in.csv") << goodCsv();
    for (const char* backend : {"cpu", "reference", "vulkan"}) {
        std::string o = dir + "/" + backend + ".csv";
        ASSERT_EQ(test::runCommand(std::string(FACET_BINARY) + " eval --model standard --samples " +
                                       dir + "/in.csv --backend " + backend + " -o " + o,
                                   &out),
                  0)
            << out;
        std::vector<double> f;
        std::string err;
        ASSERT_TRUE(parseResultsCsv(o, test::readText(o), &f, &err)) << err;
        ASSERT_EQ(f.size(), 12u);
        EXPECT_EQ(f[9], 0.0) << "the horizon rule: V below the surface";
        EXPECT_GT(f[0], 0.0);
        // Written with round-trip precision: the value read back equals the evaluation.
        SampleSet s;
        auto prog = loadProgram({});
        UnitCode code;
        ASSERT_TRUE(prepareUnit(unitsOf(*prog, true)[0], true, "", &code, &err));
        size_t idx = 0;
        while (code.f32[idx].name != "standard") ++idx;
        ASSERT_TRUE(
            parseSamplesCsv("in.csv", goodCsv(), paramSpecs(code.f32[idx]), false, &s, &err))
            << err;
        CheckOptions opts;
        opts.use_vulkan = std::string(backend) == "vulkan";
        auto checker = Checker::create(opts, &err);
        ASSERT_TRUE(checker) << err;
        std::vector<double> direct;
        ASSERT_TRUE(checker->eval(code, idx, s, backend, &direct, &err)) << err;
        // Float results are written with 9 digits (exactly enough to read back the same float),
        // the reference's with 17.
        bool is_float = std::string(backend) != "reference";
        for (size_t i = 0; i < f.size(); ++i) {
            if (is_float) {
                EXPECT_EQ(static_cast<float>(f[i]), static_cast<float>(direct[i]))
                    << backend << " value " << i;
            } else {
                EXPECT_EQ(f[i], direct[i]) << backend << " value " << i;
            }
        }
    }
}

TEST(Cli, MalformedCsvGivesLineAndColumn) {
    std::string dir = test::makeTempDir("facet_cli"), out;
    struct Case {
        std::string text, expect;
    } cases[] = {
        {"n.x,n.y,n.z,l.x,l.y,l.z,v.x,v.y\n0,0,1,0,0,1,0,0\n", ":1:"},  // missing column
        {std::string(kHeader) + "0,0,1,0.6,0,0.8,0,0.6,0.8,0.9,0.5,x1,0,0.5\n",
         ":2:"},  // non-numeric
        {std::string(kHeader) + "0,0,1,0.6,0,0.8,0,0.6,0.8,0.9,0.5,0.1,0\n",
         ":2:"},  // too few cells
        {"n.x,n.y,n.z,l.x,l.y,l.z,v.x,v.y,v.z,shininess\n0,0,1,0,0,1,0,0,1,3\n",
         ":1:"},  // unknown parameter
    };
    for (const Case& c : cases) {
        std::ofstream(dir + "/bad.csv") << c.text;
        int rc = test::runCommand(std::string(FACET_BINARY) + " eval --model standard --samples " +
                                      dir + "/bad.csv --backend cpu -o " + dir + "/o.csv",
                                  &out);
        EXPECT_EQ(rc, 1) << out;
        EXPECT_NE(out.find("bad.csv" + c.expect), std::string::npos) << out;
        EXPECT_NE(access((dir + "/o.csv").c_str(), F_OK), 0) << "no output on error";
    }
}

TEST(Cli, NoVulkanDeviceIsAPlainErrorAndTheCpuStillWorks) {
    std::string dir = test::makeTempDir("facet_cli"), out;
    std::ofstream(dir + "/in.csv") << goodCsv();
    std::string env =
        "VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json ";
    int rc = test::runCommand(env + FACET_BINARY + " check --model standard --count 100", &out);
    EXPECT_NE(rc, 0);
    EXPECT_NE(out.find("facet: error:"), std::string::npos) << out;
    EXPECT_EQ(out.find("internal error"), std::string::npos) << out;
    rc = test::runCommand(env + FACET_BINARY + " eval --model standard --samples " + dir +
                              "/in.csv --backend cpu -o " + dir + "/o.csv",
                          &out);
    EXPECT_EQ(rc, 0) << out;
    rc = test::runCommand(env + FACET_BINARY + " check --model standard --count 100 --no-vulkan",
                          &out);
    EXPECT_EQ(rc, 0) << out;
}

TEST(Cli, CheckAUserFileCompilesItsCppAndPasses) {
    std::string dir = test::makeTempDir("facet_cli"), out;
    int rc =
        test::runCommand("FACET_CACHE=" + dir + " " + FACET_BINARY + " check " + FACET_TESTS_DIR +
                             "/in/plastic.facet --count 5000 --json " + dir + "/r.json",
                         &out);
    EXPECT_EQ(rc, 0) << out;
    EXPECT_NE(out.find("red_plastic"), std::string::npos) << out;
    EXPECT_NE(test::readText(dir + "/r.json").find("\"vulkan_cpu\""), std::string::npos);
}

// Cache entries (one folder per compiled library) under `dir`.
size_t cacheEntries(const std::string& dir) {
    std::string out;
    // Each entry is a folder; its lock file (runtime/src/cpu/library.cpp) is not an entry.
    test::runCommand("ls -1 " + dir + " | grep -v '[.]lock$' | wc -l", &out);
    return static_cast<size_t>(std::stoul(out));
}

TEST(Cli, AFileAndItsImportsAreOneLibraryAndModelCompilesOnlyThatModel) {
    std::string dir = test::makeTempDir("facet_cli"), out;
    const std::string lobe =
        "term D lobe(m: float) {\n let c = max(0, NoH)\n return (m + 2) / (2 * PI) * pow(c, m)\n"
        "}\n";
    ASSERT_TRUE(test::writeText(dir + "/b.facet", lobe + "model from_b {\n param m: float in [1, "
                                                         "50] = 8\n brdf = microfacet(lobe(m), "
                                                         "implicit(), one())\n}\n"));
    ASSERT_TRUE(
        test::writeText(dir + "/c.facet", "model from_c { brdf = lambert((0.5, 0.5, 0.5)) }\n"));
    ASSERT_TRUE(test::writeText(dir + "/a.facet",
                                "import \"b.facet\"\nimport \"c.facet\"\nmodel from_a {\n "
                                "brdf = lambert((0.2, 0.3, 0.4)) + microfacet(lobe(4), "
                                "implicit(), one())\n}\n"));
    const std::string cache = dir + "/cache";
    const std::string env = "FACET_CACHE=" + cache + " ";
    int rc = test::runCommand(env + FACET_BINARY + " check " + dir + "/a.facet --count 2000", &out);
    ASSERT_EQ(rc, 0) << out;
    for (const char* m : {"from_a", "from_b", "from_c"})
        EXPECT_NE(out.find(m), std::string::npos) << m << "\n" << out;
    EXPECT_EQ(cacheEntries(cache), 1u) << "three files, one compiled library";
    // --model: a second library, of that model alone.
    rc = test::runCommand(
        env + FACET_BINARY + " check " + dir + "/a.facet --model from_b --count 2000", &out);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_EQ(out.find("from_a"), std::string::npos) << out;
    ASSERT_EQ(cacheEntries(cache), 2u);
    std::string sources;
    test::runCommand("cat " + cache + "/*/cpp/a_abi.cpp", &sources);
    size_t tables = 0;
    for (size_t p = sources.find("kEntries[]"); p != std::string::npos;
         p = sources.find("kEntries[]", p + 1))
        ++tables;
    EXPECT_EQ(tables, 2u) << sources;
    // The whole unit's table lists the three models; --model's lists from_b alone: four
    // entries over the two libraries.
    size_t entries = 0;
    for (size_t p = sources.find("{\"from_"); p != std::string::npos;
         p = sources.find("{\"from_", p + 1))
        ++entries;
    EXPECT_EQ(entries, 4u) << sources;
}

TEST(Cli, LabWritesTheStabilityMatrixHeatMapsAndEnergy) {
    std::string dir = test::makeTempDir("facet_cli"), out;
    int rc = test::runCommand(
        std::string(FACET_BINARY) +
            " lab --model ggx --device 0 --samples-per-region 32 --sweep-count 50000 -o " + dir,
        &out);
    EXPECT_EQ(rc, 0) << out;
    // The device asked for (lavapipe, the only one, as index 0), recorded for report --lab.
    EXPECT_EQ(nlohmann::json::parse(test::readText(dir + "/lab.json"))["options"]["device"], "0");
    EXPECT_NE(out.find("0 of them in guarded functions"), std::string::npos) << out;
    for (const char* f :
         {"/stability/stability.md", "/stability/stability.json", "/stability/heatmaps/ggx.png",
          "/energy/energy.md", "/energy/energy.json", "/sweep/sweep.md", "/sweep/sweep.json"})
        EXPECT_EQ(access((dir + f).c_str(), F_OK), 0) << f << "\n" << out;
    EXPECT_NE(test::readText(dir + "/stability/stability.md").find("ggx"), std::string::npos);
    // The device sweep of ggx: + - * / and sqrt only, so lavapipe's values are the CPU's bits
    // (a relative difference of exactly 0), and the GGX D is finite and positive inside the
    // hemisphere at every alpha of its range.
    const auto sweep = nlohmann::json::parse(test::readText(dir + "/sweep/sweep.json"));
    EXPECT_EQ(sweep["count"], 50000);
    ASSERT_EQ(sweep["functions"].size(), 1u) << sweep.dump();
    const auto& g = sweep["functions"][0];
    EXPECT_EQ(g["function"], "ggx");
    EXPECT_EQ(g["vulkan"]["count"], 50000);
    EXPECT_EQ(g["vulkan"]["nan"], 0);
    EXPECT_EQ(g["vulkan"]["inf"], 0);
    EXPECT_EQ(g["vulkan"]["negative"], 0);
    EXPECT_EQ(g["max_rel_vs_cpu"], 0.0) << g.dump();
    EXPECT_GT(g["vulkan"]["max_value"].get<double>(), 1.0 / 3.14159265);
    EXPECT_EQ(test::runCommand(std::string(FACET_BINARY) + " lab --sweep-count 0 -o " + dir, &out),
              2)
        << out;
    EXPECT_EQ(test::runCommand(std::string(FACET_BINARY) + " lab --model ggx", &out), 2)
        << "no -o: a usage error";
}

// `facet report --lab DIR` takes the lab `facet lab -o DIR` wrote instead of running it again,
// and only that lab: the same files (their texts, by digest) and the report's lab options, else
// an error naming the difference, before anything runs and with nothing written. The verdict is
// the lab.json's, and the copied folder is the lab's, file for file.
TEST(Cli, ReportTakesOnlyALabWrittenForItsFilesAndOptions) {
    const std::string dir = test::makeTempDir("facet_cli_lab"), file = dir + "/p.facet";
    const std::string text = test::readText(std::string(FACET_TESTS_DIR) + "/in/plastic.facet");
    ASSERT_TRUE(test::writeText(file, text));
    const std::string facet = std::string(FACET_BINARY) + " ";
    std::string out;
    ASSERT_EQ(test::runCommand(facet + "lab " + file + " -o " + dir + "/lab --samples-per-region 8",
                               &out),
              0)
        << out;
    const auto lab = nlohmann::json::parse(test::readText(dir + "/lab/lab.json"));
    EXPECT_NE(out.find("lab: " + std::to_string(lab["cells"].get<size_t>()) + " stability cells"),
              std::string::npos)
        << out << lab.dump();
    EXPECT_EQ(lab["options"]["samples_per_region"], 8);
    EXPECT_EQ(lab["pass"], true);
    EXPECT_EQ(lab["files"].back()["path"], file);

    const std::string report = facet + "report " + file + " --count 1000 --samples-per-region 8 ";
    ASSERT_EQ(test::runCommand(report + "-o " + dir + "/r --lab " + dir + "/lab", &out), 0) << out;
    EXPECT_NE(out.find("lab: copied from " + dir + "/lab"), std::string::npos) << out;
    size_t copied = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir + "/lab")) {
        if (!e.is_regular_file()) continue;
        const std::string rel = std::filesystem::relative(e.path(), dir + "/lab").string();
        EXPECT_EQ(test::readText(dir + "/r/lab/" + rel), test::readText(e.path().string())) << rel;
        ++copied;
    }
    EXPECT_GT(copied, 10u);

    // Each difference, refused before the check runs (no "check:" line) and with no folder.
    auto refused = [&](const std::string& cmd, const std::string& why) {
        std::filesystem::remove_all(dir + "/x");
        EXPECT_EQ(test::runCommand(cmd + " -o " + dir + "/x --lab " + dir + "/lab", &out), 1)
            << cmd << "\n"
            << out;
        EXPECT_NE(out.find(why), std::string::npos) << cmd << "\n" << out;
        EXPECT_EQ(out.find("check:"), std::string::npos) << out;
        EXPECT_FALSE(std::filesystem::exists(dir + "/x")) << cmd;
    };
    refused(facet + "report " + file + " --count 1000 --samples-per-region 4",
            "the lab ran with samples_per_region 8, this needs 4");
    refused(facet + "report " + file + " --count 1000 --samples-per-region 8 --no-vulkan",
            "the lab ran with vulkan true, this needs false");
    refused(facet + "report --count 1000 --samples-per-region 8",
            "the lab read " + file + ", which this does not");
    ASSERT_TRUE(test::writeText(file, text + "\n// edited\n"));
    refused(report, "the text of " + file + " is not the one the lab read");
    ASSERT_TRUE(test::writeText(file, text));
    std::filesystem::rename(dir + "/lab/lab.json", dir + "/lab.json");
    refused(report, "no lab here (write it with facet lab -o " + dir + "/lab)");
    ASSERT_TRUE(test::writeText(dir + "/lab/lab.json", "{\"tool\": "));
    refused(report, "not a lab's lab.json");
    auto edited = lab;
    edited["tool"] = "facet 0.0.1";
    ASSERT_TRUE(test::writeText(dir + "/lab/lab.json", edited.dump()));
    refused(report, "written by facet 0.0.1");

    // The verdict is the lab's: a lab that found a failing cell fails the report.
    edited = lab;
    edited["failing"] = 3;
    ASSERT_TRUE(test::writeText(dir + "/lab/lab.json", edited.dump()));
    EXPECT_EQ(test::runCommand(report + "-o " + dir + "/f --lab " + dir + "/lab", &out), 1) << out;
    EXPECT_NE(test::readText(dir + "/f/index.html").find("A guarded function fails"),
              std::string::npos);
}

TEST(Cli, CheckUsageErrors) {
    std::string out;
    EXPECT_EQ(test::runCommand(std::string(FACET_BINARY) + " check --count zero", &out), 2) << out;
    EXPECT_EQ(test::runCommand(std::string(FACET_BINARY) + " eval --model standard", &out), 2)
        << out;
    EXPECT_EQ(test::runCommand(
                  std::string(FACET_BINARY) + " check --model no_such_model --no-vulkan --count 10",
                  &out),
              1)
        << out;
}

}  // namespace
}  // namespace facet::rt
