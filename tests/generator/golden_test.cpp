// Snapshot tests: each tests/in/NAME.facet is emitted for every target and compared with
// tests/out/<target>/. One input, every backend's output pinned; a change in the generator
// shows up as a readable diff. The test only reads: tests/update-golden.sh regenerates the
// expected files with the built `facet emit` and prints the diff for review.
#include <dirent.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "../support/test_util.h"
#include "facet/driver.h"

namespace facet {
namespace {

std::vector<std::string> inputs() {
    std::vector<std::string> names;
    std::string dir = std::string(FACET_TESTS_DIR) + "/in";
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d)) {
            std::string n = e->d_name;
            if (n.size() > 6 && n.substr(n.size() - 6) == ".facet")
                names.push_back(n.substr(0, n.size() - 6));
        }
        closedir(d);
    }
    std::sort(names.begin(), names.end());
    return names;
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, MatchesEveryTarget) {
    std::string in = std::string(FACET_TESTS_DIR) + "/in/" + GetParam() + ".facet";
    auto prog = loadProgram({in});
    std::vector<OutputFile> out = emitUnits(unitsOf(*prog, false), {});
    ASSERT_FALSE(out.empty());
    for (const OutputFile& f : out) {
        std::string expected_path = std::string(FACET_TESTS_DIR) + "/out/" + f.path;
        std::string expected = test::readText(expected_path);
        ASSERT_FALSE(expected.empty())
            << "missing " << expected_path << " (tests/update-golden.sh writes it)";
        EXPECT_EQ(f.contents, expected)
            << "differs from " << expected_path
            << " (if the change is intended: tests/update-golden.sh, then review the diff)";
    }
}

INSTANTIATE_TEST_SUITE_P(In, Golden, ::testing::ValuesIn(inputs()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST(Golden, InputsExist) {
    EXPECT_GE(inputs().size(), 3u);
}

}  // namespace
}  // namespace facet
