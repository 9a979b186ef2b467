// GLSL -> SPIR-V in process: glslang (compute, GLSL 450, Vulkan 1.1 / SPIR-V 1.3), then
// SPIRV-Tools validation and its performance passes.
//
// Cost (RelWithDebInfo, this container, the 20-line kernel of tests/runtime): the first compile
// in a process also initializes glslang's built-in symbol tables and takes ~145-200 ms; later
// ones take ~2-3 ms (compile + validate + optimize + validate). The test
// SpirvCompile.FirstCompileVersusLater prints the figures. compileGlsl may be called from
// several threads at once (glslang is initialized once, under std::call_once).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace facet {
struct Function;
}

namespace facet::rt {

// The Vulkan environment a module is compiled and validated for (`facet emit --target-env`):
// Vulkan 1.0 takes SPIR-V 1.0, 1.1 SPIR-V 1.3, 1.2 SPIR-V 1.5, 1.3 SPIR-V 1.6. The runners use
// Vulkan 1.1 (lavapipe and every Vulkan 1.1 driver load it).
enum class SpirvEnv { Vulkan1_0, Vulkan1_1, Vulkan1_2, Vulkan1_3 };
inline constexpr SpirvEnv kDefaultSpirvEnv = SpirvEnv::Vulkan1_1;
// "vulkan1.0" ... "vulkan1.3", as glslangValidator's and glslc's --target-env spell them.
const char* spirvEnvName(SpirvEnv env);
bool parseSpirvEnv(const std::string& name, SpirvEnv* out);

struct SpirvModule {
    std::vector<uint32_t> words;          // the module, validated (and optimized if asked)
    size_t instructions_unoptimized = 0;  // as glslang emitted it
    size_t instructions = 0;              // in `words`
};

// Compiles a GLSL 450 compute shader. Any glslang warning is an error (emitted GLSL must be
// warning-free). The result is validated, and with `optimize` run through spirv-opt's
// performance passes and validated again. On failure returns false and sets *error to the
// glslang info log or the validator's message (lines as "name:LINE: ..."); *out is untouched.
// The stage follows `name`: "*.frag" compiles a fragment shader, any other name a compute one.
bool compileGlsl(const std::string& source, const std::string& name, bool optimize,
                 SpirvModule* out, std::string* error, SpirvEnv env = kDefaultSpirvEnv);

// Modules compiled when facet was built: the standard library's compute and sweep shaders
// (runtime/tools/embed_stdlib_spirv.cpp writes them into an object library that the `facet`
// executable links; it registers them before main). compileGlsl returns one of them, without
// running glslang, for the same name, source, optimization and environment: what glslang and
// SPIRV-Tools gave for that source at build time, the same libraries as at run time
// (PrebuiltSpirv.EveryEntryIsWhatGlslangCompiles compiles every entry again). It saves the
// process glslang's initialization and the library's compiles (0.25-0.5 s of a `facet check`).
struct PrebuiltModule {
    const char* name;
    const char* source;
    bool optimize;
    SpirvEnv env;
    const uint32_t* words;
    size_t word_count;
    size_t instructions_unoptimized;
};
// Adds `count` entries (kept by pointer: static storage). Not thread-safe: before main.
void registerPrebuiltModules(const PrebuiltModule* table, size_t count);
// The registered entries, in registration order.
const std::vector<const PrebuiltModule*>& prebuiltModules();
// Whether compileGlsl may return a registered module (default true); returns the former
// setting. Off, every compile runs glslang (the test that compares the two).
bool usePrebuiltModules(bool on);

// One shader for compileGlslAll: compileGlsl's source and name, and what came of it.
struct GlslJob {
    std::string source, name;
    SpirvModule module;
    std::string error;   // empty on success
    double seconds = 0;  // its own compile time
};
// compileGlsl (optimized, for `env`) of every job, on up to `threads` threads. Each job is
// compiled alone and its result lands in it: the same modules for any thread count.
void compileGlslAll(std::vector<GlslJob>* jobs, unsigned threads, SpirvEnv env = kDefaultSpirvEnv);

// fn's compute harness (emitGlslCompute) and sweep (emitGlslSweep) as compile jobs, under the
// one name each goes by, NAME.comp and NAME.sweep.comp: the checker, the bench, the chart, the
// scene planner and the prebuilt table (found by name and source) all take them from here.
GlslJob computeShaderJob(const Function& fn);
GlslJob sweepShaderJob(const Function& fn, bool records = false);
// compileGlsl of a job's source and name, optimized, for the default environment.
bool compileJob(const GlslJob& job, SpirvModule* out, std::string* error);

// Number of instructions in a module (0 for anything shorter than the 5-word header).
size_t countInstructions(const std::vector<uint32_t>& words);

// SPIRV-Tools validation for the environment; *error gets the message on failure.
bool validateSpirv(const std::vector<uint32_t>& words, std::string* error,
                   SpirvEnv env = kDefaultSpirvEnv);

// Human-readable assembly (friendly names); the error text if the module does not parse.
std::string disassemble(const std::vector<uint32_t>& words);

// A complete, deterministic C++ header defining
//   inline constexpr std::uint32_t <symbol>[] = {0x07230203u, ...};
// eight words a line. `symbol` is used as given (a C++ identifier).
std::string spirvHeader(const std::string& symbol, const std::vector<uint32_t>& words);
// Just the array definition of spirvHeader (for a header holding several modules).
std::string spirvArray(const std::string& symbol, const std::vector<uint32_t>& words);

// Registers the `spirv` generator target (facet/target.h): every shader of the glsl target
// compiled, validated and optimized, as spirv/<shader>.spv and spirv/<unit>_spirv.h.
void registerSpirvTarget();

// How many threads the spirv target compiles its shaders on: set here (0 = unset), else the
// environment's FACET_JOBS, else one per hardware thread. The output is byte-identical for
// every thread count (tests/runtime/spirv_test.cpp).
void setSpirvCompileThreads(unsigned threads);
unsigned spirvCompileThreads();

// What the spirv target writes (`facet emit --target-env ENV --vn PREFIX`): the environment,
// and the prefix of the header's array names, PREFIX<model>_comp and PREFIX<model>_frag (like
// glslangValidator's --vn; default "facet_spirv_"). The prefix must be a C identifier.
struct SpirvEmitSettings {
    SpirvEnv env = kDefaultSpirvEnv;
    std::string symbol_prefix = "facet_spirv_";
};
void setSpirvEmitSettings(const SpirvEmitSettings& settings);
SpirvEmitSettings spirvEmitSettings();

}  // namespace facet::rt
