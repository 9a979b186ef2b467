#include "facet/semantics.h"

#include <cmath>
#include <limits>

#include "facet_prelude.h"

namespace facet {

namespace {

template <typename T>
double eval(Op op, T x, T y, T z) {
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
            return std::sqrt(x);
        case Op::Exp:
            return std::exp(x);
        case Op::Exp2:
            return std::exp2(x);
        case Op::Log:
            return std::log(x);
        case Op::Log2:
            return std::log2(x);
        case Op::Pow:
            return lib::pow(x, y);
        case Op::Abs:
            return std::fabs(x);
        case Op::Min:
            return lib::min(x, y);
        case Op::Max:
            return lib::max(x, y);
        case Op::Lt:
            return x < y;
        case Op::Le:
            return x <= y;
        case Op::Gt:
            return x > y;
        case Op::Ge:
            return x >= y;
        case Op::Eq:
            return x == y;
        case Op::Ne:
            return x != y;
        case Op::And:
            return (x != 0) && (y != 0);
        case Op::Or:
            return (x != 0) || (y != 0);
        case Op::Not:
            return x == 0;
        case Op::Select:
            return x != 0 ? y : z;
        default:
            return std::numeric_limits<double>::quiet_NaN();
    }
}

}  // namespace

double evalOp(Precision p, Op op, double x, double y, double z) {
    if (p == Precision::F32) {
        if (op == Op::Erf) return lib::erf(static_cast<float>(x));
        return eval<float>(op, static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
    if (op == Op::Erf) return lib::erf(x);
    return eval<double>(op, x, y, z);
}

}  // namespace facet
