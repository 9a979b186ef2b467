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

/// Which targets to emit (names of facet/target.h's registry); empty: every registered one.
struct EmitOptions {
    std::vector<std::string> targets;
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
/// visibility forms), models, materials, in declaration order. (UnitFunctions in
/// facet/target.h keeps the result for several users.)
std::vector<Function> functionsOf(const Unit& u, Precision prec);

/// Everything `facet emit` writes for these units, in memory (nothing is written on error).
/// Throws std::invalid_argument for a target name that is not registered.
/// A target may add a line to `summary` (the SPIR-V instruction counts).
std::vector<OutputFile> emitUnits(const std::vector<Unit>& units, const EmitOptions& opts,
                                  std::string* summary = nullptr);

/// Which declarations `facet list` shows: the built-in library's (no FILE), the user's files'
/// and their imports' (FILE given), or both (`--all`).
enum class ListScope : uint8_t { Library, User, All };
/// True if a declaration of `file` is listed under `scope`.
bool inListScope(const Program& p, const SourceFile* file, ListScope scope);

/// The text `facet list` prints.
std::string listProgram(const Program& p, ListScope scope);
/// `facet list --json`: every term, model (parameters: type, range, default, role, doc),
/// material and scene in scope, with traits, docs and source positions.
std::string listProgramJson(const Program& p, ListScope scope);
/// `facet list --markdown`: the standard library's term reference (docs/terms.md).
std::string termReferenceMarkdown(const Program& p);

}  // namespace facet
