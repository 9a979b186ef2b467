// Lowering: the checked syntax tree of a model, material or term becomes an IR Function.
#pragma once

#include "facet/ir.h"
#include "facet/program.h"

namespace facet {

/// The model's BRDF as a function of geometry and parameters, with the horizon rule as guard.
Function lowerModel(const ModelDecl& model, Precision p);
/// A material: its model with the material's values (and the other defaults) baked in as
/// constants; the function has no parameters.
Function lowerMaterial(const MaterialDecl& material, Precision p);
/// A term's raw value (no horizon rule); `vis` selects a G term's visibility form.
Function lowerTerm(const TermDecl& term, Precision p, bool vis);
/// A term's `@albedo(EXPR)` (Traits::albedo) as a function of its parameters (the outputs read
/// no geometry); the term must have one.
Function lowerAlbedo(const TermDecl& term, Precision p);

}  // namespace facet
