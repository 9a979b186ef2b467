// A test-only interpreter of the IR (generator/include/facet/ir.h), written from the op list's
// comments, not from the generator's evaluator: each node is computed in T (float or double),
// one rounding per operation, as the emitted code does. It lets a test state what a function
// must compute, before and after a pass, without an emitter or a compiler in between.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "facet/ir.h"
#include "facet_prelude.h"  // facet::lib::erf: the f32 erf is an approximation, not std::erf

namespace facet::test {

/// The 12 geometry floats in the order of Op::Input's index: N, L, V, T, x y z each.
struct IrInputs {
    double v[kGeomFloats] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 1, 0, 0};
};

/// Evaluates every node of `fn` in T. `params[i]` is the value of Param index i (param * 3 +
/// lane); bools are 0 or 1. Returns the node values.
template <typename T>
std::vector<T> evalNodes(const Function& fn, const std::vector<double>& params,
                         const IrInputs& in = {}) {
    std::vector<T> v(fn.nodes.size(), T(0));
    const T nan = std::numeric_limits<T>::quiet_NaN();
    for (size_t i = 0; i < fn.nodes.size(); ++i) {
        const Node& n = fn.nodes[i];
        const T x = n.a != kNone ? v[n.a] : T(0);
        const T y = n.b != kNone ? v[n.b] : T(0);
        const T z = n.c != kNone ? v[n.c] : T(0);
        T r = nan;
        switch (n.op) {
            case Op::Const:
                r = static_cast<T>(n.value);
                break;
            case Op::Param:
                r = static_cast<T>(params.at(n.index));
                break;
            case Op::Input:
                r = static_cast<T>(in.v[n.index]);
                break;
            case Op::Add:
                r = x + y;
                break;
            case Op::Sub:
                r = x - y;
                break;
            case Op::Mul:
                r = x * y;
                break;
            case Op::Div:
                r = x / y;
                break;
            case Op::Neg:
                r = -x;
                break;
            case Op::Sqrt:
                r = std::sqrt(x);
                break;
            case Op::Exp:
                r = std::exp(x);
                break;
            case Op::Exp2:
                r = std::exp2(x);
                break;
            case Op::Log:
                r = std::log(x);
                break;
            case Op::Log2:
                r = std::log2(x);
                break;
            case Op::Pow:  // LANGUAGE.md: pow(0, 0) = 1, pow(0, y > 0) = 0, NaN for x < 0
                if (y != y || x < 0)
                    r = nan;
                else if (x == 0)
                    r = y == 0 ? T(1) : (y > 0 ? T(0) : std::numeric_limits<T>::infinity());
                else
                    r = std::pow(x, y);
                break;
            case Op::Erf:
                r = facet::lib::erf(x);
                break;
            case Op::Abs:
                r = std::fabs(x);
                break;
            case Op::Min:
                r = (x < y || y != y) ? x : y;
                break;  // minNum
            case Op::Max:
                r = (x > y || y != y) ? x : y;
                break;  // maxNum
            case Op::Lt:
                r = x < y;
                break;
            case Op::Le:
                r = x <= y;
                break;
            case Op::Gt:
                r = x > y;
                break;
            case Op::Ge:
                r = x >= y;
                break;
            case Op::Eq:
                r = x == y;
                break;
            case Op::Ne:
                r = x != y;
                break;
            case Op::And:
                r = (x != 0) && (y != 0);
                break;
            case Op::Or:
                r = (x != 0) || (y != 0);
                break;
            case Op::Not:
                r = x == 0;
                break;
            case Op::Select:
                r = x != 0 ? y : z;
                break;
        }
        v[i] = r;
    }
    return v;
}

/// The function's result: its outputs, or zeros where the guard is false (the horizon rule).
template <typename T>
std::vector<T> evalFunction(const Function& fn, const std::vector<double>& params,
                            const IrInputs& in = {}) {
    const std::vector<T> v = evalNodes<T>(fn, params, in);
    std::vector<T> out;
    const bool pass = fn.guard == kNone || v[fn.guard] != 0;
    for (uint32_t o : fn.outputs) out.push_back(pass ? v[o] : T(0));
    return out;
}

/// The parameter values a function takes by default, as evalFunction wants them.
inline std::vector<double> defaultParams(const Function& fn) {
    std::vector<double> p;
    for (const IrParam& ip : fn.params)
        for (int lane = 0; lane < 3; ++lane) p.push_back(ip.default_value[lane]);
    return p;
}

}  // namespace facet::test
