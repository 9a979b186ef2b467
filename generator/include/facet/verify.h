// The IR verifier: the invariants every pass must keep (facet/ir.h), checked after lowering and
// after every pass of `optimize` (it is linear in the nodes, so it is always on), and by the
// tests on every standard function after every pass.
#pragma once

#include <stdexcept>
#include <string>

#include "facet/ir.h"

namespace facet {

/// What is wrong with `fn`, or "" when nothing is:
/// - SSA order: every operand precedes its user; no dangling operand; an op has exactly the
///   operands of its arity (kNone beyond);
/// - types: arithmetic reads floats; comparisons read floats and give a bool; and/or/not read and
///   give bools; a select reads a bool and two values of one type; is_bool matches the op;
/// - leaves: a Param lane exists in the function's parameters; an Input is one of the 12
///   geometry floats; a Const of a bool node is 0 or 1;
/// - results: 1 (float) or 3 (rgb) float outputs, and the guard, if any, is a bool node.
std::string verifyFunction(const Function& fn);

/// Thrown when a pass breaks an invariant (an internal error, never the user's).
class IrError : public std::logic_error {
  public:
    using std::logic_error::logic_error;
};

/// Throws IrError naming `after` (the pass) and the function when verifyFunction finds a problem.
void verifyOrThrow(const Function& fn, const std::string& after);

}  // namespace facet
