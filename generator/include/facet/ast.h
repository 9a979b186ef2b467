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

/// What a parameter is, for the lab (docs/LANGUAGE.md, "Traits"): `@role(...)`.
enum class Role : uint8_t {
    None,
    Width,        // a lobe width in radians, the microfacet alpha
    Roughness,    // a perceptual roughness r; the width is alpha = r * r
    Exponent,     // a cosine-power exponent n; width 1 / sqrt(n), Walter's alpha sqrt(2 / (n + 2))
    Angle,        // a slope angle in radians (Oren-Nayar sigma)
    Reflectance,  // a reflectance at normal incidence (f0)
    Ior,          // a relative index of refraction (of a conductor: its real part n)
    Extinction,   // the extinction coefficient k of a complex index of refraction n + ik
    Albedo,       // a colour or albedo in [0, 1] scaling the result
};
const char* roleName(Role r);
/// The role as written in `@role(...)`: "reflectance, at = 0.142857" for a reflectance not at
/// normal incidence.
std::string roleText(Role r, double reflectance_at);

/// An annotation as written: `@name` or `@name(arg, ...)` (each arg a name, a number or a
/// string), kept for positioned errors.
struct TraitArg {
    enum class Kind : uint8_t { Name, Number, String } kind = Kind::Name;
    std::string text;
    double number = 0;
    Loc loc;
};
struct Annotation {
    std::string name;
    Loc loc;
    std::vector<TraitArg> args;
    /// `@albedo(EXPR)` and `@gltf("field", EXPR)`: the traits whose argument is an expression
    /// (over the term's or model's parameters), parsed by the expression parser and typed by
    /// the checker.
    std::shared_ptr<Expr> expr;
    /// The expression as written (whitespace runs as one space), for listings.
    std::string expr_text;
};

/// What the lab may claim about a function's energy: `@claims(...)`.
enum class ClaimTrait : uint8_t {
    None,           // nothing declared
    Normalized,     // a D: integral of D NoH dw = 1
    Conserves,      // E <= 1 (a lobe, a model; a G: with any normalized D)
    Bound,          // a G: <= the G it approximates, so conserving where that one is
    Approximation,  // approximates a conserving form (reported)
    Unclaimed,      // declared: no claim
};

/// Where a lobe is, for the quadrature: `@lobe(...)`.
enum class LobeTrait : uint8_t { Unset, Normal, Mirror, HalfVector, TangentCone };

/// The traits of a term or a model, checked (names resolved).
struct Traits {
    std::vector<std::string> pairs;  // D: its G terms, the first the D's own (exact Smith)
    std::string approximates;        // the term this one approximates
    /// Settings of the approximation's extra parameters, `@approximates(t, k = 2, k = 4)`: one
    /// comparison (and one energy case) per setting.
    std::vector<std::pair<std::string, double>> approximation_settings;
    std::string unguarded_of;  // this is the unguarded form of that term
    /// `@unrewritten(T)`: this is T exactly as written, the accuracy rewrites (passes.h,
    /// rewriteForAccuracy) off for its nodes; same parameters as T.
    std::string unrewritten_of;
    ClaimTrait claim = ClaimTrait::None;
    std::string claim_why;  // the claim's reason, in words
    LobeTrait lobe = LobeTrait::Unset;
    double lobe_width = 0;  // declared by `@lobe(centre, width = w)`; 0: from the width roles
    std::string kinks;      // a G's kink curves for the quadrature: `@kinks(v_cavity)`, ...
    /// A model's white-furnace cases, `@furnace("label", param = value, ..., "reason")`: the
    /// first carries the model's @claims, any further one no claim (its reason in words).
    struct Furnace {
        std::string label, why;
        std::vector<std::pair<std::string, double>> set;
    };
    std::vector<Furnace> furnace;
    /// A term's `@albedo(EXPR)`: its directional albedo at normal incidence, E(0), as a
    /// function of its parameters (typed; reads parameters, constants and built-ins only). The
    /// lab integrates E(0) and compares (docs/LANGUAGE.md, "Traits").
    std::shared_ptr<const Expr> albedo;
    std::string albedo_why;  // its convention, in words (the optional string after it)
    /// A model's glTF 2.0 material, `@gltf("field", EXPR, "what the mapping loses")` once per
    /// field (`facet export --format gltf`; the fields in export_gltf.cpp, docs/EXPORT.md): the
    /// field's value as a function of the model's parameters. A model without one has no glTF
    /// counterpart; a parameter no field reads is reported as unmapped.
    struct Gltf {
        std::string field, note;
        std::string text;  // the value's expression as written
        std::shared_ptr<const Expr> value;
        Loc loc;
    };
    std::vector<Gltf> gltf;
};

struct TermParam {
    std::string name;
    Type type;
    Loc loc;
    bool has_range = false;  // the domain the term is defined on (sampling, the lab)
    double lo = 0, hi = 0;
    Role role = Role::None;
    double reflectance_at = 1;  // @role(reflectance, at = c): the LoH it is taken at
    std::vector<Annotation> annotations;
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
    std::vector<Annotation> annotations;
    Traits traits;  // filled by the checker from `annotations`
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
    Role role = Role::None;
    double reflectance_at = 1;  // @role(reflectance, at = c): the LoH it is taken at
    std::vector<Annotation> annotations;
};

struct ModelDecl {
    std::string name;
    Loc loc;
    std::string doc;
    std::vector<ModelParam> params;
    std::vector<Let> lets;
    ExprPtr brdf;
    Loc brdf_loc;
    std::vector<Annotation> annotations;
    Traits traits;  // filled by the checker from `annotations`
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

/// One narrowed range of a scene's domain, `name in [lo, hi]`: a parameter of a listed model
/// (docs/SCENES.md).
struct SceneRange {
    std::string name;
    Loc loc;
    double lo = 0, hi = 0;
};

/// A scene (docs/SCENES.md): what it shows (materials, or models with their parameters free
/// over the domain), its error budget and the domain it is seen in.
struct SceneDecl {
    std::string name;
    Loc loc;
    std::string doc;
    std::vector<std::pair<std::string, Loc>> materials;  // materials or models, as written
    /// The relative budget: |variant - full| / max(|full|, floor) per rgb channel.
    bool has_tolerance = false;
    double tolerance = 0;
    Loc tolerance_loc;
    /// The budget's absolute floor (the denominator's least value).
    bool has_floor = false;
    double floor = 0;
    Loc floor_loc;
    /// The domain: the least view and light cosines (`NoV >= c`, `NoL >= c`), narrowed
    /// parameter ranges.
    double min_nov = 0, min_nol = 0;
    Loc min_nov_loc, min_nol_loc;
    std::vector<SceneRange> ranges;
    /// What it ships to: `targets = [glsl, spirv, ...]` (emit's default targets).
    std::vector<std::pair<std::string, Loc>> targets;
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
