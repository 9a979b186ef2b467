// facet-emit-stdlib OUT_DIR: writes the standard library for every generator target at build
// time (GLSL, C++ float, C++ double, the ABI table). The runtime's CPU runner links the C++ in.
// It is the generator alone, so the build needs nothing above generator/ to produce it.
// A file whose content is unchanged is not rewritten: the build rule has restat (CMake's Ninja
// generator sets it for custom commands), so a generator change that leaves the library's text
// as it was does not recompile the library (its compiled bounds alone take minutes).
#include <iostream>

#include "facet/driver.h"
#include "facet/files.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: facet-emit-stdlib OUT_DIR\n";
        return 2;
    }
    try {
        auto prog = facet::loadProgram({});
        for (const auto& f : facet::emitUnits(facet::unitsOf(*prog, true), facet::EmitOptions{})) {
            std::string err;
            if (!facet::writeFileIfChanged(std::string(argv[1]) + "/" + f.path, f.contents, &err)) {
                std::cerr << "facet-emit-stdlib: error: " << err << "\n";
                return 1;
            }
        }
    } catch (const std::exception& e) {
        std::cerr << "facet-emit-stdlib: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
