// A whole program: the standard library, the user's files and their imports, checked.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "facet/ast.h"

namespace facet {

/// Built-in geometric inputs (TERMS.md conventions).
enum class Input : uint8_t {
    N,
    L,
    V,
    T,
    B,
    H,
    R,  // vectors
    NoL,
    NoV,
    NoH,
    LoH,
    VoH,
    VoR,
    LoV,
    LoT,
    VoT,
    HoT,
    HoB,  // cosines
    Count
};
const char* inputName(Input i);
/// True for the vectors, false for the cosines.
bool inputIsVector(Input i);

struct Program {
    std::vector<std::unique_ptr<SourceFile>> files;
    std::vector<std::unique_ptr<Module>> modules;  // in load order, stdlib first

    // Every declaration by name (one namespace for terms, models, materials and scenes).
    std::map<std::string, const TermDecl*> terms;
    std::map<std::string, const ModelDecl*> models;
    std::map<std::string, const MaterialDecl*> materials;
    std::map<std::string, const SceneDecl*> scenes;

    // Declaration order, for deterministic output.
    std::vector<const TermDecl*> term_order;
    std::vector<const ModelDecl*> model_order;
    std::vector<const MaterialDecl*> material_order;
    std::vector<const SceneDecl*> scene_order;

    /// True if `decl` comes from the built-in library.
    bool isStdlib(const SourceFile* file) const;
};

/// The built-in library's files: (name, text), embedded at build time from templates/terms/.
const std::vector<std::pair<std::string, std::string>>& stdlibSources();

/// Loads the standard library, then each of `paths` and what they import, then checks the
/// whole. Throws CompileError on the first error.
std::unique_ptr<Program> loadProgram(const std::vector<std::string>& paths);

/// Same, from in-memory text (tests, fuzzing): `text` is parsed as a file named `path`.
std::unique_ptr<Program> loadProgramFromText(const std::string& path, const std::string& text);

/// Type-checks and resolves every declaration of `p` (called by loadProgram).
void typeCheck(Program& p);

/// Checks every term's and model's annotations and fills their `traits` and parameters'
/// `role` (docs/LANGUAGE.md, "Traits"); called by typeCheck. Throws CompileError at the
/// offending annotation.
void checkTraits(Program& p);

}  // namespace facet
