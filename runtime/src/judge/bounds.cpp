// A double interpreter over the IR with reverse-mode derivatives, for first-order error bounds.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "facet/layout.h"
#include "facet/runtime/judge.h"
#include "facet/runtime/parts.h"
#include "facet/semantics.h"
#include "facet_bounds.h"
#include "facet_prelude.h"

namespace facet::rt {

const UlpTable& glibcUlps() {
    static const UlpTable t{"glibc", 1, 1, 1, 1, 1, 0, 0, false};
    return t;
}

const UlpTable& lavapipeUlps() {
    // Measured on this machine's lavapipe (Mesa 22.3.6, LLVM 15) against correctly rounded
    // results over 2^20 inputs (tests/check/transcendental_test.cpp, which fails if a driver
    // does worse): exp 62 ulp, exp2 3, log and log2 2 ulp where |result| >= 1 with absolute
    // errors up to 1.23e-6 and 1.10e-6; pow within 128 ulp plus its log2 term; subnormal
    // results of exp flushed to zero.
    static const UlpTable t{"lavapipe", 64, 8, 8, 8, 128, 1.3e-6, 1.2e-6, true};
    return t;
}

errb::Table boundTable(const UlpTable& t) {
    return {t.exp, t.exp2, t.log, t.log2, t.pow, t.log_abs, t.log2_abs, t.ftz ? 1 : 0};
}

bool usesTranscendentals(const Function& fn) {
    for (const Node& n : fn.nodes)
        if (opIsTranscendental(n.op)) return true;
    return false;
}

double ulpOf(float v) {
    return errb::ulpOf(v);
}

namespace {

/// The error of one float operation producing `v` (operands x, y), under table `t`: the rules
/// of facet_bounds.h, which the compiled analysis (the cpp-bounds target) calls alike.
double opError(const Node& n, double v, double y, const errb::Table& t) {
    switch (n.op) {
        case Op::Const:  // a literal's rounding, or what folding it in float may have lost
            return n.fold_err >= 0 ? std::max(errb::errConst(n.value), n.fold_err)
                                   : errb::errConst(n.value);
        case Op::Add:
        case Op::Sub:
        case Op::Mul:
        case Op::Div:
        case Op::Sqrt:
            return errb::errRounded(v);
        case Op::Exp:
            return errb::errLib(v, t.exp, 0, true, t.ftz);
        case Op::Exp2:
            return errb::errLib(v, t.exp2, 0, true, t.ftz);
        case Op::Log:
            return errb::errLib(v, t.log, t.log_abs, false, t.ftz);
        case Op::Log2:
            return errb::errLib(v, t.log2, t.log2_abs, false, t.ftz);
        case Op::Pow:
            return errb::errLib(v, t.pow, errb::powExtra(v, y, t.log2_abs), true, t.ftz);
        case Op::Erf:
            // The emitted polynomial's own roundings + its exp.
            return errb::errLib(v, 4 + t.exp, 0, false, t.ftz);
        default:
            return 0;  // Param, Input (the records are floats: exact), Neg, Abs, Min, Max, Select
    }
}

/// The double value of every node of `fn` on a record: the generator's one op evaluator
/// (facet/semantics.h) in double, over the record layout of facet/layout.h.
void forwardValues(const Function& fn, const RecordLayout& layout, const double* record,
                   std::vector<double>* values) {
    const size_t n = fn.nodes.size();
    std::vector<double>& v = *values;
    v.assign(n, 0);
    for (size_t k = 0; k < n; ++k) {
        const Node& nd = fn.nodes[k];
        switch (nd.op) {
            case Op::Const:
                v[k] = nd.value;
                break;
            case Op::Param:
                v[k] = record[layout.paramLane(nd.index)];
                if (nd.is_bool) v[k] = v[k] != 0;
                break;
            case Op::Input:
                v[k] = record[nd.index];
                break;
            default:
                v[k] = evalOp(Precision::F64, nd.op, nd.a != kNone ? v[nd.a] : 0,
                              nd.b != kNone ? v[nd.b] : 0, nd.c != kNone ? v[nd.c] : 0);
        }
    }
}

}  // namespace

void evaluateWithBounds(const Function& fn, const float* record,
                        const std::vector<const UlpTable*>& tables, LaneBounds* out,
                        const RecordLayout* given) {
    // Forward running error analysis: with each node's double value v[k] goes, for each error
    // table, a bound e[k] on |float evaluation - v[k]| to first order. A comparison whose operands
    // are closer than their bounds is unstable: a select on it may take either branch, so its
    // bound covers both values.
    const size_t n = fn.nodes.size();
    const RecordLayout layout = given ? *given : RecordLayout::of(fn);
    const std::vector<double> rec(record, record + layout.floats);
    std::vector<double> v;
    forwardValues(fn, layout, rec.data(), &v);
    const size_t nt = tables.size();
    std::vector<std::vector<double>> e(nt, std::vector<double>(n, 0));
    std::vector<std::vector<uint8_t>> unstable(nt, std::vector<uint8_t>(n, 0));
    std::vector<errb::Table> tabs;
    for (const UlpTable* t : tables) tabs.push_back(boundTable(*t));
    for (size_t k = 0; k < n; ++k) {
        const Node& nd = fn.nodes[k];
        const double x = nd.a != kNone ? v[nd.a] : 0, y = nd.b != kNone ? v[nd.b] : 0;
        const double r = v[k];
        for (size_t t = 0; t < nt; ++t) {
            const std::vector<double>& E = e[t];
            std::vector<uint8_t>& U = unstable[t];
            const double ea = nd.a != kNone ? E[nd.a] : 0, eb = nd.b != kNone ? E[nd.b] : 0;
            double prop = 0;
            // Each rule is facet_bounds.h's, which the compiled analysis calls alike.
            switch (nd.op) {
                case Op::Add:
                case Op::Sub:
                    prop = errb::propSum(ea, eb);
                    break;
                case Op::Mul:
                    prop = errb::propMul(x, y, ea, eb);
                    break;
                case Op::Div:
                    prop = errb::propDiv(x, y, ea, eb);
                    break;
                case Op::Neg:
                case Op::Abs:
                    prop = ea;
                    break;
                case Op::Sqrt:
                    prop = errb::spreadSqrt(x, ea, r);
                    break;
                case Op::Exp:
                    prop = errb::spreadExp(x, ea, r);
                    break;
                case Op::Exp2:
                    prop = errb::spreadExp2(x, ea, r);
                    break;
                case Op::Log:
                    prop = errb::spreadLog(x, ea, r);
                    break;
                case Op::Log2:
                    prop = errb::spreadLog2(x, ea, r);
                    break;
                case Op::Erf:
                    prop = errb::spread1(errb::erfD, x, ea, r);
                    break;
                case Op::Pow:
                    prop = errb::propPow(x, y, ea, eb, r);
                    break;
                case Op::Min:
                case Op::Max:
                    prop = errb::propMinMax(x, y, ea, eb, r);
                    break;
                case Op::Lt:
                case Op::Le:
                case Op::Gt:
                case Op::Ge:
                case Op::Eq:
                case Op::Ne:
                    U[k] = errb::unstableCompare(x, y, ea, eb);
                    break;
                case Op::And:
                case Op::Or:
                    U[k] = U[nd.a] || U[nd.b];
                    break;
                case Op::Not:
                    U[k] = U[nd.a];
                    break;
                case Op::Select:
                    prop = errb::propSelect(x, y, v[nd.c], eb, E[nd.c], U[nd.a]);
                    U[k] = errb::unstableSelect(x, U[nd.a], U[nd.b], U[nd.c]);
                    break;
                default:
                    break;
            }
            e[t][k] = prop + (nd.is_bool ? 0 : opError(nd, r, y, tabs[t]));
        }
    }
    const bool lit = fn.guard == kNone || v[fn.guard] != 0;
    out->bound.assign(nt, {0, 0, 0});
    out->unstable.assign(nt, 0);
    for (size_t lane = 0; lane < fn.outputs.size() && lane < 3; ++lane) {
        const uint32_t o = fn.outputs[lane];
        out->value[lane] = lit ? v[o] : 0;
        for (size_t t = 0; t < nt; ++t) {
            // The horizon rule is a select too: near the horizon the float result may be f or 0.
            bool flip = fn.guard != kNone && unstable[t][fn.guard];
            out->bound[t][lane] = errb::laneBound(v[o], e[t][o], lit, flip);
            out->unstable[t] = out->unstable[t] || flip || unstable[t][o];
        }
    }
}

void evaluateF64(const Function& fn, const double* record, double out[3],
                 const RecordLayout* given) {
    std::vector<double> v;
    forwardValues(fn, given ? *given : RecordLayout::of(fn), record, &v);
    const bool lit = fn.guard == kNone || v[fn.guard] != 0;
    for (size_t lane = 0; lane < 3; ++lane) {
        size_t o = std::min(lane, fn.outputs.size() - 1);
        out[lane] = lit ? v[fn.outputs[o]] : 0;
    }
}

}  // namespace facet::rt

extern "C" const FacetBoundsEntry* facet_bounds_facet_stdlib(std::size_t* count);

namespace facet::rt {

const CompiledBounds& CompiledBounds::builtin() {
    static const CompiledBounds b = [] {
        size_t n = 0;
        const FacetBoundsEntry* t = facet_bounds_facet_stdlib(&n);
        return CompiledBounds(t, n);
    }();
    return b;
}

FacetBoundsFn CompiledBounds::find(const Function& fn) const {
    for (size_t i = 0; i < count_; ++i)
        if (fn.name == table_[i].name)
            return table_[i].nodes == fn.nodes.size() ? table_[i].fn : nullptr;
    return nullptr;
}

namespace {

void shape(BoundsBatch* out, size_t n, size_t nt) {
    out->value.resize(n * 3);
    out->bound.resize(nt);
    out->unstable.resize(nt);
    for (size_t t = 0; t < nt; ++t) {
        out->bound[t].resize(n * 3);
        out->unstable[t].resize(n);
    }
}

}  // namespace

void evaluateBoundsBatch(FacetBoundsFn fn, const float* records, uint32_t stride, size_t n,
                         const std::vector<const UlpTable*>& tables, BoundsBatch* out,
                         unsigned threads, bool reads_tables) {
    const size_t nt = tables.size();
    shape(out, n, nt);
    std::vector<errb::Table> tabs;
    for (const UlpTable* t : tables) tabs.push_back(boundTable(*t));
    // A table whose analysis another one's already gives is not run again: the same entries,
    // or a function that reads none (a table holds only transcendentals' errors and their
    // flush-to-zero term). same_as[t] is the earlier table it copies (t itself: run).
    std::vector<size_t> same_as(nt);
    for (size_t t = 0; t < nt; ++t) {
        same_as[t] = t;
        for (size_t u = 0; u < t && same_as[t] == t; ++u)
            if (!reads_tables || std::memcmp(&tabs[u], &tabs[t], sizeof(errb::Table)) == 0)
                same_as[t] = u;
    }
    // The tables to run, two per pass (the compiled function's most: one value pass for both).
    std::vector<size_t> run;
    for (size_t t = 0; t < nt; ++t)
        if (same_as[t] == t) run.push_back(t);
    // Blocks of whole records: every record is computed alone, so the split changes nothing.
    forEachPart(n, partsFor(n, 4096, threads), [&](size_t, size_t lo, size_t hi) {
        for (size_t g = 0; g < run.size(); g += 2) {
            const unsigned pass = run.size() - g > 1 ? 2 : 1;
            errb::Table pair[2] = {tabs[run[g]], tabs[run[g + pass - 1]]};
            double* bound[2];
            unsigned char* unstable[2];
            for (unsigned p = 0; p < pass; ++p) {
                bound[p] = out->bound[run[g + p]].data() + lo * 3;
                unstable[p] = out->unstable[run[g + p]].data() + lo;
            }
            fn(hi - lo, records + lo * stride, stride, pair, pass, out->value.data() + lo * 3,
               bound, unstable);
        }
        for (size_t t = 0; t < nt; ++t) {
            if (same_as[t] == t) continue;
            const size_t u = same_as[t];
            std::copy(out->bound[u].begin() + lo * 3, out->bound[u].begin() + hi * 3,
                      out->bound[t].begin() + lo * 3);
            std::copy(out->unstable[u].begin() + lo, out->unstable[u].begin() + hi,
                      out->unstable[t].begin() + lo);
        }
    });
}

void interpretBoundsBatch(const Function& fn, const float* records, uint32_t stride, size_t n,
                          const std::vector<const UlpTable*>& tables, BoundsBatch* out,
                          const RecordLayout* given) {
    const size_t nt = tables.size();
    shape(out, n, nt);
    const RecordLayout layout = given ? *given : RecordLayout::of(fn);
    LaneBounds lb;
    for (size_t i = 0; i < n; ++i) {
        evaluateWithBounds(fn, records + i * stride, tables, &lb, &layout);
        for (int c = 0; c < 3; ++c) {
            const bool has = static_cast<size_t>(c) < fn.outputs.size();
            out->value[i * 3 + c] = has ? lb.value[c] : 0;
            for (size_t t = 0; t < nt; ++t) out->bound[t][i * 3 + c] = lb.bound[t][c];
        }
        for (size_t t = 0; t < nt; ++t) out->unstable[t][i] = lb.unstable[t];
    }
}

}  // namespace facet::rt
