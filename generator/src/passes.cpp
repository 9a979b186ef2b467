#include "facet/passes.h"

#include <cmath>
#include <functional>

#include "facet/verify.h"

namespace facet {

namespace {

/// Rebuilds `fn` node by node. `map` gives the new index of each old operand; `visit` may emit
/// any replacement through the builder and returns the new node for the old one.
using Visit = std::function<uint32_t(Builder&, const Node&, const std::vector<uint32_t>& map)>;

Function rebuild(const Function& fn, bool cse, bool fold, const Visit& visit) {
    Function out = fn;
    out.nodes.clear();
    out.outputs.clear();
    Builder b(out, cse, fold);
    std::vector<uint32_t> map(fn.nodes.size(), kNone);
    for (size_t i = 0; i < fn.nodes.size(); ++i) {
        const Node& n = fn.nodes[i];
        b.origin = n.origin;
        b.name = n.name;
        map[i] = visit(b, n, map);
        b.name.clear();
    }
    for (uint32_t o : fn.outputs) out.outputs.push_back(map[o]);
    out.guard = fn.guard == kNone ? kNone : map[fn.guard];
    return out;
}

uint32_t copyNode(Builder& b, const Node& n, const std::vector<uint32_t>& map) {
    Node c = n;
    if (c.a != kNone) c.a = map[c.a];
    if (c.b != kNone) c.b = map[c.b];
    if (c.c != kNone) c.c = map[c.c];
    c.name.clear();
    return b.add(c);
}

}  // namespace

Function specializeParams(const Function& fn, const std::vector<double>& values) {
    Function out =
        rebuild(fn, false, false, [&](Builder& b, const Node& n, const std::vector<uint32_t>& map) {
            if (n.op == Op::Param) {
                Node c;
                c.op = Op::Const;
                c.value = values.at(n.index);
                c.is_bool = n.is_bool;
                return b.add(c);
            }
            return copyNode(b, n, map);
        });
    out.params.clear();  // the values are baked in: the signature has no parameters left
    return out;
}

Function foldConstants(const Function& fn) {
    return rebuild(fn, false, true, copyNode);
}

Function lowerIntegerPowers(const Function& fn) {
    return rebuild(
        fn, false, false, [&](Builder& b, const Node& n, const std::vector<uint32_t>& map) {
            if (n.op != Op::Pow) return copyNode(b, n, map);
            const Node& e = fn.nodes[n.b];
            if (e.op != Op::Const || e.value != std::floor(e.value) || std::fabs(e.value) > 64)
                return copyNode(b, n, map);
            long k = static_cast<long>(std::fabs(e.value));
            std::string name = b.name;
            b.name.clear();
            uint32_t x = map[n.a];
            if (k == 0) {
                b.name = name;
                return b.constant(1.0);
            }
            // Binary powering: square the base, multiply in the set bits, low bit first.
            uint32_t result = kNone, base = x;
            while (k > 0) {
                if (k & 1) result = result == kNone ? base : b.op(Op::Mul, result, base);
                k >>= 1;
                if (k > 0) base = b.op(Op::Mul, base, base);
            }
            if (e.value < 0) result = b.op(Op::Div, b.constant(1.0), result);
            if (!name.empty() && b.fn().nodes[result].name.empty())
                b.fn().nodes[result].name = name;
            return result;
        });
}

Function eliminateCommonSubexpressions(const Function& fn) {
    return rebuild(fn, true, false, copyNode);
}

Function eliminateDeadCode(const Function& fn) {
    std::vector<bool> live(fn.nodes.size(), false);
    for (uint32_t o : fn.outputs) live[o] = true;
    if (fn.guard != kNone) live[fn.guard] = true;
    for (size_t i = fn.nodes.size(); i-- > 0;) {
        if (!live[i]) continue;
        const Node& n = fn.nodes[i];
        for (uint32_t o : {n.a, n.b, n.c})
            if (o != kNone) live[o] = true;
    }
    Function out = fn;
    out.nodes.clear();
    std::vector<uint32_t> map(fn.nodes.size(), kNone);
    for (size_t i = 0; i < fn.nodes.size(); ++i) {
        if (!live[i]) continue;
        Node n = fn.nodes[i];
        if (n.a != kNone) n.a = map[n.a];
        if (n.b != kNone) n.b = map[n.b];
        if (n.c != kNone) n.c = map[n.c];
        map[i] = static_cast<uint32_t>(out.nodes.size());
        out.nodes.push_back(std::move(n));
    }
    for (uint32_t& o : out.outputs) o = map[o];
    if (out.guard != kNone) out.guard = map[out.guard];
    return out;
}

namespace {

/// The rules whose output no rule matches again, so that running them twice changes nothing:
/// every default rule except sqrt1pm1, whose fallback branch (x >= 2^64) is its own pattern
/// sqrt(1 + x) - 1 and would be wrapped in a second select, expm1 likewise (1 - exp(y) beyond
/// the series), and pow_cosine and pow_one_minus, likewise (their fallback is the pow), which
/// must also wait until integer powers are multiplications: a material's pow(c, 60) must not
/// become an exp. They run once, late.
Function rewriteBeforeFolding(const Function& fn) {
    AccuracyRewrites rules = defaultAccuracyRewrites();
    rules.sqrt1pm1 = rules.expm1 = false;
    rules.pow_cosine = rules.pow_one_minus = false;
    return rewriteForAccuracy(fn, rules);
}

const std::pair<const char*, Function (*)(const Function&)> kPipeline[] = {
    // First on the graph as lowered, before anything folds: a material's constants would fold
    // s - 1 (GGX's alpha^2 - 1) to one float, and that rounding is the cancellation
    // split_square removes; s * c^2 + |a x b|^2 folds only s, harmlessly.
    {"rewrite-accuracy-early", rewriteBeforeFolding},
    {"fold-constants", foldConstants},
    {"lower-integer-powers", lowerIntegerPowers},
    {"fold-constants", foldConstants},
    // Again after the folds (pow(c, 2) is c * c by then, the form the rules match) and before
    // CSE (which merges the cross products two terms of a model both compute) and DCE (which
    // drops the rewritten originals).
    {"rewrite-accuracy", rewriteForAccuracy},
    {"cse", eliminateCommonSubexpressions},
    {"dce", eliminateDeadCode},
};

}  // namespace

Function optimize(const Function& fn) {
    // Fold first so that exponents computed from constants (a material's values) are constants
    // by the time integer powers are lowered; fold again to fold powers of constants; CSE then
    // merges what term inlining duplicated (the cosines, alpha²); DCE last drops what folding
    // and merging left unused, including the geometric inputs nobody reads.
    // The verifier runs on the input and after every pass: it is linear, and a pass that breaks
    // an invariant then fails at the pass, not as a wrong value three stages later.
    verifyOrThrow(fn, "lowering");
    Function f = fn;
    for (const auto& [name, pass] : kPipeline) {
        f = pass(f);
        verifyOrThrow(f, name);
    }
    return f;
}

std::vector<std::string> passNames() {
    std::vector<std::string> names;
    for (const auto& p : kPipeline) names.push_back(p.first);
    return names;
}

}  // namespace facet
