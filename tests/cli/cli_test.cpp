// `facet emit` as a build system drives it: the outputs listed ahead of time, a depfile naming
// every file read, unchanged outputs not rewritten (no rebuild cascade), GNU `--option=value`.
#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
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
