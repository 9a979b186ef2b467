// GLSL -> SPIR-V: compilation, warnings as errors, messages, validation, optimization.
#include "facet/runtime/spirv.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "test_shaders.h"

namespace facet::rt {
namespace {

double millisecondsToCompile(const char* source) {
    const auto start = std::chrono::steady_clock::now();
    SpirvModule module;
    std::string error;
    EXPECT_TRUE(compileGlsl(source, "kernel.comp", true, &module, &error)) << error;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    // Every compile, the first included, yields a valid module.
    EXPECT_GE(module.words.size(), 5u);
    if (!module.words.empty()) {
        EXPECT_EQ(module.words[0], 0x07230203u);  // the SPIR-V magic
    }
    EXPECT_TRUE(validateSpirv(module.words, &error)) << error;
    return ms;
}

// Must run first in the process to see glslang's initialization; gtest runs tests in order.
TEST(SpirvCompile, FirstCompileVersusLater) {
    const double first = millisecondsToCompile(test::kSqrtKernel);
    double later = 0;
    constexpr int kLater = 10;
    for (int i = 0; i < kLater; ++i) later += millisecondsToCompile(test::kSqrtKernel);
    EXPECT_GT(first, 0.0);
    EXPECT_GT(later, 0.0);
    std::printf("compile + validate + optimize: first %.2f ms, later %.2f ms on average\n", first,
                later / kLater);
    RecordProperty("first_compile_ms", std::to_string(first));
    RecordProperty("later_compile_ms", std::to_string(later / kLater));
}

TEST(SpirvCompile, CompilesValidatesAndOptimizes) {
    SpirvModule plain, optimized;
    std::string error;
    ASSERT_TRUE(compileGlsl(test::kSqrtKernel, "kernel.comp", false, &plain, &error)) << error;
    ASSERT_TRUE(compileGlsl(test::kSqrtKernel, "kernel.comp", true, &optimized, &error)) << error;
    ASSERT_GE(plain.words.size(), 5u);
    EXPECT_EQ(plain.words[0], 0x07230203u);
    EXPECT_EQ(plain.words[1], 0x00010300u);  // SPIR-V 1.3
    EXPECT_EQ(plain.instructions, plain.instructions_unoptimized);
    EXPECT_EQ(optimized.instructions_unoptimized, plain.instructions);
    EXPECT_LT(optimized.instructions, optimized.instructions_unoptimized);
    EXPECT_EQ(optimized.instructions, countInstructions(optimized.words));
    EXPECT_TRUE(validateSpirv(plain.words, &error)) << error;
    EXPECT_TRUE(validateSpirv(optimized.words, &error)) << error;
    // `precise` survives optimization.
    EXPECT_NE(disassemble(optimized.words).find("NoContraction"), std::string::npos);
}

TEST(SpirvCompile, WarningIsAnError) {
    const char* source = R"(#version 450
#extension GL_EXT_no_such_extension : enable
layout(local_size_x = 64) in;
void main() {}
)";
    SpirvModule module;
    std::string error;
    EXPECT_FALSE(compileGlsl(source, "warn.comp", true, &module, &error));
    EXPECT_NE(error.find("WARNING"), std::string::npos) << error;
    EXPECT_NE(error.find("warn.comp:2"), std::string::npos) << error;
    EXPECT_TRUE(module.words.empty());
}

TEST(SpirvCompile, SyntaxErrorNamesTheLine) {
    const char* source = R"(#version 450
layout(local_size_x = 64) in;
void main() {
    float x = 1.0 +;
}
)";
    SpirvModule module;
    std::string error;
    EXPECT_FALSE(compileGlsl(source, "broken.comp", true, &module, &error));
    EXPECT_NE(error.find("ERROR: broken.comp:4:"), std::string::npos) << error;
}

TEST(SpirvTools, RejectsGarbage) {
    std::string error;
    EXPECT_FALSE(validateSpirv({0x07230203u, 0x00010300u, 0, 1, 0, 0xdeadbeefu}, &error));
    EXPECT_NE(error.find("spirv-val"), std::string::npos) << error;
    EXPECT_EQ(countInstructions({}), 0u);
    EXPECT_NE(disassemble({1, 2, 3}).find("failed"), std::string::npos);
}

TEST(SpirvTools, HeaderIsDeterministic) {
    const std::vector<uint32_t> words = {0x07230203u, 0x00010300u, 0x000d000bu, 9,          0,
                                         1,           2,           3,           0xffffffffu};
    const std::string header = spirvHeader("kKernel", words);
    EXPECT_EQ(header,
              "// SPIR-V module, 9 words. Generated; do not edit.\n"
              "#pragma once\n\n#include <cstdint>\n\n"
              "inline constexpr std::uint32_t kKernel[] = {\n"
              "    0x07230203u, 0x00010300u, 0x000d000bu, 0x00000009u, 0x00000000u, "
              "0x00000001u, 0x00000002u, 0x00000003u,\n"
              "    0xffffffffu,\n"
              "};\n");
    EXPECT_EQ(header, spirvHeader("kKernel", words));
}

}  // namespace
}  // namespace facet::rt
