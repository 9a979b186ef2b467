#include "facet/ir.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "facet/semantics.h"

namespace facet {

const char* opName(Op op) {
    static const char* names[] = {"const", "param", "input", "add",  "sub", "mul",  "div",
                                  "neg",   "sqrt",  "exp",   "exp2", "log", "log2", "pow",
                                  "erf",   "abs",   "min",   "max",  "lt",  "le",   "gt",
                                  "ge",    "eq",    "ne",    "and",  "or",  "not",  "select"};
    return names[static_cast<int>(op)];
}

bool opIsTranscendental(Op op) {
    switch (op) {
        case Op::Exp:
        case Op::Exp2:
        case Op::Log:
        case Op::Log2:
        case Op::Pow:
        case Op::Erf:
            return true;
        default:
            return false;
    }
}

int opArity(Op op) {
    switch (op) {
        case Op::Const:
        case Op::Param:
        case Op::Input:
            return 0;
        case Op::Neg:
        case Op::Sqrt:
        case Op::Exp:
        case Op::Exp2:
        case Op::Log:
        case Op::Log2:
        case Op::Erf:
        case Op::Abs:
        case Op::Not:
            return 1;
        case Op::Select:
            return 3;
        default:
            return 2;
    }
}

bool opIsBool(Op op) {
    switch (op) {
        case Op::Lt:
        case Op::Le:
        case Op::Gt:
        case Op::Ge:
        case Op::Eq:
        case Op::Ne:
        case Op::And:
        case Op::Or:
        case Op::Not:
            return true;
        default:
            return false;
    }
}

double roundTo(Precision p, double v) {
    return p == Precision::F32 ? static_cast<double>(static_cast<float>(v)) : v;
}

std::vector<bool> Function::input_used() const {
    std::vector<bool> used(kGeomFloats, false);
    for (const Node& n : nodes)
        if (n.op == Op::Input) used[n.index] = true;
    return used;
}

Builder::Builder(Function& fn, bool cse, bool fold) : fn_(fn), cse_(cse), fold_(fold) {}

static uint64_t hashNode(const Node& n) {
    uint64_t bits;
    std::memcpy(&bits, &n.value, sizeof bits);
    uint64_t h = 1469598103934665603ull;
    auto mix = [&](uint64_t v) { h = (h ^ v) * 1099511628211ull; };
    mix(static_cast<uint64_t>(n.op));
    mix(n.a);
    mix(n.b);
    mix(n.c);
    mix(bits);
    mix(n.index);
    return h;
}

static bool sameNode(const Node& x, const Node& y) {
    return x.op == y.op && x.a == y.a && x.b == y.b && x.c == y.c && x.index == y.index &&
           std::memcmp(&x.value, &y.value, sizeof x.value) == 0;
}

uint32_t Builder::constant(double v) {
    Node n;
    n.op = Op::Const;
    n.value = roundTo(fn_.precision, v);
    return add(n);
}

uint32_t Builder::op(Op o, uint32_t a, uint32_t b, uint32_t c) {
    Node n;
    n.op = o;
    n.a = a;
    n.b = b;
    n.c = c;
    return add(n);
}

namespace {

// The float error of a constant: its fold error, or a literal's one rounding to float.
double constError(double v, double fold_err) {
    return fold_err >= 0 ? fold_err : std::fabs(static_cast<double>(static_cast<float>(v)) - v);
}

// Half an ulp of v as a float: one correctly rounded float operation's error.
double halfUlp(double v) {
    const float f = static_cast<float>(v);
    if (!std::isfinite(f)) return std::numeric_limits<double>::infinity();
    const float up = std::nextafter(std::fabs(f), std::numeric_limits<float>::infinity());
    return 0.5 * (static_cast<double>(up) - std::fabs(static_cast<double>(f)));
}

/// A bound on |f32 fold - exact| for op(x, y) = r folded on constants with float errors ex, ey
/// (fold_err, or -1 for a literal): first-order propagation with the second-order terms kept
/// for the product and quotient, plus the operation's own rounding (half an ulp; 4 ulps for a
/// transcendental, whose float value facet folds with its own evaluator). Unknown: +inf.
double foldError(Op op, double x, double fx, double y, double fy, double r) {
    const double ex = constError(x, fx), ey = constError(y, fy);
    const double own = halfUlp(r), lib = 8 * own;  // lib: 4 ulps
    const double inf = std::numeric_limits<double>::infinity();
    switch (op) {
        case Op::Add:
        case Op::Sub:
            return ex + ey + own;
        case Op::Mul:
            return std::fabs(y) * ex + std::fabs(x) * ey + ex * ey + own;
        case Op::Div:
            return std::fabs(y) > ey ? (ex + std::fabs(r) * ey) / (std::fabs(y) - ey) + own : inf;
        case Op::Sqrt:
            return x > 0 ? ex / (std::sqrt(x) + std::sqrt(std::max(0.0, x - ex))) + own : inf;
        case Op::Neg:
        case Op::Abs:
            return ex;
        case Op::Min:
        case Op::Max:
            return std::max(ex, ey);
        case Op::Exp:
            return std::fabs(r) * std::expm1(ex) + lib;
        case Op::Exp2:
            return std::fabs(r) * std::expm1(ex * std::log(2.0)) + lib;
        case Op::Log:
            return x > ex ? -std::log1p(-ex / x) + lib : inf;
        case Op::Log2:
            return x > ex ? -std::log1p(-ex / x) / std::log(2.0) + lib : inf;
        case Op::Pow:
            return x > 0
                       ? std::fabs(r) * (std::fabs(y / x) * ex + std::fabs(std::log(x)) * ey) + lib
                       : -1;
        case Op::Erf:
            return 2 / std::sqrt(3.14159265358979323846) * std::exp(-x * x) * ex + lib;
        default:
            return -1;  // no rule: the result's own rounding, as for a literal
    }
}

}  // namespace

bool Builder::tryFold(Node& n) {
    const auto& ns = fn_.nodes;
    auto isConst = [&](uint32_t i) { return i != kNone && ns[i].op == Op::Const; };
    auto val = [&](uint32_t i) { return ns[i].value; };
    int ar = opArity(n.op);
    // Selects on a constant condition are resolved by add(); bools are folded there too.
    if (ar == 0 || opIsBool(n.op) || n.op == Op::Select) return false;
    for (uint32_t o : {n.a, n.b, n.c})
        if (o != kNone && !isConst(o)) return false;
    double x = val(n.a), y = ar > 1 ? val(n.b) : 0;
    double r = evalOp(fn_.precision, n.op, x, y);
    if (!std::isfinite(r)) return false;  // keep the operation: no literal spells Inf or NaN
    const double err =
        fn_.precision == Precision::F64
            ? foldError(n.op, x, ns[n.a].fold_err, y, ar > 1 ? ns[n.b].fold_err : -1, r)
            : -1;
    n = Node{};
    n.op = Op::Const;
    n.value = r;
    // An ill-conditioned fold (a divisor within its own error of 0) has no finite bound.
    n.fold_err =
        err < std::numeric_limits<double>::max() ? err : std::numeric_limits<double>::max();
    return true;
}

uint32_t Builder::add(Node n) {
    if (n.op == Op::Const) n.value = roundTo(fn_.precision, n.value);
    if (fold_) {
        // Exact identities only: x*1, x/1, x-0, -(-x), and a select on a constant condition.
        const auto& ns = fn_.nodes;
        auto isC = [&](uint32_t i, double v) {
            return i != kNone && ns[i].op == Op::Const && ns[i].value == v &&
                   !std::signbit(ns[i].value);
        };
        if (n.op == Op::Select && n.a != kNone && ns[n.a].op == Op::Const)
            return ns[n.a].value != 0 ? n.b : n.c;
        if (n.op == Op::Mul && isC(n.b, 1)) return n.a;
        if (n.op == Op::Mul && isC(n.a, 1)) return n.b;
        if (n.op == Op::Div && isC(n.b, 1)) return n.a;
        if (n.op == Op::Sub && isC(n.b, 0)) return n.a;
        if (n.op == Op::Neg && ns[n.a].op == Op::Neg) return ns[n.a].a;
        if (n.op == Op::Not && ns[n.a].op == Op::Not) return ns[n.a].a;
        tryFold(n);
        // Boolean constants: comparisons of constants fold too.
        if (opIsBool(n.op)) {
            bool allc = true;
            for (uint32_t o : {n.a, n.b})
                if (o != kNone && ns[o].op != Op::Const) allc = false;
            if (allc) {
                double r =
                    evalOp(fn_.precision, n.op, ns[n.a].value, n.b != kNone ? ns[n.b].value : 0);
                n = Node{};
                n.op = Op::Const;
                n.value = r;
                n.is_bool = true;
            }
        }
    }
    if (opIsBool(n.op)) n.is_bool = true;
    if (n.op == Op::Select) n.is_bool = fn_.nodes[n.b].is_bool;
    if (n.op == Op::Param) {
        const IrParam& p = fn_.params[n.index / 3];
        n.is_bool = p.type == Type::Bool;
    }
    if (cse_) {
        if (table_.size() < 2 * (used_ + 1)) {
            std::vector<std::pair<uint64_t, uint32_t>> old;
            old.swap(table_);
            table_.assign(old.empty() ? 64 : old.size() * 2, {0, kNone});
            used_ = 0;
            for (const auto& [h, idx] : old)
                if (idx != kNone) {
                    size_t i = h & (table_.size() - 1);
                    while (table_[i].second != kNone) i = (i + 1) & (table_.size() - 1);
                    table_[i] = {h, idx};
                    ++used_;
                }
        }
        uint64_t h = hashNode(n);
        size_t i = h & (table_.size() - 1);
        while (table_[i].second != kNone) {
            if (table_[i].first == h && sameNode(fn_.nodes[table_[i].second], n) &&
                fn_.nodes[table_[i].second].is_bool == n.is_bool) {
                uint32_t found = table_[i].second;
                if (fn_.nodes[found].name.empty() && !name.empty()) fn_.nodes[found].name = name;
                name.clear();
                return found;
            }
            i = (i + 1) & (table_.size() - 1);
        }
        table_[i] = {h, static_cast<uint32_t>(fn_.nodes.size())};
        ++used_;
    }
    n.origin = origin;
    if (!name.empty()) {
        n.name = name;
        name.clear();
    }
    fn_.nodes.push_back(std::move(n));
    return static_cast<uint32_t>(fn_.nodes.size() - 1);
}

std::string printIr(const Function& fn) {
    std::ostringstream out;
    out.precision(17);
    out << "function " << fn.name << (fn.precision == Precision::F32 ? " f32" : " f64") << "\n";
    for (const IrParam& p : fn.params)
        out << "  param " << p.name << ": " << typeName(p.type) << "\n";
    for (size_t i = 0; i < fn.nodes.size(); ++i) {
        const Node& n = fn.nodes[i];
        out << "  %" << i << " = " << opName(n.op);
        if (n.op == Op::Const) out << " " << n.value;
        if (n.op == Op::Param || n.op == Op::Input) out << " " << n.index;
        for (uint32_t o : {n.a, n.b, n.c})
            if (o != kNone) out << " %" << o;
        if (!n.name.empty()) out << "  ; " << n.name;
        if (!n.origin.empty()) out << "  [" << n.origin << "]";
        out << "\n";
    }
    if (fn.guard != kNone) out << "  guard %" << fn.guard << "\n";
    out << "  return";
    for (uint32_t o : fn.outputs) out << " %" << o;
    out << "\n";
    return out.str();
}

}  // namespace facet
