// The syntax tree of the description language (docs/LANGUAGE.md), annotated by the checker.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "facet/source.h"

namespace facet {

enum class Type : uint8_t { Float, Rgb, Bool, Error };
const char* typeName(Type t);

enum class TermKind : uint8_t { D, G, F, Diffuse, Specular };
const char* termKindName(TermKind k);

struct TermDecl;

/// What a name or call resolved to (filled by the checker).
enum class Ref : uint8_t { None, Let, Param, Input, Constant, Builtin, Term, Microfacet };

struct Expr {
    enum class Kind : uint8_t { Number, Bool, Name, Unary, Binary, Ternary, Call, Tuple, Member };
    Kind kind;
    Loc loc;
    double number = 0;     // Number
    bool boolean = false;  // Bool
    std::string name;      // Name, Call (callee), Member (channel), Unary/Binary (operator)
    std::vector<std::unique_ptr<Expr>> args;

    // Filled by the checker.
    Type type = Type::Error;
    Ref ref = Ref::None;
    const TermDecl* term = nullptr;  // Ref::Term
    int slot = -1;                   // Let/Param index, Input id, channel index

    Expr(Kind k, Loc l) : kind(k), loc(l) {}
};
using ExprPtr = std::unique_ptr<Expr>;

struct Let {
    std::string name;
    Loc loc;
    ExprPtr value;
};

struct TermParam {
    std::string name;
    Type type;
    Loc loc;
    bool has_range = false;  // the domain the term is defined on (sampling, the lab)
    double lo = 0, hi = 0;
};

struct TermDecl {
    TermKind kind;
    std::string name;
    Loc loc;
    std::string doc;
    std::vector<TermParam> params;
    std::vector<Let> lets;
    ExprPtr ret;
    ExprPtr vis;              // G terms only: the visibility form G / (4 NoL NoV)
    Type type = Type::Error;  // of `ret`, filled by the checker
};

struct ModelParam {
    std::string name;
    Type type;
    Loc loc;
    std::string doc;
    bool has_range = false;
    double lo = 0, hi = 0;
    Loc range_loc;
    ExprPtr default_value;
    double value[3] = {0, 0, 0};  // the default, evaluated by the checker (bool: 0 or 1)
};

struct ModelDecl {
    std::string name;
    Loc loc;
    std::string doc;
    std::vector<ModelParam> params;
    std::vector<Let> lets;
    ExprPtr brdf;
    Loc brdf_loc;
};

struct MaterialArg {
    std::string name;
    Loc loc;
    ExprPtr value;
    double evaluated[3] = {0, 0, 0};  // filled by the checker
    int param = -1;                   // index into the model's params
};

struct MaterialDecl {
    std::string name;
    Loc loc;
    std::string doc;
    std::string model;
    Loc model_loc;
    std::vector<MaterialArg> args;
    const ModelDecl* resolved = nullptr;
};

struct SceneDecl {
    std::string name;
    Loc loc;
    std::string doc;
    std::vector<std::pair<std::string, Loc>> materials;
    bool has_tolerance = false;
    double tolerance = 0;
    Loc tolerance_loc;
};

struct ImportDecl {
    std::string path;
    Loc loc;
};

/// One parsed file.
struct Module {
    const SourceFile* file = nullptr;
    bool is_stdlib = false;
    std::vector<ImportDecl> imports;
    std::vector<std::unique_ptr<TermDecl>> terms;
    std::vector<std::unique_ptr<ModelDecl>> models;
    std::vector<std::unique_ptr<MaterialDecl>> materials;
    std::vector<std::unique_ptr<SceneDecl>> scenes;
};

}  // namespace facet
