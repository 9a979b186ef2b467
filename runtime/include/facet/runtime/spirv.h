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

namespace facet::rt {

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
                 SpirvModule* out, std::string* error);

// Number of instructions in a module (0 for anything shorter than the 5-word header).
size_t countInstructions(const std::vector<uint32_t>& words);

// SPIRV-Tools validation for the Vulkan 1.1 environment; *error gets the message on failure.
bool validateSpirv(const std::vector<uint32_t>& words, std::string* error);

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

}  // namespace facet::rt
