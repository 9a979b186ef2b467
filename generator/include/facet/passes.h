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

/// The accuracy rewrites (generator/src/rewrite_accuracy.cpp; docs/ACCURACY.md), each on by
/// default and each can be turned off.
struct AccuracyRewrites {
    /// 1 − dot(a, b)² → |a × b|² for unit a, b (GGX and Beckmann D near the mirror direction).
    bool lagrange = true;
    /// (s − 1)·c² + 1 → s·c² + |a × b|² for a unit cosine c (GGX's denominator as engines
    /// write it); needs lagrange.
    bool split_square = true;
    /// sqrt(1 + x) − 1 → x / (sqrt(1 + x) + 1) (Smith Λ at small α or normal incidence).
    bool sqrt1pm1 = true;
    /// L·H, V·H → |L + V| / 2 for unit L, V (near L = −V, where V·H cancels and can flip sign).
    bool half_angle = true;
    /// pow(a·b, n) → exp((n/2) · log(1 − |a × b|²)) by its series near a·b = 1, for unit a, b
    /// (cosine-power lobes at high exponents near their peak). Transcendental either way.
    bool pow_cosine = true;
    /// pow(1 − d, n) → exp(n · log(1 − d)) by its series for small d (a base written as one
    /// minus a small, accurate quantity: the Heidrich-Seidel lobe).
    bool pow_one_minus = true;
    /// 1 − exp(y), exp(y) − 1 → ∓expm1(y) by its series for small |y| (where they cancel).
    bool expm1 = true;
};
/// The rules `optimize` applies. The standard library's CPU code is generated at build time
/// with the defaults: change them only in a process that evaluates its own lowerings (tests,
/// the lab's before/after), never between generating a model's GLSL and its C++.
AccuracyRewrites& defaultAccuracyRewrites();
/// Rewrites expressions that lose more accuracy in float than their inputs force into equal
/// ones that do not (each rule's identity and domain at its code). Nodes of a term declared
/// `@unrewritten(T)` or `@unguarded(T)` (and the whole of such a term's own function) are left
/// as written.
Function rewriteForAccuracy(const Function& fn, const AccuracyRewrites& rules);
Function rewriteForAccuracy(const Function& fn);  // with defaultAccuracyRewrites()

/// The standard pipeline: the accuracy rewrites that must see constants unfolded, fold, lower
/// integer powers, fold again (powers of constants), the accuracy rewrites, CSE, dead-code
/// elimination.
Function optimize(const Function& fn);

/// Names of the passes `optimize` runs, in order (for reports and --help).
std::vector<std::string> passNames();

}  // namespace facet
