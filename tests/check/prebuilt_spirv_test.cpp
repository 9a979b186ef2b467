// The standard library's shaders compiled at build time (facet/runtime/spirv.h, PrebuiltModule;
// runtime/tools/embed_stdlib_spirv.cpp): each entry is what glslang and SPIRV-Tools give for its
// source now, every shader a check of the library compiles is among them, and a source that is
// not an entry's is compiled.
#include <gtest/gtest.h>

#include <algorithm>

#include "facet/driver.h"
#include "facet/emit.h"
#include "facet/runtime/check.h"
#include "facet/runtime/spirv.h"

namespace facet::rt {
namespace {

// Turns the prebuilt modules off for a scope.
struct WithoutPrebuilt {
    bool was = usePrebuiltModules(false);
    ~WithoutPrebuilt() { usePrebuiltModules(was); }
};

SpirvModule compiled(const std::string& source, const std::string& name) {
    SpirvModule m;
    std::string error;
    EXPECT_TRUE(compileGlsl(source, name, true, &m, &error)) << name << ": " << error;
    return m;
}

const PrebuiltModule* entry(const std::string& name, const std::string& source) {
    for (const PrebuiltModule* m : prebuiltModules())
        if (name == m->name && source == m->source) return m;
    return nullptr;
}

TEST(PrebuiltSpirv, EveryEntryIsWhatGlslangCompiles) {
    ASSERT_GE(prebuiltModules().size(), 64u);  // 32 models and materials, each compute and sweep
    WithoutPrebuilt off;
    for (const PrebuiltModule* m : prebuiltModules()) {
        const SpirvModule fresh = compiled(m->source, m->name);
        ASSERT_EQ(fresh.words, std::vector<uint32_t>(m->words, m->words + m->word_count))
            << m->name;
        EXPECT_EQ(fresh.instructions_unoptimized, m->instructions_unoptimized) << m->name;
    }
}

TEST(PrebuiltSpirv, EveryLibraryShaderACheckCompilesIsPrebuilt) {
    auto prog = loadProgram({});
    UnitCode code;
    std::string error;
    ASSERT_TRUE(prepareUnits(unitsOf(*prog, true), true, "", &code, &error, true)) << error;
    ASSERT_GE(code.f32.size(), 32u);
    for (const Function& fn : code.f32) {
        EXPECT_TRUE(entry(fn.name + ".comp", emitGlslCompute(fn))) << fn.name;
        EXPECT_TRUE(entry(fn.name + ".sweep.comp", emitGlslSweep(fn))) << fn.name;
    }
}

// An entry's name with another source (its result's fourth lane 1, not 0): glslang's module
// for that source, not the entry's.
TEST(PrebuiltSpirv, AnEditedSourceIsCompiled) {
    const PrebuiltModule* m = prebuiltModules().at(0);
    ASSERT_NE(std::string(m->name).find(".comp"), std::string::npos);
    std::string edited = m->source;
    const size_t at = edited.find("= vec4(f, 0.0);");
    ASSERT_NE(at, std::string::npos) << m->name;
    edited.replace(at, 15, "= vec4(f, 1.0);");
    EXPECT_FALSE(entry(m->name, edited));
    const SpirvModule with = compiled(edited, m->name);
    EXPECT_NE(with.words, std::vector<uint32_t>(m->words, m->words + m->word_count));
    WithoutPrebuilt off;
    EXPECT_EQ(with.words, compiled(edited, m->name).words);
}

}  // namespace
}  // namespace facet::rt
