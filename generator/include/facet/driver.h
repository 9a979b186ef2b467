// The generator as a library: what `facet emit` and `facet list` do, without the command line.
#pragma once

#include <string>
#include <vector>

#include "facet/ir.h"
#include "facet/program.h"

namespace facet {

/// One generated file: a path relative to the output folder and its text.
struct OutputFile {
    std::string path;
    std::string contents;
};

struct EmitOptions {
    bool glsl = true;        // glsl/<unit>.glsl, glsl/<name>.comp, glsl/<name>.frag
    bool cpp = true;         // cpp/<unit>.h (and cpp/<unit>_abi.cpp with cpp_double)
    bool cpp_double = true;  // cpp-double/<unit>_double.h
};

/// A unit of output: the declarations of one source file (or the whole standard library).
struct Unit {
    std::string name;  // file stem ("facet_stdlib" for the library)
    std::vector<const TermDecl*> terms;
    std::vector<const ModelDecl*> models;
    std::vector<const MaterialDecl*> materials;
};

/// The units to emit: the user's files, or the standard library when none was given.
std::vector<Unit> unitsOf(const Program& p, bool stdlib);

/// Lowers and optimizes every function of a unit in precision `prec`: terms (and G terms'
/// visibility forms), models, materials, in declaration order.
std::vector<Function> functionsOf(const Unit& u, Precision prec);

/// Everything `facet emit` writes for these units, in memory (nothing is written on error).
std::vector<OutputFile> emitUnits(const std::vector<Unit>& units, const EmitOptions& opts);

/// The text `facet list` prints.
std::string listProgram(const Program& p, bool stdlib_only);

}  // namespace facet
