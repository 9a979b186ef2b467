// Passes over the IR. Each pass is a small rewrite that rebuilds the function through a
// Builder; `optimize` runs them in the order below.
#pragma once

#include <string>
#include <vector>

#include "facet/ir.h"

namespace facet {

/// Replaces each Param node by a constant: `values[param * 3 + lane]`. The function keeps no
/// parameters afterwards (a material's values baked in).
Function specializeParams(const Function& fn, const std::vector<double>& values);
/// Evaluates operations whose operands are constants, in the function's precision, and applies
/// the exact identities x*1, x/1, x-0, -(-x) and select on a constant.
Function foldConstants(const Function& fn);
/// pow(x, k) with a constant integer k, |k| <= 64, becomes multiplications (binary powering;
/// exact for small k, faster, defined for negative x; k < 0 becomes 1 / x^|k|).
Function lowerIntegerPowers(const Function& fn);
/// Merges identical nodes.
Function eliminateCommonSubexpressions(const Function& fn);
/// Drops nodes that neither an output nor the guard reaches. Since the derived inputs (H, the
/// cosines) are ordinary nodes, this is also what prunes the geometric inputs a model does not
/// use.
Function eliminateDeadCode(const Function& fn);

/// The standard pipeline: fold, lower integer powers, fold again (powers of constants), CSE,
/// dead-code elimination.
Function optimize(const Function& fn);

/// Names of the passes `optimize` runs, in order (for reports and --help).
std::vector<std::string> passNames();

}  // namespace facet
