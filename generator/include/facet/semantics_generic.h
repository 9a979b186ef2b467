// The ops' meanings (docs/LANGUAGE.md, "Semantics every target shares") as one template over the
// number type: float and double (facet/semantics.h's evalOp, the constant folder and the double
// interpreter behind the error bounds) and the exact reference's multiple-precision type
// (runtime judge/exact.cpp) are instantiations of this one switch, so the op semantics are
// written once and cannot drift between them.
//
// A number type T needs + - * / and unary -, the comparisons, construction from a double, a
// std::numeric_limits<T> with quiet_NaN() and infinity(), and sqrt, exp, exp2, log, log2, fabs,
// pow and erf found by argument-dependent lookup (float and double: std::'s; erf: facet::lib's,
// the shared polynomial in float). Includes facet_prelude.h (templates/cpp): only the generator's
// and the judge's own sources include this header.
#pragma once

#include <cmath>
#include <limits>

#include "facet/ir.h"
#include "facet_prelude.h"

namespace facet {

/// `op` on operands x, y (and z, a Select's third) in T; bool operands and results are 0 or 1.
/// Leaf ops (Const, Param, Input) have no value here (NaN).
template <typename T>
T evalOpAs(Op op, const T& x, const T& y, const T& z) {
    using lib::erf;
    using std::exp;
    using std::exp2;
    using std::fabs;
    using std::log;
    using std::log2;
    using std::sqrt;
    switch (op) {
        case Op::Add:
            return x + y;
        case Op::Sub:
            return x - y;
        case Op::Mul:
            return x * y;
        case Op::Div:
            return x / y;
        case Op::Neg:
            return -x;
        case Op::Sqrt:
            return sqrt(x);
        case Op::Exp:
            return exp(x);
        case Op::Exp2:
            return exp2(x);
        case Op::Log:
            return log(x);
        case Op::Log2:
            return log2(x);
        case Op::Pow:
            return lib::pow(x, y);
        case Op::Erf:
            return erf(x);
        case Op::Abs:
            return fabs(x);
        case Op::Min:
            return lib::min(x, y);
        case Op::Max:
            return lib::max(x, y);
        case Op::Lt:
            return T(x < y);
        case Op::Le:
            return T(x <= y);
        case Op::Gt:
            return T(x > y);
        case Op::Ge:
            return T(x >= y);
        case Op::Eq:
            return T(x == y);
        case Op::Ne:
            return T(x != y);
        case Op::And:
            return T((x != T(0)) && (y != T(0)));
        case Op::Or:
            return T((x != T(0)) || (y != T(0)));
        case Op::Not:
            return T(x == T(0));
        case Op::Select:
            return x != T(0) ? y : z;
        default:
            return std::numeric_limits<T>::quiet_NaN();
    }
}

}  // namespace facet
