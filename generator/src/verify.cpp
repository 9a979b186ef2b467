#include "facet/verify.h"

#include <cmath>

namespace facet {

namespace {

bool isFloatOperandOp(Op op) {
    switch (op) {
        case Op::And:
        case Op::Or:
        case Op::Not:
        case Op::Select:
            return false;
        default:
            return opArity(op) > 0;
    }
}

}  // namespace

std::string verifyFunction(const Function& fn) {
    const size_t n = fn.nodes.size();
    const size_t param_lanes = fn.params.size() * 3;  // Param index = param * 3 + lane
    auto at = [&](size_t i, const std::string& what) {
        return "node " + std::to_string(i) + " (" + opName(fn.nodes[i].op) + "): " + what;
    };
    for (size_t i = 0; i < n; ++i) {
        const Node& nd = fn.nodes[i];
        const int arity = opArity(nd.op);
        const uint32_t ops[3] = {nd.a, nd.b, nd.c};
        for (int k = 0; k < 3; ++k) {
            if (k < arity && ops[k] == kNone)
                return at(i, "operand " + std::to_string(k) + " missing");
            if (k >= arity && ops[k] != kNone)
                return at(i, "operand " + std::to_string(k) + " beyond its arity");
            if (k < arity && ops[k] >= i)
                return at(i, "operand " + std::to_string(k) + " = " + std::to_string(ops[k]) +
                                 " does not precede it");
        }
        auto boolAt = [&](int k) { return fn.nodes[ops[k]].is_bool; };
        if (opIsBool(nd.op) != nd.is_bool && nd.op != Op::Select && nd.op != Op::Const &&
            nd.op != Op::Param)
            return at(i, nd.is_bool ? "marked bool but gives a float" : "gives a bool, not marked");
        if (isFloatOperandOp(nd.op))
            for (int k = 0; k < arity; ++k)
                if (boolAt(k))
                    return at(i, "reads a bool as a float (operand " + std::to_string(k) + ")");
        switch (nd.op) {
            case Op::And:
            case Op::Or:
            case Op::Not:
                for (int k = 0; k < arity; ++k)
                    if (!boolAt(k)) return at(i, "reads a float as a bool");
                break;
            case Op::Select:
                if (!boolAt(0)) return at(i, "condition is not a bool");
                if (boolAt(1) != boolAt(2)) return at(i, "branches of different types");
                if (nd.is_bool != boolAt(1)) return at(i, "type differs from its branches");
                break;
            case Op::Const:
                if (nd.is_bool && nd.value != 0 && nd.value != 1)
                    return at(i, "a bool other than 0/1");
                break;
            case Op::Param:
                if (nd.index >= param_lanes) return at(i, "parameter lane out of range");
                if (fn.params[nd.index / 3].lanes() <= nd.index % 3)
                    return at(i, "lane beyond its parameter's lanes");
                if (nd.is_bool != (fn.params[nd.index / 3].type == Type::Bool))
                    return at(i, "bool-ness differs from its parameter's type");
                break;
            case Op::Input:
                if (nd.index >= kGeomFloats) return at(i, "input beyond the 12 geometry floats");
                break;
            default:
                break;
        }
    }
    if (fn.outputs.size() != 1 && fn.outputs.size() != 3)
        return std::to_string(fn.outputs.size()) + " outputs (1 or 3 expected)";
    for (uint32_t o : fn.outputs) {
        if (o >= n) return "output " + std::to_string(o) + " dangles";
        if (fn.nodes[o].is_bool) return "output " + std::to_string(o) + " is a bool";
    }
    if (fn.guard != kNone && (fn.guard >= n || !fn.nodes[fn.guard].is_bool))
        return "the guard is not a bool node";
    return "";
}

void verifyOrThrow(const Function& fn, const std::string& after) {
    std::string problem = verifyFunction(fn);
    if (!problem.empty())
        throw IrError("IR verifier, after " + after + ", in " + fn.name + ": " + problem);
}

}  // namespace facet
