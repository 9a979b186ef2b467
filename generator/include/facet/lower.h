// Lowering: the checked syntax tree of a model, material or term becomes an IR Function.
#pragma once

#include "facet/ir.h"
#include "facet/program.h"

namespace facet {

/// A variant of a model (docs/SCENES.md): term calls replaced by other terms, top-level lobes
/// dropped. Calls are the checked syntax tree's own Expr nodes.
struct TermSwap {
    const Expr* call = nullptr;      // a term call of the model (Ref::Term)
    const TermDecl* with = nullptr;  // the term evaluated instead
    /// Parameters of `with` below `mapped` take the call's arguments in order (a reflectance
    /// from an index of refraction, f0 = ((ior - 1) / (ior + 1))^2, and back, ior = (1 +
    /// sqrt(f0)) / (1 - sqrt(f0))); the rest take `settings`, in order.
    size_t mapped = 0;
    std::vector<double> settings;
};
struct ModelVariant {
    std::vector<TermSwap> swaps;
    std::vector<const Expr*> dropped;  // operands of the brdf's top-level `+` left out
};
/// The operands of a model's top-level `+` chain (the brdf itself when it is no sum), in order.
std::vector<const Expr*> topLevelLobes(const ModelDecl& model);
/// lowerModel / lowerMaterial of a variant (null: the model as written).
Function lowerModelVariant(const ModelDecl& model, Precision p, const ModelVariant* variant);
Function lowerMaterialVariant(const MaterialDecl& material, Precision p,
                              const ModelVariant* variant);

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
/// A model's `@gltf` field (traits.gltf[field]) as a function of the model's parameters.
Function lowerGltfField(const ModelDecl& model, size_t field, Precision p);

}  // namespace facet
