// The arithmetic every target shares (docs/LANGUAGE.md, "Semantics every target shares"),
// evaluated in the generator for constant folding with the very helpers the emitted C++ uses
// (templates/cpp/facet_prelude.h); templates/glsl/prelude.glsl matches them.
#pragma once

#include "facet/ir.h"

namespace facet {

/// Evaluates `op` on constants in precision `p` (bool results are 0 or 1).
double evalOp(Precision p, Op op, double x, double y);

}  // namespace facet
