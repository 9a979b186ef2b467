// `facet emit` as a build system drives it: the outputs listed ahead of time, a depfile naming
// every file read, unchanged outputs not rewritten (no rebuild cascade), GNU `--option=value`.
#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace {

using facet::test::makeTempDir;
using facet::test::readText;
using facet::test::runCommand;
using facet::test::writeText;

const std::string kFacet = FACET_BINARY;

// Every regular file under `dir`, as full paths, sorted.
void walk(const std::string& dir, std::vector<std::string>* out) {
    DIR* d = opendir(dir.c_str());
    if (!d) return;
    while (dirent* e = readdir(d)) {
        std::string n = e->d_name;
        if (n == "." || n == "..") continue;
        std::string p = dir + "/" + n;
        struct stat st {};
        if (lstat(p.c_str(), &st) != 0) continue;
        if (S_ISDIR(st.st_mode))
            walk(p, out);
        else
            out->push_back(p);
    }
    closedir(d);
}
std::vector<std::string> filesUnder(const std::string& dir) {
    std::vector<std::string> out;
    walk(dir, &out);
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);)
        if (!l.empty()) out.push_back(l);
    return out;
}

struct Stamp {
    ino_t ino;
    long mtime_ns;
};
Stamp stampOf(const std::string& path) {
    struct stat st {};
    stat(path.c_str(), &st);
    return {st.st_ino, st.st_mtim.tv_sec * 1000000000L + st.st_mtim.tv_nsec};
}

// A user file importing a second one, in a fresh folder.
struct TwoFiles {
    std::string dir = makeTempDir("facet_cli");
    std::string main = dir + "/paint.facet", base = dir + "/base.facet";
    TwoFiles() {
        writeText(base, "term F base_tint(c: rgb) {\n    return c\n}\n");
        writeText(main,
                  "import \"base.facet\"\n"
                  "model paint {\n    param albedo: rgb in [0, 1] = (0.5, 0.5, 0.5)\n"
                  "    brdf = lambert(albedo)\n}\n");
    }
};

TEST(CliEmit, PrintOutputsListsExactlyTheFilesWrittenAndWritesNothing) {
    TwoFiles t;
    const std::string out = t.dir + "/out";
    std::string listed, log;
    ASSERT_EQ(runCommand(kFacet + " emit " + t.main + " -o " + out + " --print-outputs 2>/dev/null",
                         &listed),
              0)
        << listed;
    struct stat st {};
    EXPECT_NE(stat(out.c_str(), &st), 0) << "--print-outputs wrote " << out;
    ASSERT_EQ(runCommand(kFacet + " emit " + t.main + " -o " + out, &log), 0) << log;
    std::vector<std::string> want = lines(listed);
    std::sort(want.begin(), want.end());
    EXPECT_EQ(want, filesUnder(out));
    EXPECT_GT(want.size(), 4u);
}

TEST(CliEmit, DepfileNamesTheFirstOutputAndEveryFileRead) {
    TwoFiles t;
    const std::string out = t.dir + "/out", dep = t.dir + "/paint.d";
    std::string listed, log;
    ASSERT_EQ(runCommand(kFacet + " emit " + t.main + " --target cpp -o " + out +
                             " --print-outputs 2>/dev/null",
                         &listed),
              0);
    ASSERT_EQ(
        runCommand(kFacet + " emit " + t.main + " --target cpp -o " + out + " --depfile " + dep,
                   &log),
        0)
        << log;
    const std::string d = readText(dep);
    // Make syntax: "first-output: input input ..." on one line.
    ASSERT_FALSE(lines(listed).empty());
    EXPECT_EQ(d.rfind(lines(listed).front() + ":", 0), 0u) << d;
    EXPECT_NE(d.find(" " + t.main), std::string::npos) << d;
    EXPECT_NE(d.find(" " + t.base), std::string::npos) << "the import is missing: " << d;
    EXPECT_EQ(d.find("stdlib"), std::string::npos) << "the built-in library is no file: " << d;
}

TEST(CliEmit, AnUnchangedOutputKeepsItsTimeStampAChangedOneIsRewritten) {
    TwoFiles t;
    const std::string out = t.dir + "/out";
    std::string log;
    ASSERT_EQ(runCommand(kFacet + " emit " + t.main + " -o " + out, &log), 0) << log;
    const std::vector<std::string> files = filesUnder(out);
    std::vector<Stamp> before;
    for (const auto& f : files) before.push_back(stampOf(f));
    ASSERT_EQ(runCommand(kFacet + " emit " + t.main + " -o " + out, &log), 0) << log;
    ASSERT_EQ(filesUnder(out), files);
    for (size_t i = 0; i < files.size(); ++i) {
        Stamp now = stampOf(files[i]);
        EXPECT_EQ(now.ino, before[i].ino) << files[i] << " was rewritten";
        EXPECT_EQ(now.mtime_ns, before[i].mtime_ns) << files[i];
    }
    // A new factor changes the generated C++ header: that file is rewritten, with the new text.
    const std::string header = out + "/cpp/paint.h";
    ASSERT_EQ(readText(header).find("0.25f"), std::string::npos);
    writeText(t.main,
              "import \"base.facet\"\nmodel paint {\n"
              "    param albedo: rgb in [0, 1] = (0.5, 0.5, 0.5)\n"
              "    brdf = lambert(albedo) * 0.25\n}\n");
    ASSERT_EQ(runCommand(kFacet + " emit " + t.main + " -o " + out, &log), 0) << log;
    EXPECT_NE(stampOf(header).ino,
              before[std::find(files.begin(), files.end(), header) - files.begin()].ino);
    EXPECT_NE(readText(header).find("0.25f"), std::string::npos);
}

TEST(CliEmit, LongOptionsTakeTheirValueAfterAnEqualsSign) {
    TwoFiles t;
    std::string a, b;
    ASSERT_EQ(runCommand(kFacet + " emit " + t.main + " --target=glsl --output=" + t.dir +
                             "/x --print-outputs",
                         &a),
              0)
        << a;
    ASSERT_EQ(
        runCommand(kFacet + " emit " + t.main + " --target glsl -o " + t.dir + "/x --print-outputs",
                   &b),
        0);
    EXPECT_EQ(a, b);
    EXPECT_NE(a.find("/x/glsl/paint.glsl"), std::string::npos) << a;
    EXPECT_EQ(a.find("/cpp/"), std::string::npos) << "--target=glsl was not applied: " << a;
}

}  // namespace

namespace {

// `facet list FILE --json`: the user's declarations only, each parameter with the type, range,
// default and doc comment written in the file (the file's text is the independent source).
// --target-env: the SPIR-V version each Vulkan version takes (the Vulkan specification, appendix
// "Versions": 1.0 takes SPIR-V 1.0, 1.1 up to 1.3, 1.2 up to 1.5, 1.3 up to 1.6) is the module's
// version word (the second word of the header, 0x00MMmm00), and SPIRV-Tools' own spirv-val
// (a separate program) accepts the module for that environment. --vn renames the arrays.
TEST(CliEmit, TargetEnvSetsTheSpirvVersionAndVnTheArrayNames) {
    TwoFiles t;
    const std::pair<const char*, uint32_t> envs[] = {{"vulkan1.0", 0x00010000u},
                                                     {"vulkan1.1", 0x00010300u},
                                                     {"vulkan1.2", 0x00010500u},
                                                     {"vulkan1.3", 0x00010600u}};
    for (const auto& [env, version] : envs) {
        const std::string out = t.dir + "/" + env;
        std::string log;
        ASSERT_EQ(runCommand(kFacet + " emit " + t.main + " --target spirv --target-env " + env +
                                 " --vn my_" + " -o " + out,
                             &log),
                  0)
            << log;
        const std::string spv = facet::test::readText(out + "/spirv/paint.comp.spv");
        ASSERT_GE(spv.size(), 20u) << env;
        uint32_t words[2];
        std::memcpy(words, spv.data(), 8);
        EXPECT_EQ(words[0], 0x07230203u) << env;
        EXPECT_EQ(words[1], version) << env;
        EXPECT_EQ(runCommand(std::string("spirv-val --target-env ") + env + " " + out +
                                 "/spirv/paint.comp.spv",
                             &log),
                  0)
            << env << "\n"
            << log;
        const std::string header = facet::test::readText(out + "/spirv/paint_spirv.h");
        EXPECT_NE(header.find("my_paint_comp[]"), std::string::npos) << header.substr(0, 400);
        EXPECT_NE(header.find("my_paint_frag[]"), std::string::npos);
        EXPECT_EQ(header.find("facet_spirv_"), std::string::npos);
    }
    std::string log;
    EXPECT_EQ(
        runCommand(kFacet + " emit " + t.main + " --target-env vulkan1.4 -o " + t.dir + "/x", &log),
        2);
    EXPECT_NE(log.find("unknown --target-env 'vulkan1.4'"), std::string::npos) << log;
    EXPECT_EQ(runCommand(kFacet + " emit " + t.main + " --vn 9lives -o " + t.dir + "/x", &log), 2);
    EXPECT_NE(log.find("--vn needs a C identifier"), std::string::npos) << log;
}

TEST(CliList, JsonOfAUserFileHasItsParametersWithDefaultsAndDocs) {
    std::string out;
    ASSERT_EQ(
        runCommand(kFacet + " list " + FACET_TESTS_DIR + "/in/plastic.facet --json 2>/dev/null",
                   &out),
        0)
        << out;
    const auto j = nlohmann::json::parse(out);
    ASSERT_EQ(j["models"].size(), 1u) << "the library was listed too";
    EXPECT_TRUE(j["terms"].empty());
    const auto& m = j["models"][0];
    EXPECT_EQ(m["name"], "plastic");
    ASSERT_EQ(m["params"].size(), 2u);
    // tests/in/plastic.facet: `param albedo: rgb in [0, 1] = (0.8, 0.1, 0.1)`, documented
    // "Base colour of the diffuse layer."; `param roughness: float in [0.045, 1] = 0.4`.
    EXPECT_EQ(m["params"][0]["name"], "albedo");
    EXPECT_EQ(m["params"][0]["type"], "rgb");
    EXPECT_EQ(m["params"][0]["default"], nlohmann::json::array({0.8, 0.1, 0.1}));
    EXPECT_EQ(m["params"][0]["range"], nlohmann::json::array({0.0, 1.0}));
    EXPECT_EQ(m["params"][0]["doc"], "Base colour of the diffuse layer.");
    EXPECT_EQ(m["params"][1]["default"], 0.4);
    EXPECT_EQ(m["params"][1]["range"], nlohmann::json::array({0.045, 1.0}));
    // `material red_plastic = plastic(roughness = 0.3)`; `scene showroom`, tolerance 0.01.
    ASSERT_EQ(j["materials"].size(), 1u);
    EXPECT_EQ(j["materials"][0]["args"]["roughness"], 0.3);
    ASSERT_EQ(j["scenes"].size(), 1u);
    EXPECT_EQ(j["scenes"][0]["tolerance"], 0.01);
    EXPECT_EQ(j["scenes"][0]["materials"], nlohmann::json::array({"red_plastic"}));
}

TEST(CliList, TextShowsOnlyTheUserFileUnlessAllAndTheParameterDocs) {
    std::string user, all;
    const std::string file = std::string(FACET_TESTS_DIR) + "/in/plastic.facet";
    ASSERT_EQ(runCommand(kFacet + " list " + file, &user), 0) << user;
    ASSERT_EQ(runCommand(kFacet + " list " + file + " --all", &all), 0) << all;
    EXPECT_EQ(user.find("standard"), std::string::npos) << user;
    EXPECT_NE(all.find("  standard\n"), std::string::npos);
    EXPECT_NE(user.find("Base colour of the diffuse layer."), std::string::npos) << user;
}

// Every standard model in the JSON, each parameter with a default inside its range.
TEST(CliList, JsonOfTheLibraryHasEveryModelWithDefaultsInRange) {
    std::string out, text;
    ASSERT_EQ(runCommand(kFacet + " list --json 2>/dev/null", &out), 0);
    ASSERT_EQ(runCommand(kFacet + " list", &text), 0);
    const auto j = nlohmann::json::parse(out);
    size_t models_in_text = 0;
    for (size_t at = text.find("\nModels:\n"); at != std::string::npos;) {
        size_t next = text.find('\n', at + 1);
        if (next == std::string::npos || text.compare(next + 1, 2, "  ") != 0) break;
        if (text.compare(next + 1, 3, "   ") != 0) ++models_in_text;
        at = next;
    }
    EXPECT_EQ(j["models"].size(), models_in_text);
    EXPECT_GT(j["terms"].size(), 40u);
    for (const auto& m : j["models"])
        for (const auto& p : m["params"]) {
            if (p["range"].is_null()) continue;
            const double lo = p["range"][0], hi = p["range"][1];
            const auto& d = p["default"];
            for (size_t c = 0; c < (d.is_array() ? d.size() : 1); ++c) {
                const double v = d.is_array() ? d[c].get<double>() : d.get<double>();
                EXPECT_TRUE(v >= lo && v <= hi) << m["name"] << "." << p["name"];
            }
        }
}

}  // namespace

namespace {

// The command line by the conventions: help per command, exit 2 for an option that does not
// apply or does not exist, "did you mean" for commands, options, targets, models.
TEST(CliConventions, HelpPerCommand) {
    std::string a, b, all;
    ASSERT_EQ(runCommand(kFacet + " emit --help", &a), 0);
    ASSERT_EQ(runCommand(kFacet + " help emit", &b), 0);
    ASSERT_EQ(runCommand(kFacet + " --help", &all), 0);
    EXPECT_EQ(a, b);
    EXPECT_NE(a.find("--depfile"), std::string::npos) << a;
    EXPECT_EQ(a.find("samples-per-region"), std::string::npos) << "lab's options in emit's help";
    EXPECT_LT(a.size(), all.size());
    EXPECT_NE(all.find("samples-per-region"), std::string::npos);
}

TEST(CliConventions, AnOptionOfAnotherCommandIsAUsageError) {
    const std::string dir = makeTempDir("facet_cli_opt");
    std::string out;
    // `check` has no --backend and no -o: it used to run and write nothing.
    EXPECT_EQ(runCommand(kFacet + " check --backend cpu -o " + dir + "/x.csv --count 10", &out), 2)
        << out;
    EXPECT_NE(out.find("'--backend' does not apply to 'check'"), std::string::npos) << out;
    struct stat st {};
    EXPECT_NE(stat((dir + "/x.csv").c_str(), &st), 0);
    EXPECT_EQ(runCommand(kFacet + " lab --count 5 -o " + dir + "/lab", &out), 2) << out;
}

// Progress goes to stderr only on a terminal: under `script` (a pseudo-terminal) check shows
// "check: 1/1 moon", with --quiet nothing; with stderr a file, nothing either. The results on
// stdout are the same each time.
TEST(CliConventions, ProgressOnlyOnATerminalAndNeverWithQuiet) {
    const std::string dir = makeTempDir("facet_progress");
    const std::string cmd = kFacet + " check --model moon --count 2000 --no-vulkan";
    std::string tty, quiet, piped;
    ASSERT_EQ(runCommand("TERM=xterm script -qec '" + cmd + "' /dev/null", &tty), 0) << tty;
    EXPECT_NE(tty.find("check: 1/1 moon"), std::string::npos) << tty;
    ASSERT_EQ(runCommand("TERM=xterm script -qec '" + cmd + " --quiet' /dev/null", &quiet), 0)
        << quiet;
    EXPECT_EQ(quiet.find("check: 1/1"), std::string::npos) << quiet;
    ASSERT_EQ(runCommand("(" + cmd + " 2>" + dir + "/err.txt)", &piped), 0) << piped;
    EXPECT_EQ(facet::test::readText(dir + "/err.txt"), "");
    EXPECT_EQ(piped.find("check: 1/1"), std::string::npos);
    EXPECT_NE(piped.find("all backends agree"), std::string::npos) << piped;
    EXPECT_NE(quiet.find("all backends agree"), std::string::npos) << quiet;
}

// An error in an imported file names the import chain back to the file given: one note per
// import, innermost first, each at the position of the import's path.
TEST(CliErrors, AnErrorInAnImportedFileShowsTheImportChain) {
    const std::string dir = makeTempDir("facet_chain");
    writeText(dir + "/c.facet", "term F broken(x: float) {\n    return lamber(x)\n}\n");
    writeText(dir + "/b.facet", "// b\nimport \"c.facet\"\n");
    writeText(dir + "/a.facet", "import \"b.facet\"\n");
    std::string out;
    EXPECT_EQ(runCommand(kFacet + " list " + dir + "/a.facet", &out), 1) << out;
    const size_t err = out.find(dir + "/c.facet:2:12: error: ");
    const size_t n1 = out.find(dir + "/b.facet:2:8: note: " + dir + "/c.facet is imported here");
    const size_t n2 = out.find(dir + "/a.facet:1:8: note: " + dir + "/b.facet is imported here");
    EXPECT_NE(err, std::string::npos) << out;
    EXPECT_NE(n1, std::string::npos) << out;
    EXPECT_NE(n2, std::string::npos) << out;
    EXPECT_LT(err, n1);
    EXPECT_LT(n1, n2);
    // The file given itself: no note.
    writeText(dir + "/d.facet", "term F broken(x: float) {\n    return lamber(x)\n}\n");
    EXPECT_EQ(runCommand(kFacet + " list " + dir + "/d.facet", &out), 1) << out;
    EXPECT_EQ(out.find("note:"), std::string::npos) << out;
}

TEST(CliConventions, DidYouMean) {
    struct Case {
        std::string args, says;
        int status;
    } cases[] = {
        {"chek", "unknown command 'chek' (did you mean 'check'?)", 2},
        {"check --cuont 5", "unknown option '--cuont' for 'check' (did you mean '--count'?)", 2},
        {"emit --target=glls -o /tmp/facet_never", "(did you mean 'glsl'?)", 2},
        {"emit --print-output -o /tmp/facet_never", "(did you mean '--print-outputs'?)", 2},
        {"list --jsno", "(did you mean '--json'?)", 2},
        {"check --model standart --count 10 --no-vulkan",
         "no model or material 'standart' (did you mean 'standard'?)", 1},
        {"help chek", "(did you mean 'check'?)", 2},
    };
    for (const Case& c : cases) {
        std::string out;
        EXPECT_EQ(runCommand(kFacet + " " + c.args, &out), c.status) << c.args << "\n" << out;
        EXPECT_NE(out.find(c.says), std::string::npos) << c.args << "\n" << out;
    }
    // Nothing near: no suggestion.
    std::string out;
    EXPECT_EQ(runCommand(kFacet + " zzzzzz", &out), 2);
    EXPECT_EQ(out.find("did you mean"), std::string::npos) << out;
}

// `facet render` (docs/PICTURES.md): bad options are usage errors (2), an unknown name or an
// error in the file is an input error (1, positioned), and nothing is written either way; a
// good run writes the set.
TEST(CliRender, BadInputWritesNothing) {
    const std::string dir = makeTempDir("facet_cli_render");
    {
        std::ofstream bad(dir + "/bad.facet");
        bad << "model m {\n    brdf = \n}\n";
    }
    const std::string out_dir = dir + "/r";
    struct Case {
        std::string args, says;
        int status;
    } cases[] = {
        {"render --light 0,0,0 -o " + out_dir, "--light needs a direction", 2},
        {"render --light 1,2 -o " + out_dir, "--light needs a direction", 2},
        {"render --size 0 -o " + out_dir, "--size needs", 2},
        {"render --camera-distance 0.5 -o " + out_dir, "--camera-distance needs", 2},
        {"render --exposure nan -o " + out_dir, "--exposure needs", 2},
        {"render --intensity -1 -o " + out_dir, "--intensity needs", 2},
        {"render --count 5 -o " + out_dir, "'--count' does not apply to 'render'", 2},
        {"render --size 8", "needs an output folder", 2},
        {"render --model lambert_difuse --no-vulkan -o " + out_dir,
         "(did you mean 'lambert_diffuse'?)", 1},
        {"render " + dir + "/bad.facet -o " + out_dir, "bad.facet:3:1: error", 1},
        {"report --backend cpu -o " + out_dir, "'--backend' does not apply to 'report'", 2},
    };
    for (const Case& c : cases) {
        std::string out;
        EXPECT_EQ(runCommand(kFacet + " " + c.args, &out), c.status) << c.args << "\n" << out;
        EXPECT_NE(out.find(c.says), std::string::npos) << c.args << "\n" << out;
        struct stat st {};
        EXPECT_NE(stat(out_dir.c_str(), &st), 0) << c.args << " wrote " << out_dir;
    }
    std::string out;
    ASSERT_EQ(runCommand(kFacet + " render --model lambert_diffuse,moon --size 16 --no-vulkan -o " +
                             out_dir,
                         &out),
              0)
        << out;
    for (const char* f :
         {"lambert_diffuse/cpu.png", "lambert_diffuse/reference.png",
          "lambert_diffuse/diff_cpu_reference.png", "moon/cpu.png", "render.json", "index.html"}) {
        struct stat st {};
        EXPECT_EQ(stat((out_dir + "/" + f).c_str(), &st), 0) << f;
    }
    struct stat st {};
    EXPECT_NE(stat((out_dir + "/lambert_diffuse/vulkan.png").c_str(), &st), 0) << "--no-vulkan";
}

}  // namespace

namespace {

// `facet list FILE` prints each model parameter as a declaration: its annotation before it, as
// the language takes it (docs/LANGUAGE.md). A model rebuilt from the printed lines lists the
// same, line for line.
TEST(CliList, ParamLinesAreDeclarationsTheLanguageReads) {
    const std::string dir = facet::test::makeTempDir("facet_list");
    auto model = [](const std::string& params) {
        return "model tinted {\n" + params +
               "    let alpha = roughness * roughness\n"
               "    brdf = lambert(albedo) + microfacet(ggx(alpha), smith_ggx_correlated(alpha), "
               "schlick(f0))\n}\n";
    };
    const std::string written = model(
        "    /// Its colour.\n    @role(albedo)\n    param albedo: rgb in [0, 1] = (0.5, 0.25, "
        "0.125)\n"
        "    @role(reflectance)\n    param f0: rgb in [0, 1] = (0.04, 0.04, 0.04)\n"
        "    @role(roughness)\n    param roughness: float in [0.05, 1] = 0.5\n");
    auto list = [&](const std::string& text, std::string* out) {
        const std::string path = dir + "/tinted.facet";
        facet::test::writeText(path, text);
        return runCommand(kFacet + " list " + path, out);
    };
    std::string first, second;
    ASSERT_EQ(list(written, &first), 0) << first;
    std::string lines;  // the printed declarations, each on a line of its own
    size_t params = 0;
    for (size_t at = 0, end; at < first.size(); at = end + 1) {
        end = first.find('\n', at);
        if (end == std::string::npos) end = first.size();
        const std::string line = first.substr(at, end - at);
        if (line.find("param ") == std::string::npos) continue;
        lines += line + "\n";
        ++params;
    }
    ASSERT_EQ(params, 3u) << first;
    EXPECT_NE(lines.find("@role(reflectance) param f0"), std::string::npos) << lines;
    ASSERT_EQ(list(model(lines), &second), 0) << lines << second;
    // The same list but for the doc comment, which the printed lines do not carry.
    const std::string doc = "            Its colour.\n";
    const size_t d = first.find(doc);
    ASSERT_NE(d, std::string::npos) << first;
    EXPECT_EQ(second, first.substr(0, d) + first.substr(d + doc.size()));
}

}  // namespace
