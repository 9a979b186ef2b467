// The error corpus: each tests/errors/*.facet is one malformed file; its first line says where
// the error is and how its message begins:
//
//     // expect: LINE:COL: MESSAGE
//     // expect: FILE:LINE:COL: MESSAGE
//
// The second form is for an error inside another file (an imported one); FILE is relative to
// tests/errors. The test loads the file with loadProgram() and requires a CompileError at exactly
// that line and column whose message starts with MESSAGE, in which ${DIR} stands for the path of
// tests/errors. Only the top folder is the corpus: imports/ holds the files the import cases
// import, which are not cases. A file without an expect line fails the test.
//
// The CLI tests run the real `facet` binary on a few corpus files: exit status 1, the
// `file:line:col: error:` diagnostic on stderr, and no output written by a failed `emit`.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "facet/program.h"
#include "test_util.h"

namespace {

namespace fs = std::filesystem;

const std::string kDir = FACET_ERRORS_DIR;

std::vector<std::string> corpusFiles() {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(kDir))
        if (e.is_regular_file() && e.path().extension() == ".facet")
            names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// How many diagnostics a (possibly combined) CompileError's text holds.
size_t errorCount(const std::string& what) {
    size_t n = 0;
    for (size_t at = what.find(": error: "); at != std::string::npos;
         at = what.find(": error: ", at + 1))
        ++n;
    return n;
}

std::string firstLine(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    std::getline(in, line);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
}

struct Expectation {
    bool ok = false;
    std::string file;  // relative to tests/errors; empty: the case itself
    uint32_t line = 0, col = 0;
    std::string message;
};

Expectation parseExpectation(const std::string& first) {
    static const std::regex re(R"(^// expect: (?:([^\s:]+):)?(\d+):(\d+): (.+)$)");
    std::smatch m;
    Expectation e;
    if (!std::regex_match(first, m, re)) return e;
    e.ok = true;
    e.file = m[1].str();
    e.line = static_cast<uint32_t>(std::stoul(m[2].str()));
    e.col = static_cast<uint32_t>(std::stoul(m[3].str()));
    e.message = m[4].str();
    for (size_t at; (at = e.message.find("${DIR}")) != std::string::npos;)
        e.message.replace(at, 6, kDir);
    return e;
}

class ErrorCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(ErrorCorpus, FailsWhereAndHowItsFirstLineSays) {
    const std::string path = kDir + "/" + GetParam();
    Expectation want = parseExpectation(firstLine(path));
    ASSERT_TRUE(want.ok)
        << path << ": the first line must be '// expect: [FILE:]LINE:COL: MESSAGE', found '"
        << firstLine(path) << "'";
    const std::string want_file = want.file.empty() ? path : kDir + "/" + want.file;
    try {
        facet::loadProgram({path});
        FAIL() << path << " loaded without an error; expected " << want.line << ":" << want.col
               << ": " << want.message;
    } catch (const facet::CompileError& e) {
        std::string what = e.what();
        ASSERT_NE(e.loc().file, nullptr) << what;
        EXPECT_EQ(e.loc().file->path, want_file) << what;
        EXPECT_EQ(e.loc().line, want.line) << what;
        EXPECT_EQ(e.loc().col, want.col) << what;
        EXPECT_EQ(e.message().compare(0, want.message.size(), want.message), 0)
            << "message: " << e.message() << "\nexpected it to start with: " << want.message;
        // The formatted diagnostic: location and message, the offending line, a caret under it.
        std::ostringstream head;
        head << want_file << ":" << want.line << ":" << want.col << ": error: " << e.message();
        EXPECT_EQ(what.compare(0, head.str().size(), head.str()), 0) << what;
        std::string text = e.loc().file->lineText(e.loc().line);
        std::string caret;
        for (uint32_t i = 1; i < e.loc().col && i - 1 < text.size(); ++i)
            caret += text[i - 1] == '\t' ? '\t' : ' ';
        EXPECT_NE(what.find("\n    " + text + "\n    " + caret + "^"), std::string::npos)
            << "no source line and caret in:\n"
            << what;
        // Each file holds one mistake: the parser's recovery after it must not report another.
        EXPECT_EQ(errorCount(what), 1u) << what;
    }
}

// Independent mistakes in one file are reported together, in order: the parser skips to the
// next declaration after each (tests/errors/several/three_mistakes.facet names them).
TEST(ErrorRecovery, ThreeIndependentSyntaxErrorsAreReportedTogether) {
    const std::string path = kDir + "/several/three_mistakes.facet";
    try {
        facet::loadProgram({path});
        FAIL() << "loaded without an error";
    } catch (const facet::CompileError& e) {
        const std::string what = e.what();
        // The first is the exception's own position; all three are in what(), in file order.
        EXPECT_EQ(e.loc().line, 6u) << what;
        const char* want[] = {":6:1: error: expected an expression, found '}'",
                              ":14:1: error: expected a parameter name, found keyword 'model'",
                              ":15:13: error: expected ':' and the parameter's type"};
        size_t from = 0;
        for (const char* w : want) {
            const size_t at = what.find(w, from);
            EXPECT_NE(at, std::string::npos) << w << " (in order) in:\n" << what;
            if (at != std::string::npos) from = at;
        }
        // And nothing else: no error where the parser resumed.
        EXPECT_EQ(errorCount(what), 3u) << what;
    }
}

// Recovery stops at 20 errors (a file of garbage does not print thousands).
TEST(ErrorRecovery, AtMostTwentyErrorsPerFile) {
    std::string text;
    for (int i = 0; i < 50; ++i) text += "model m" + std::to_string(i) + " { brdf = }\n";
    const std::string path = facet::test::makeTempDir("facet_recovery") + "/many.facet";
    ASSERT_TRUE(facet::test::writeText(path, text));
    try {
        facet::loadProgram({path});
        FAIL() << "loaded without an error";
    } catch (const facet::CompileError& e) {
        const std::string what = e.what();
        EXPECT_EQ(errorCount(what), 20u);
    }
}

INSTANTIATE_TEST_SUITE_P(Files, ErrorCorpus, ::testing::ValuesIn(corpusFiles()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                             std::string n =
                                 info.param.substr(0, info.param.size() - 6);  // no ".facet"
                             for (char& c : n)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

TEST(ErrorCorpusFiles, CoverEveryKindOfError) {
    // Not a proof of coverage, a guard against the corpus shrinking by accident.
    EXPECT_GE(corpusFiles().size(), 60u);
}

TEST(ErrorCorpusFiles, AMissingFileOnTheCommandLineIsAnErrorWithoutLocation) {
    try {
        facet::loadProgram({kDir + "/imports/no_such_file.facet"});
        FAIL() << "loaded a file that does not exist";
    } catch (const facet::CompileError& e) {
        EXPECT_EQ(e.loc().file, nullptr);
        EXPECT_EQ(e.message().rfind("cannot open '", 0), 0u) << e.message();
        EXPECT_EQ(std::string(e.what()).rfind("facet: error: cannot open '", 0), 0u) << e.what();
    }
}

// ---- the facet binary --------------------------------------------------------------------

struct CliResult {
    int status = -1;  // exit status, or -1 when it did not exit normally
    std::string err;
};

std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string tempPath(const char* what) {
    std::string tmpl =
        (fs::temp_directory_path() / (std::string("facet_err_") + what + "_XXXXXX")).string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    char* dir = mkdtemp(buf.data());
    return dir ? std::string(dir) : std::string();
}

CliResult runFacet(const std::string& args) {
    std::string scratch = tempPath("stderr");
    std::string err_path = scratch + "/stderr.txt";
    int rc = std::system(
        (quote(FACET_BINARY) + " " + args + " >/dev/null 2>" + quote(err_path)).c_str());
    CliResult r;
    r.status = rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    std::ifstream in(err_path);
    std::ostringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    fs::remove_all(scratch);
    return r;
}

class FacetBinary : public ::testing::TestWithParam<std::string> {};

TEST_P(FacetBinary, ListExitsWithStatus1AndTheDiagnostic) {
    const std::string path = kDir + "/" + GetParam();
    Expectation want = parseExpectation(firstLine(path));
    ASSERT_TRUE(want.ok);
    CliResult r = runFacet("list " + quote(path));
    EXPECT_EQ(r.status, 1) << r.err;
    std::string prefix =
        path + ":" + std::to_string(want.line) + ":" + std::to_string(want.col) + ": error: ";
    EXPECT_EQ(r.err.rfind(prefix, 0), 0u)
        << "stderr: " << r.err << "\nexpected it to start with: " << prefix;
    EXPECT_NE(r.err.find("^"), std::string::npos) << r.err;
}

TEST_P(FacetBinary, EmitExitsWithStatus1AndWritesNothing) {
    const std::string path = kDir + "/" + GetParam();
    std::string out = tempPath("emit");
    ASSERT_FALSE(out.empty());
    // Into an existing empty folder, and into one that does not exist yet (emit would create it).
    CliResult r = runFacet("emit " + quote(path) + " -o " + quote(out));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(": error: "), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(out)) << "a failed emit left files in " << out;
    std::string fresh = out + "/generated";
    r = runFacet("emit " + quote(path) + " -o " + quote(fresh));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_FALSE(fs::exists(fresh)) << "a failed emit created " << fresh;
    fs::remove_all(out);
}

// One lexical, one syntax and one type error: each stage's errors reach the command line.
INSTANTIATE_TEST_SUITE_P(Files, FacetBinary,
                         ::testing::Values("lex_stray_at.facet", "eof_in_expression.facet",
                                           "type_rgb_comparison.facet"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                             return info.param.substr(0, info.param.find('.'));
                         });

TEST(FacetBinaryUsage, UnknownCommandExits2) {
    CliResult r = runFacet("frobnicate");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("unknown command 'frobnicate'"), std::string::npos) << r.err;
}

TEST(FacetBinaryUsage, EmitWithoutOutputFolderExits2) {
    CliResult r = runFacet("emit " + quote(kDir + "/lex_stray_at.facet"));
    EXPECT_EQ(r.status, 2) << r.err;
}

TEST(FacetBinaryUsage, NoArgumentsExits2) {
    EXPECT_EQ(runFacet("").status, 2);
}

}  // namespace
