// The cpp-bounds target: the running error analysis of runtime/src/judge/bounds.cpp (the IR
// interpreter behind `facet check`'s tolerances) emitted as C++, one batched function per model
// and material over their double (F64) lowering. Each node becomes a value v<k>, for the chosen
// error table a bound e<k> on a float evaluation's distance from it (none for a record's input
// or parameter: its bound is 0, spelled as the literal), and (for comparisons,
// logic and selects) a flag u<k> that its branch may go either way. Every rule is a call into
// templates/cpp/facet_bounds.h, the interpreter's own, so the two agree bit for bit
// (tests/check/compiled_bounds_test.cpp compares them on every standard model).
#include <cctype>
#include <stdexcept>

#include "emit_common.h"
#include "facet/emit.h"
#include "facet/layout.h"

namespace facet {

namespace {

/// Whether node k's bound is 0 under every table: a record's input or parameter (exact: the
/// float the backends read). Such a node gets no bound; its bound is the literal 0.0, the value
/// a stored one would hold (0.0 + 0.0), so every rule computes the same bits, and the compiler
/// folds the rules over it (a product of two inputs: its rounding error alone).
bool exactInput(const Function& fn, uint32_t k) {
    return fn.nodes[k].op == Op::Input || fn.nodes[k].op == Op::Param;
}

/// Whether node k, were it in loop `loop` (that of the nodes before it), would keep GCC 12 from
/// vectorizing the loop: lib::min and lib::max test their second operand for NaN, and where
/// that operand is itself a select of the same loop (min, max, a select) GCC rewrites the NaN
/// test of it into a select of two NaN tests, a select of masks it cannot vectorize (seen in
/// cook_torrance_beckmann: min(x, min(y, z))). Such a node starts a loop of its own, so that
/// it reads the select from its column.
bool splitsLoop(const Function& fn, uint32_t k, uint32_t loop,
                const std::vector<uint32_t>& loop_of) {
    const Node& n = fn.nodes[k];
    if ((n.op != Op::Min && n.op != Op::Max) || n.b == kNone || loop_of[n.b] != loop) return false;
    const Op b = fn.nodes[n.b].op;
    return b == Op::Min || b == Op::Max || b == Op::Select;
}

/// How the nodes of one function are spelled: a node read only inside its own loop is a local
/// (`v7`, `e7_0`, `u7_0`), any other a column over the block (`v7[j]`, `e7[0][j]`, and a flag
/// `u7[0][j]`, a double read as `u7[0][j] != 0.0`).
struct Names {
    const Function& fn;
    std::vector<bool> column;  // by node

    std::string V(uint32_t k) const { return "v" + std::to_string(k) + (column[k] ? "[j]" : ""); }
    /// Node k's bound for table t (an index expression: "t", "0", "1"; a local's only "0", "1").
    std::string E(uint32_t k, const std::string& t) const {
        if (k == kNone || exactInput(fn, k)) return "0.0";
        const std::string id = std::to_string(k);
        return column[k] ? "e" + id + "[" + t + "][j]" : "e" + id + "_" + t;
    }
};

/// Whether node k has an instability flag of its own (otherwise it is never unstable).
bool hasFlag(const Node& n) {
    switch (n.op) {
        case Op::Lt:
        case Op::Le:
        case Op::Gt:
        case Op::Ge:
        case Op::Eq:
        case Op::Ne:
        case Op::And:
        case Op::Or:
        case Op::Not:
        case Op::Select:
            return true;
        default:
            return false;
    }
}

/// The value of node k: facet/semantics.h's evalOp in double, spelled in C++.
std::string valueExpr(const Names& nm, const RecordLayout& layout, uint32_t k) {
    const Node& n = nm.fn.nodes[k];
    const std::string x = n.a != kNone ? nm.V(n.a) : "0.0", y = n.b != kNone ? nm.V(n.b) : "0.0",
                      z = n.c != kNone ? nm.V(n.c) : "0.0";
    auto b = [](const std::string& cond) { return "(" + cond + ") ? 1.0 : 0.0"; };
    switch (n.op) {
        case Op::Const:
            return floatLiteral(n.value, Precision::F64, "");
        case Op::Param: {
            const std::string lane = "static_cast<double>(r[j * stride + " +
                                     std::to_string(layout.paramLane(n.index)) + "])";
            return n.is_bool ? b(lane + " != 0") : lane;
        }
        case Op::Input:
            return "static_cast<double>(r[j * stride + " + std::to_string(n.index) + "])";
        case Op::Add:
            return x + " + " + y;
        case Op::Sub:
            return x + " - " + y;
        case Op::Mul:
            return x + " * " + y;
        case Op::Div:
            return x + " / " + y;
        case Op::Neg:
            return "-" + x;
        case Op::Sqrt:
            return "std::sqrt(" + x + ")";
        case Op::Exp:
            return "std::exp(" + x + ")";
        case Op::Exp2:
            return "std::exp2(" + x + ")";
        case Op::Log:
            return "std::log(" + x + ")";
        case Op::Log2:
            return "std::log2(" + x + ")";
        case Op::Pow:
            return "powCall(" + x + ", " + y + ")";
        case Op::Erf:
            return "facet::lib::erf(" + x + ")";
        case Op::Abs:
            return "std::fabs(" + x + ")";
        case Op::Min:
            return "facet::lib::min(" + x + ", " + y + ")";
        case Op::Max:
            return "facet::lib::max(" + x + ", " + y + ")";
        case Op::Lt:
            return b(x + " < " + y);
        case Op::Le:
            return b(x + " <= " + y);
        case Op::Gt:
            return b(x + " > " + y);
        case Op::Ge:
            return b(x + " >= " + y);
        case Op::Eq:
            return b(x + " == " + y);
        case Op::Ne:
            return b(x + " != " + y);
        case Op::And:
            return b("(" + x + " != 0) && (" + y + " != 0)");
        case Op::Or:
            return b("(" + x + " != 0) || (" + y + " != 0)");
        case Op::Not:
            return b(x + " == 0");
        case Op::Select:
            return x + " != 0 ? " + y + " : " + z;
    }
    throw std::logic_error("cpp-bounds: unknown op");
}

/// Node i's instability flag for table t, as a bool expression.
std::string flagOf(const Names& nm, uint32_t i, const std::string& t) {
    if (!hasFlag(nm.fn.nodes[i])) return "false";
    const std::string id = std::to_string(i);
    return nm.column[i] ? "(u" + id + "[" + t + "][j] != 0.0)" : "u" + id + "_" + t;
}

/// The bound inherited from the operands (the interpreter's `prop`), for table t.
std::string propExpr(const Names& nm, uint32_t k, const std::string& t) {
    const Node& n = nm.fn.nodes[k];
    const std::string x = n.a != kNone ? nm.V(n.a) : "0.0", y = n.b != kNone ? nm.V(n.b) : "0.0",
                      ea = nm.E(n.a, t), eb = nm.E(n.b, t), r = nm.V(k);
    switch (n.op) {
        case Op::Add:
        case Op::Sub:
            return "propSum(" + ea + ", " + eb + ")";
        case Op::Mul:
            return "propMul(" + x + ", " + y + ", " + ea + ", " + eb + ")";
        case Op::Div:
            return "propDiv(" + x + ", " + y + ", " + ea + ", " + eb + ")";
        case Op::Neg:
        case Op::Abs:
            return ea;
        case Op::Sqrt:
            return "spreadSqrt(" + x + ", " + ea + ", " + r + ")";
        case Op::Exp:
            return "spreadExp(" + x + ", " + ea + ", " + r + ")";
        case Op::Exp2:
            return "spreadExp2(" + x + ", " + ea + ", " + r + ")";
        case Op::Log:
            return "spreadLog(" + x + ", " + ea + ", " + r + ")";
        case Op::Log2:
            return "spreadLog2(" + x + ", " + ea + ", " + r + ")";
        case Op::Erf:
            return "spread1(erfD, " + x + ", " + ea + ", " + r + ")";
        case Op::Pow:
            return "propPow(" + x + ", " + y + ", " + ea + ", " + eb + ", " + r + ")";
        case Op::Min:
        case Op::Max:
            return "propMinMax(" + x + ", " + y + ", " + ea + ", " + eb + ", " + r + ")";
        case Op::Select:
            return "propSelect(" + x + ", " + y + ", " + nm.V(n.c) + ", " + eb + ", " +
                   nm.E(n.c, t) + ", " + flagOf(nm, n.a, t) + ")";
        default:
            return "0.0";
    }
}

/// The operation's own error (the interpreter's opError) under table t.
std::string errExpr(const Names& nm, uint32_t k, const std::string& t) {
    const Node& n = nm.fn.nodes[k];
    if (n.is_bool) return "0.0";
    const std::string v = nm.V(k), T = "T[" + t + "]";
    switch (n.op) {
        case Op::Const:  // as the interpreter's opError: a literal's rounding, or its fold error
            return n.fold_err >= 0
                       ? "std::max(errConst(" + floatLiteral(n.value, Precision::F64, "") + "), " +
                             floatLiteral(n.fold_err, Precision::F64, "") + ")"
                       : "errConst(" + floatLiteral(n.value, Precision::F64, "") + ")";
        case Op::Add:
        case Op::Sub:
        case Op::Mul:
        case Op::Div:
        case Op::Sqrt:
            return "errRounded(" + v + ")";
        case Op::Exp:
            return "errLib(" + v + ", " + T + ".exp, 0.0, true, " + T + ".ftz)";
        case Op::Exp2:
            return "errLib(" + v + ", " + T + ".exp2, 0.0, true, " + T + ".ftz)";
        case Op::Log:
            return "errLib(" + v + ", " + T + ".log, " + T + ".log_abs, false, " + T + ".ftz)";
        case Op::Log2:
            return "errLib(" + v + ", " + T + ".log2, " + T + ".log2_abs, false, " + T + ".ftz)";
        case Op::Pow:
            return "errLib(" + v + ", " + T + ".pow, powExtra(" + v + ", " + nm.V(n.b) + ", " + T +
                   ".log2_abs), true, " + T + ".ftz)";
        case Op::Erf:
            return "errLib(" + v + ", 4 + " + T + ".exp, 0.0, false, " + T + ".ftz)";
        default:
            return "0.0";
    }
}

std::string flagExpr(const Names& nm, uint32_t k, const std::string& t) {
    const Node& n = nm.fn.nodes[k];
    auto u = [&](uint32_t i) { return flagOf(nm, i, t); };
    switch (n.op) {
        case Op::And:
        case Op::Or:
            return u(n.a) + " || " + u(n.b);
        case Op::Not:
            return u(n.a);
        case Op::Select:
            return "unstableSelect(" + nm.V(n.a) + ", " + u(n.a) + ", " + u(n.b) + ", " + u(n.c) +
                   ")";
        default:  // comparisons
            return "unstableCompare(" + nm.V(n.a) + ", " + nm.V(n.b) + ", " + nm.E(n.a, t) + ", " +
                   nm.E(n.b, t) + ")";
    }
}

/// Whether node k's inherited bound calls the C library (the corners of pow, exp, log, erf,
/// sqrt): for a second table it is taken from the first where its operands' bounds are the
/// same there (upstream of any transcendental they are), the same call on the same arguments.
bool costlyProp(Op op) {
    return op == Op::Sqrt || opIsTranscendental(op);
}

/// Indents every line of `code` by `by` spaces more.
std::string indented(const std::string& code, size_t by) {
    std::string out;
    size_t at = 0;
    while (at < code.size()) {
        const size_t end = code.find('\n', at);
        out += std::string(by, ' ') + code.substr(at, end - at + 1);
        at = end == std::string::npos ? code.size() : end + 1;
    }
    return out;
}

std::string boundsFunction(const Function& fn) {
    // The records go in blocks of kBlock, and the nodes in loops over the block: each run of
    // nodes between two that call the C library (exp, pow, ...) is one loop, which a compiler
    // vectorizes whole, a node that calls the library a scalar loop of its own that does not
    // hold up the rest. Inside a loop a node read only there is a local (a register); one read
    // by a later loop, an output or the guard is a column over the block. Every loop runs the
    // whole block (a partial last block is padded): no epilogues. A function with
    // transcendentals reads its error tables: both of them in one pass, value, flags and bounds
    // in the node's loop (a call for one table runs it as both, and only the cheap part twice:
    // equal tables share every library call). One without reads none (its bounds are the same
    // under every table): one table's, copied to the second. The same operations in the same
    // order as one loop per node: the same bits (-ffp-contract=off).
    bool reads = false;
    for (const Node& n : fn.nodes) reads = reads || opIsTranscendental(n.op);
    const std::string tables = reads ? "kTables" : "1";
    const RecordLayout layout = RecordLayout::of(fn);
    const uint32_t count = static_cast<uint32_t>(fn.nodes.size());
    // The loops: loop_of[k] for node k. A transcendental's value calls the C library (exp,
    // pow, ...), and a loop with such a call does not vectorize: a loop of its own. A new loop
    // also at a min or max of a select in the same loop (see splitsLoop).
    std::vector<uint32_t> loop_of(count, 0);
    auto callsLibrary = [&](uint32_t k) { return opIsTranscendental(fn.nodes[k].op); };
    for (uint32_t k = 1; k < count; ++k)
        loop_of[k] = loop_of[k - 1] + (callsLibrary(k) || callsLibrary(k - 1) ||
                                               splitsLoop(fn, k, loop_of[k - 1], loop_of)
                                           ? 1
                                           : 0);
    Names nm{fn, std::vector<bool>(count, false)};
    for (uint32_t k = 0; k < count; ++k)
        for (uint32_t operand : {fn.nodes[k].a, fn.nodes[k].b, fn.nodes[k].c})
            if (operand != kNone && loop_of[operand] != loop_of[k]) nm.column[operand] = true;
    for (uint32_t o : fn.outputs) nm.column[o] = true;
    if (fn.guard != kNone) nm.column[fn.guard] = true;

    std::string out = "// " + fn.name + ": " + std::to_string(count) + " nodes" +
                      (reads ? "" : ", no error table read") + ".\n";
    out += "FACET_BOUNDS_CLONES static void bounds_" + cppFunctionName(fn) +
           "(std::size_t count, const float* __restrict records, unsigned stride,\n"
           "        const Table* tables, unsigned nt, double* __restrict value,\n"
           "        double* const* bound, unsigned char* const* unstable) {\n";
    if (reads) out += "    const Table T[kTables] = {tables[0], nt > 1 ? tables[1] : tables[0]};\n";
    out +=
        "    std::vector<float> tail;  // the last, partial block, padded with zeros\n"
        "    for (std::size_t i0 = 0; i0 < count; i0 += kBlock) {\n"
        "        const std::size_t m = count - i0 < kBlock ? count - i0 : kBlock;\n"
        "        const float* __restrict r = records + i0 * stride;\n"
        "        if (m < kBlock) {\n"
        "            tail.assign(kBlock * stride, 0.0f);\n"
        "            std::copy(r, r + m * stride, tail.begin());\n"
        "            r = tail.data();\n"
        "        }\n";
    for (uint32_t first = 0; first < count;) {
        uint32_t end = first;
        while (end < count && loop_of[end] == loop_of[first]) ++end;
        std::string columns, body;
        for (uint32_t k = first; k < end; ++k) {
            const Node& n = fn.nodes[k];
            const std::string id = std::to_string(k);
            const bool col = nm.column[k];
            // A local is defined where it is computed; a column is declared before the loop.
            auto define = [&](const std::string& type, const std::string& local,
                              const std::string& expr) {
                return (col ? "" : "const " + type + " ") + local + " = " + expr + ";\n";
            };
            body += define("double", nm.V(k), valueExpr(nm, layout, k));
            if (exactInput(fn, k)) {  // a value, no bound (E gives 0.0)
                if (col) columns += "        double v" + id + "[kBlock];\n";
                continue;
            }
            if (col) {
                columns +=
                    "        double v" + id + "[kBlock], e" + id + "[" + tables + "][kBlock];\n";
                // A flag's column holds 1.0 or 0.0: a select on a bool loaded from memory does not
                // vectorize (GCC 12: a byte vector is no mask for doubles), one on a comparison
                // of doubles does.
                if (hasFlag(n)) columns += "        double u" + id + "[" + tables + "][kBlock];\n";
            }
            // Table t's flag and bound from its inherited part `prop`; a select's bound reads its
            // condition's flag: the flag first.
            auto boundOf = [&](const std::string& t, const std::string& prop) {
                std::string b;
                if (hasFlag(n) && col)
                    b += "u" + id + "[" + t + "][j] = (" + flagExpr(nm, k, t) + ") ? 1.0 : 0.0;\n";
                else if (hasFlag(n))
                    b += define("bool", flagOf(nm, k, t), flagExpr(nm, k, t));
                return b + define("double", nm.E(k, t), prop + " + " + errExpr(nm, k, t));
            };
            if (!reads) {
                body += boundOf("0", propExpr(nm, k, "0"));
            } else if (!costlyProp(n.op)) {
                body += boundOf("0", propExpr(nm, k, "0")) + boundOf("1", propExpr(nm, k, "1"));
            } else {
                // The library calls of the inherited bound once where the operands' bounds agree.
                std::string same = n.a != kNone ? nm.E(n.a, "1") + " == " + nm.E(n.a, "0") : "true";
                if (n.b != kNone) same += " && " + nm.E(n.b, "1") + " == " + nm.E(n.b, "0");
                body += "const double p" + id + " = " + propExpr(nm, k, "0") + ";\n" +
                        boundOf("0", "p" + id) +
                        boundOf("1", "(" + same + " ? p" + id + " : " + propExpr(nm, k, "1") + ")");
            }
        }
        out += columns + "        for (std::size_t j = 0; j < kBlock; ++j) {\n" +
               indented(body, 12) + "        }\n";
        first = end;
    }
    const bool guarded = fn.guard != kNone;
    const bool guard_flag = guarded && hasFlag(fn.nodes[fn.guard]);
    const std::string t = reads ? "t" : "0";
    std::string lanes =
        "const bool flip = " + (guard_flag ? flagOf(nm, fn.guard, t) : std::string("false")) +
        ";\nbool any = false;\n";
    for (uint32_t lane = 0; lane < 3; ++lane) {
        const std::string at = "[i * 3 + " + std::to_string(lane) + "]";
        if (lane >= fn.outputs.size()) {
            lanes += "bound[t]" + at + " = 0.0;\n";
            continue;
        }
        const uint32_t o = fn.outputs[lane];
        lanes +=
            "bound[t]" + at + " = laneBound(" + nm.V(o) + ", " + nm.E(o, t) + ", lit, flip);\n";
        lanes += "any = any || flip" +
                 (hasFlag(fn.nodes[o]) ? " || " + flagOf(nm, o, t) : std::string()) + ";\n";
    }
    lanes += "unstable[t][i] = any ? 1 : 0;\n";
    out += "        for (std::size_t j = 0; j < m; ++j) {\n";
    out += "            const std::size_t i = i0 + j;\n";
    out += "            const bool lit = " +
           (guarded ? nm.V(fn.guard) + " != 0" : std::string("true")) + ";\n";
    for (uint32_t lane = 0; lane < 3; ++lane)
        out += "            value[i * 3 + " + std::to_string(lane) + "] = " +
               (lane < fn.outputs.size() ? "lit ? " + nm.V(fn.outputs[lane]) + " : 0.0"
                                         : std::string("0.0")) +
               ";\n";
    // Without tables the second one's bounds are the first's (the same computation).
    out += "            for (unsigned t = 0; t < nt; ++t) {\n" + indented(lanes, 16) +
           "            }\n        }\n    }\n}\n";
    return out;
}

bool isEvaluated(const Function& fn) {
    return fn.kind == Function::Kind::Model || fn.kind == Function::Kind::Material;
}

}  // namespace

std::string boundsSymbol(const std::string& unit) {
    std::string s = "facet_bounds_";
    for (char c : unit) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return s;
}

std::string emitCppBounds(const std::string& unit, const std::vector<Function>& f64) {
    std::string out = generatedBanner("//", unit);
    out +=
        "// The running error analysis of `facet check` (runtime/src/judge/bounds.cpp), compiled:\n"
        "// per model, for one or two error tables, the double value, the bound and the\n"
        "// instability flag of each record. Compile with -ffp-contract=off.\n\n";
    out += "#include <algorithm>\n#include <vector>\n\n";
    out += templateText("cpp/facet_prelude.h") + "\n";
    out += templateText("cpp/facet_bounds.h") + "\n";
    out +=
        "namespace {\nusing namespace facet::errb;\n\n"
        "constexpr std::size_t kBlock = 32;  // records per block\n"
        "constexpr unsigned kTables = 2;     // error tables per pass (FacetBoundsFn)\n"
        "// The host's vector unit where the compiler can pick one at run time.\n"
        "#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \\\n"
        "    !defined(FACET_BOUNDS_NO_CLONES)\n"
        "#define FACET_BOUNDS_CLONES \\\n"
        "    __attribute__((target_clones(\"default\", \"arch=x86-64-v3\", \"arch=x86-64-v4\")))\n"
        "#else\n#define FACET_BOUNDS_CLONES\n#endif\n\n";
    std::string table;
    size_t count = 0;
    for (const Function& fn : f64) {
        if (!isEvaluated(fn)) continue;
        if (fn.precision != Precision::F64)
            throw std::logic_error("cpp-bounds: '" + fn.name + "' is not a double lowering");
        out += boundsFunction(fn) + "\n";
        table += "        {\"" + fn.name + "\", " + std::to_string(fn.nodes.size()) + ", bounds_" +
                 cppFunctionName(fn) + "},\n";
        ++count;
    }
    out += "}  // namespace\n\n";
    out +=
        "extern \"C\" const FacetBoundsEntry* " + boundsSymbol(unit) + "(std::size_t* count) {\n";
    if (count == 0) {
        out += "    *count = 0;\n    return nullptr;\n}\n";
        return out;
    }
    out += "    static const FacetBoundsEntry table[] = {\n" + table + "    };\n";
    out += "    *count = " + std::to_string(count) + ";\n    return table;\n}\n";
    return out;
}

}  // namespace facet
