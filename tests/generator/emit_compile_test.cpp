// Everything the generator emits compiles: GLSL with glslangValidator (no warnings), C++ with
// g++ -std=c++17 -Wall -Wextra -Werror -pedantic. And emission is deterministic.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "../support/test_util.h"
#include "facet/driver.h"
#include "facet/files.h"

namespace facet {
namespace {

std::vector<OutputFile> stdlibOutput() {
    static std::vector<OutputFile> out = [] {
        auto prog = loadProgram({});
        return emitUnits(unitsOf(*prog, true), {});
    }();
    return out;
}

std::string writeAll(const std::vector<OutputFile>& files) {
    std::string dir = test::makeTempDir("facet_emit");
    for (const OutputFile& f : files) {
        std::string err;
        EXPECT_TRUE(writeFileAtomic(dir + "/" + f.path, f.contents, &err)) << err;
    }
    return dir;
}

TEST(EmitCompile, EveryShaderCompilesWithoutWarnings) {
    std::string dir = writeAll(stdlibOutput());
    size_t shaders = 0;
    for (const OutputFile& f : stdlibOutput()) {
        bool comp = f.path.size() > 5 && f.path.substr(f.path.size() - 5) == ".comp";
        bool frag = f.path.size() > 5 && f.path.substr(f.path.size() - 5) == ".frag";
        if (!comp && !frag) continue;
        ++shaders;
        std::string out;
        int rc = test::runCommand(std::string(FACET_GLSLANG_VALIDATOR) + " -V " + dir + "/" +
                                      f.path + " -o " + dir + "/x.spv",
                                  &out);
        EXPECT_EQ(rc, 0) << f.path << "\n" << out;
        EXPECT_EQ(out.find("WARNING"), std::string::npos) << f.path << "\n" << out;
    }
    EXPECT_GE(shaders, 2u * 14u) << "a compute and a fragment shader for each standard model";
}

TEST(EmitCompile, GlslLibraryCompilesInsideAShader) {
    std::string dir = writeAll(stdlibOutput());
    std::ofstream(dir + "/lib.comp") << "#version 450\nlayout(local_size_x = 1) in;\n"
                                        "#extension GL_GOOGLE_include_directive : require\n"
                                        "#include \"glsl/facet_stdlib.glsl\"\nvoid main() {}\n";
    std::string out;
    int rc = test::runCommand(
        std::string(FACET_GLSLANG_VALIDATOR) + " -V " + dir + "/lib.comp -o " + dir + "/lib.spv",
        &out);
    EXPECT_EQ(rc, 0) << out;
    EXPECT_EQ(out.find("WARNING"), std::string::npos) << out;
}

TEST(EmitCompile, CppHeadersCompileWarningFreePedantic) {
    std::string dir = writeAll(stdlibOutput());
    std::ofstream(dir + "/both.cpp")
        << "#include \"cpp/facet_stdlib.h\"\n#include \"cpp-double/facet_stdlib_double.h\"\n"
           "int main() { facet::Geometry g{}; return facet::f32::model_standard(g, "
           "glm::vec3(0.5f), 0.0f, 0.5f).x > 0.0f; }\n";
    std::string out;
    int rc =
        test::runCommand(std::string(FACET_CXX) +
                             " -std=c++17 -Wall -Wextra -Werror -pedantic -ffp-contract=off -c " +
                             dir + "/both.cpp -I" + dir + " -o " + dir + "/both.o",
                         &out);
    EXPECT_EQ(rc, 0) << out;
}

TEST(EmitCompile, AbiSourceCompilesWarningFreePedantic) {
    std::string dir = writeAll(stdlibOutput());
    std::string out;
    int rc =
        test::runCommand(std::string(FACET_CXX) +
                             " -std=c++17 -Wall -Wextra -Werror -pedantic -ffp-contract=off -c " +
                             dir + "/cpp/facet_stdlib_abi.cpp -I" + dir + "/cpp -I" + dir +
                             "/cpp-double -o " + dir + "/abi.o",
                         &out);
    EXPECT_EQ(rc, 0) << out;
}

TEST(EmitCompile, EmissionIsDeterministic) {
    auto a = loadProgram({});
    auto b = loadProgram({});
    std::vector<OutputFile> x = emitUnits(unitsOf(*a, true), {}),
                            y = emitUnits(unitsOf(*b, true), {});
    ASSERT_EQ(x.size(), y.size());
    for (size_t i = 0; i < x.size(); ++i) {
        EXPECT_EQ(x[i].path, y[i].path);
        EXPECT_TRUE(x[i].contents == y[i].contents) << x[i].path;
    }
}

TEST(EmitCompile, TwoCliRunsWriteByteIdenticalTrees) {
    std::string d1 = test::makeTempDir("facet_emit"), d2 = test::makeTempDir("facet_emit"), out;
    ASSERT_EQ(test::runCommand(std::string(FACET_BINARY) + " emit -o " + d1, &out), 0) << out;
    ASSERT_EQ(test::runCommand(std::string(FACET_BINARY) + " emit -o " + d2, &out), 0) << out;
    EXPECT_EQ(test::runCommand("diff -r " + d1 + " " + d2, &out), 0) << out;
    EXPECT_EQ(test::runCommand("ls -R " + d1 + " | grep -c '\\.tmp\\.'", &out), 1)
        << "a temporary file was left behind";
}

TEST(EmitCompile, ListShowsEveryStandardModel) {
    std::string out;
    ASSERT_EQ(test::runCommand(std::string(FACET_BINARY) + " list", &out), 0) << out;
    auto prog = loadProgram({});
    for (const auto& [name, m] : prog->models)
        EXPECT_NE(out.find("  " + name + "\n"), std::string::npos) << name;
    for (const auto& [name, t] : prog->terms)
        EXPECT_NE(out.find(" " + name + "("), std::string::npos) << name;
}

}  // namespace
}  // namespace facet

namespace facet {
namespace {

// GLSL leaves min, max and clamp undefined when an operand is NaN (GLSL 4.60, 8.3), and the
// guards rely on NaN losing (facet_min/facet_max: minNum). Lavapipe's native min happens to
// return the other operand too, so a value test there cannot tell: the rule is checked on the
// text. Every emitted GLSL file (prelude included), comments removed, calls none of the three.
TEST(EmitGlsl, NoNativeMinMaxOrClamp) {
    const std::regex native(R"((^|[^A-Za-z0-9_])(min|max|clamp)\s*\()");
    const std::regex comment(R"(//[^\n]*)");
    size_t files = 0;
    for (const OutputFile& f : stdlibOutput()) {
        if (f.path.rfind("glsl/", 0) != 0) continue;
        ++files;
        const std::string code = std::regex_replace(f.contents, comment, "");
        std::smatch m;
        if (std::regex_search(code, m, native)) {
            const size_t at = static_cast<size_t>(m.position(0));
            ADD_FAILURE() << f.path << " calls the native '" << m.str(2)
                          << "': " << code.substr(at > 40 ? at - 40 : 0, 100);
        }
    }
    EXPECT_GT(files, 2u);
}

}  // namespace
}  // namespace facet
