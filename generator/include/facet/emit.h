// Emitters: GLSL 450 and C++17 (GLM; float scalar and batched, double reference), all from the
// one IR. Output is deterministic: the same functions give byte-identical text.
#pragma once

#include <string>
#include <vector>

#include "facet/ir.h"

namespace facet {

/// A GLSL function library: the prelude and one function per IR function, for inclusion in a
/// shader after its `#version` line. Models: `vec3 facet_<name>(FacetGeometry g, params...)`;
/// terms: `facet_term_<name>`; materials: `facet_material_<name>`.
std::string emitGlslLibrary(const std::string& unit, const std::vector<Function>& fns);
/// A complete compute shader evaluating `model` over a buffer of sample records.
std::string emitGlslCompute(const Function& model);
/// A compute shader that sweeps `model` over samples it generates itself (the sweep stream,
/// facet/sweep.h) and reduces the results per workgroup (templates/glsl/sweep.glsl); with
/// `records`, one that writes the generated records instead.
std::string emitGlslSweep(const Function& model, bool records = false);
/// A complete fragment shader shading a lit sphere with `model`.
std::string emitGlslFragment(const Function& model);
/// The name of a function in GLSL (facet_<name>, facet_term_<name>, facet_material_<name>).
std::string glslFunctionName(const Function& fn);

/// A C++17 header: in namespace facet::f32 (F32 functions) or facet::f64 (F64): a scalar
/// function per IR function and, for models and materials, a batched structure-of-arrays form.
std::string emitCppHeader(const std::string& unit, const std::vector<Function>& fns);
/// The name of a function in C++ (model_<name>, term_<name>, material_<name>).
std::string cppFunctionName(const Function& fn);

/// A floating-point literal that reads back as exactly `v` in precision `p`; a float literal
/// carries `f32_suffix` ("f" in C++, "" in GLSL); negative values are parenthesized.
std::string floatLiteral(double v, Precision p, const char* f32_suffix);

/// The common first lines of every generated file.
std::string generatedBanner(const std::string& comment, const std::string& unit);

}  // namespace facet

namespace facet {

/// A C++ source defining the unit's ABI table (templates/cpp/facet_abi.h) over the batched
/// forms of its models and materials: `extern "C" const FacetAbiEntry* facet_abi_<unit>(size_t*)`.
/// It includes `<unit>.h` and `<unit>_double.h`.
std::string emitCppAbi(const std::string& unit, const std::vector<Function>& f32);

/// A C++ source of the running error analysis of every model and material of `f64` (their
/// F64 lowerings), templates/cpp/facet_bounds.h's rules: one batched function per model and
/// `extern "C" const FacetBoundsEntry* facet_bounds_<unit>(size_t*)` (see boundsSymbol).
std::string emitCppBounds(const std::string& unit, const std::vector<Function>& f64);
/// The symbol of a unit's compiled bounds table: facet_bounds_<unit>, non-alphanumerics as _.
std::string boundsSymbol(const std::string& unit);

/// The `kind` an ABI entry records for a function: "model", "material" or "term".
const char* abiKind(const Function& fn);

/// The symbol of a unit's ABI table.
std::string abiSymbol(const std::string& unit);

}  // namespace facet
