// The arithmetic every target shares (docs/LANGUAGE.md, "Semantics every target shares"),
// evaluated in the generator for constant folding with the very helpers the emitted C++ uses
// (templates/cpp/facet_prelude.h); templates/glsl/prelude.glsl matches them.
#pragma once

#include "facet/ir.h"

namespace facet {

/// Evaluates `op` on operands x, y (and z, a Select's third) in precision `p`; bool operands
/// and results are 0 or 1. The one implementation of the ops' semantics: the constant folder
/// (F32 and F64) and the double interpreter behind the error bounds (F64) both call it.
/// Leaf ops (Const, Param, Input) have no value here (NaN).
double evalOp(Precision p, Op op, double x, double y, double z = 0);

}  // namespace facet
