// Shared machinery of the emitters: naming temporaries and printing one function's body.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "facet/emit.h"
#include "facet/ir.h"

namespace facet {

/// How a language spells the operations of the IR: each target's emitter defines one
/// (glslSpelling() in emit_glsl.cpp, cppSpelling() in emit_cpp.cpp).
struct Spelling {
    /// The function called for each function-like op (Sqrt ... Max); operators (+ - * / < ...
    /// && || ! ?:) are spelled alike in every target.
    const char* call[static_cast<int>(Op::Select) + 1] = {};
    const char* f32_suffix = "";  // after a float literal ("f" in C++)
    /// The declaration of a temporary: "precise float " (GLSL: no fusing), "const float ".
    std::function<std::string(bool is_bool, const std::string& float_type)> declare;
};

const Spelling& glslSpelling();
const Spelling& cppSpelling();
const std::vector<std::string>& glslReservedWords();
const std::vector<std::string>& cppReservedWords();

/// How one function's body is printed: the language, its precision and how it reaches its
/// inputs and parameters.
struct Syntax {
    const Spelling* spelling = nullptr;
    Precision precision = Precision::F32;
    std::string float_type;  // "float" / "double"
    // Spells a reference to an input (vector*3 + lane) or a parameter lane.
    std::function<std::string(uint32_t index)> input;
    std::function<std::string(uint32_t param, uint32_t lane)> param;
    std::string indent = "    ";
};

/// Makes an identifier safe and unique in a function (every registered target's reserved
/// words, names the scaffolding uses).
class Namer {
  public:
    explicit Namer(const std::vector<std::string>& taken);
    std::string unique(const std::string& wanted);
    static std::string sanitize(const std::string& s);

  private:
    std::vector<std::string> used_;
};

/// Prints a function's body as a list of statements and gives the expression text of any node.
class BodyPrinter {
  public:
    BodyPrinter(const Function& fn, const Syntax& syn, const std::vector<std::string>& taken);
    /// Statements computing every temporary the set `roots` needs that is not yet printed.
    std::string statements(const std::vector<uint32_t>& roots);
    /// The expression text of node `i` (a temporary's name, or the inlined expression).
    std::string ref(uint32_t i);

  private:
    std::string inlineExpr(uint32_t i);
    const Function& fn_;
    const Syntax& syn_;
    Namer namer_;
    std::vector<uint32_t> uses_;
    std::vector<std::string> names_;  // of printed temporaries
    std::vector<bool> temp_;          // node becomes a named temporary
    std::vector<bool> done_;
    std::string last_origin_;
};

/// `value` with each `{{KEY}}` replaced.
std::string fillTemplate(std::string text,
                         const std::vector<std::pair<std::string, std::string>>& subst);

/// The embedded text of a file under templates/ (e.g. "glsl/compute.glsl").
const std::string& templateText(const std::string& name);

/// Indents each non-empty line of `text` by `indent`.
std::string indentLines(const std::string& text, const std::string& indent);

/// Formats a doc comment (`///` lines) at `indent`.
std::string docComment(const std::string& doc, const std::string& indent);

/// A parameter's doc comment as the parameter structs of every target print it: its own
/// `///` text, then its range and role ("Range [0, 1]; @role(albedo).").
std::string paramDocComment(const IrParam& p, const std::string& indent);

}  // namespace facet
