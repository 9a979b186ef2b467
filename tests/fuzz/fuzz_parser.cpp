// libFuzzer target over the whole generator: the bytes are one file's text. A CompileError is
// the expected answer to malformed input; anything else (another exception, a crash, a
// sanitizer report, a hang) is a finding. Inputs that load are lowered, optimized and emitted
// for every target, so the IR, the passes and the emitters are fuzzed too.
//
// Built as a fuzzer by tests/fuzz/CMakeLists.txt (FACET_FUZZ=ON, clang) and, always, into
// facet_fuzz_smoke, which calls LLVMFuzzerTestOneInput directly on the seeds and on
// deterministic mutations of them.
#include <cstddef>
#include <cstdint>
#include <string>

#include "facet/driver.h"
#include "facet/program.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string text(reinterpret_cast<const char*>(data), size);
    std::unique_ptr<facet::Program> prog;
    try {
        prog = facet::loadProgramFromText("fuzz.facet", text);
    } catch (const facet::CompileError& e) {
        // Every diagnostic points into a file that is still alive (the exception keeps the
        // program), at a line of it, or at no file at all.
        const facet::Loc& loc = e.loc();
        if (loc.file) {
            if (loc.line == 0 || loc.col == 0 || loc.line > loc.file->line_starts.size())
                __builtin_trap();
            (void)loc.file->lineText(loc.line);
        }
        (void)e.what();
        return 0;
    }
    std::vector<facet::OutputFile> out = facet::emitUnits(facet::unitsOf(*prog, false), {});
    (void)out;
    return 0;
}
