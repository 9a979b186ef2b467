// compileGlsl: glslang front end and SPIR-V back end, then validation and optimization.
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <atomic>
#include <mutex>
#include <spirv-tools/optimizer.hpp>

#include "facet/emit.h"
#include "facet/ir.h"
#include "facet/runtime/spirv.h"
#include "spirv_env.h"

namespace facet::rt {
namespace {

void initializeGlslangOnce() {
    static std::once_flag once;
    // Never finalized: the tables live for the process, reachable from glslang's globals.
    std::call_once(once, [] { glslang::InitializeProcess(); });
}

// glslang's logs end in newlines and may hold only blank lines when all is well.
bool hasText(const char* log) {
    for (const char* p = log; p && *p; ++p) {
        if (*p != '\n' && *p != ' ' && *p != '\r') return true;
    }
    return false;
}

void setError(std::string* error, std::string text) {
    if (error) *error = std::move(text);
}

bool optimizeModule(const std::vector<uint32_t>& in, std::vector<uint32_t>* out, std::string* error,
                    SpirvEnv env) {
    spvtools::Optimizer optimizer(toolsEnv(env));
    std::string messages;
    optimizer.SetMessageConsumer(
        [&messages](spv_message_level_t, const char*, const spv_position_t&, const char* message) {
            messages += message;
            messages += '\n';
        });
    optimizer.RegisterPerformancePasses();
    if (!optimizer.Run(in.data(), in.size(), out)) {
        setError(error, "spirv-opt failed: " + messages);
        return false;
    }
    return true;
}

std::vector<const PrebuiltModule*>& registry() {
    static std::vector<const PrebuiltModule*> entries;
    return entries;
}
std::atomic<bool> g_use_prebuilt{true};

// The registered module of this name, source, optimization and environment, or null.
const PrebuiltModule* findPrebuilt(const std::string& source, const std::string& name,
                                   bool optimize, SpirvEnv env) {
    if (!g_use_prebuilt.load(std::memory_order_relaxed)) return nullptr;
    for (const PrebuiltModule* m : registry())
        if (m->optimize == optimize && m->env == env && name == m->name && source == m->source)
            return m;
    return nullptr;
}

}  // namespace

void registerPrebuiltModules(const PrebuiltModule* table, size_t count) {
    for (size_t i = 0; i < count; ++i) registry().push_back(&table[i]);
}

const std::vector<const PrebuiltModule*>& prebuiltModules() {
    return registry();
}

bool usePrebuiltModules(bool on) {
    return g_use_prebuilt.exchange(on);
}

bool compileGlsl(const std::string& source, const std::string& name, bool optimize,
                 SpirvModule* out, std::string* error, SpirvEnv env) {
    if (const PrebuiltModule* m = findPrebuilt(source, name, optimize, env)) {
        out->words.assign(m->words, m->words + m->word_count);
        out->instructions_unoptimized = m->instructions_unoptimized;
        out->instructions = countInstructions(out->words);
        return true;
    }
    initializeGlslangOnce();
    const EShMessages messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);

    // The stage follows the name: a ".frag" name is a fragment shader, anything else compute.
    const bool frag = name.size() > 5 && name.compare(name.size() - 5, 5, ".frag") == 0;
    const EShLanguage stage = frag ? EShLangFragment : EShLangCompute;
    glslang::TShader shader(stage);
    const char* text = source.c_str();
    const int length = static_cast<int>(source.size());
    const char* names = name.c_str();
    shader.setStringsWithLengthsAndNames(&text, &length, &names, 1);
    shader.setEnvInput(glslang::EShSourceGlsl, stage, glslang::EShClientVulkan, 100);
    // Each Vulkan version with the newest SPIR-V it takes (spirv.h, SpirvEnv).
    const glslang::EShTargetClientVersion client[] = {
        glslang::EShTargetVulkan_1_0, glslang::EShTargetVulkan_1_1, glslang::EShTargetVulkan_1_2,
        glslang::EShTargetVulkan_1_3};
    const glslang::EShTargetLanguageVersion spv[] = {
        glslang::EShTargetSpv_1_0, glslang::EShTargetSpv_1_3, glslang::EShTargetSpv_1_5,
        glslang::EShTargetSpv_1_6};
    shader.setEnvClient(glslang::EShClientVulkan, client[static_cast<int>(env)]);
    shader.setEnvTarget(glslang::EShTargetSpv, spv[static_cast<int>(env)]);
    const bool parsed = shader.parse(GetDefaultResources(), 450, false, messages);
    if (!parsed || hasText(shader.getInfoLog())) {
        // A log on a successful parse holds warnings, which we treat as errors.
        setError(error, std::string(shader.getInfoLog()) + shader.getInfoDebugLog());
        return false;
    }

    glslang::TProgram program;
    program.addShader(&shader);
    if (!program.link(messages) || hasText(program.getInfoLog())) {
        setError(error, std::string(program.getInfoLog()) + program.getInfoDebugLog());
        return false;
    }

    SpirvModule module;
    spv::SpvBuildLogger logger;
    glslang::SpvOptions options;
    options.disableOptimizer = true;  // spirv-opt runs below, under our control
    options.validate = false;         // likewise the validator
    glslang::GlslangToSpv(*program.getIntermediate(stage), module.words, &logger, &options);
    const std::string log = logger.getAllMessages();
    if (!log.empty()) {
        setError(error, name + ": SPIR-V generation: " + log);
        return false;
    }
    module.instructions_unoptimized = countInstructions(module.words);
    // spirv-opt validates its input itself (OptimizerOptions' validator, on by default): the
    // module is validated here only when it is not optimized, so that it is validated once.
    if (!optimize && !validateSpirv(module.words, error, env)) return false;

    if (optimize) {
        std::vector<uint32_t> optimized;
        if (!optimizeModule(module.words, &optimized, error, env)) return false;
        if (!validateSpirv(optimized, error, env)) {
            if (error) *error = "after spirv-opt: " + *error;
            return false;
        }
        module.words = std::move(optimized);
    }
    module.instructions = countInstructions(module.words);
    *out = std::move(module);
    return true;
}

GlslJob computeShaderJob(const Function& fn) {
    GlslJob job;
    job.source = emitGlslCompute(fn);
    job.name = fn.name + ".comp";
    return job;
}

GlslJob sweepShaderJob(const Function& fn, bool records) {
    GlslJob job;
    job.source = emitGlslSweep(fn, records);
    job.name = fn.name + ".sweep.comp";
    return job;
}

bool compileJob(const GlslJob& job, SpirvModule* out, std::string* error) {
    return compileGlsl(job.source, job.name, true, out, error);
}

}  // namespace facet::rt
