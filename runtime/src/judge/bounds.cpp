// A double interpreter over the IR with reverse-mode derivatives, for first-order error bounds.
#include <cmath>
#include <cstring>
#include <limits>

#include "facet/layout.h"
#include "facet/runtime/judge.h"
#include "facet/semantics.h"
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

bool usesTranscendentals(const Function& fn) {
    for (const Node& n : fn.nodes) switch (n.op) {
            case Op::Exp:
            case Op::Exp2:
            case Op::Log:
            case Op::Log2:
            case Op::Pow:
            case Op::Erf:
                return true;
            default:
                break;
        }
    return false;
}

double ulpOf(float v) {
    float a = std::fabs(v);
    if (!std::isfinite(a)) return std::numeric_limits<double>::infinity();
    return static_cast<double>(std::nextafter(a, std::numeric_limits<float>::infinity())) - a;
}

uint64_t ulpDistance(float a, float b) {
    bool na = a != a, nb = b != b;
    if (na || nb) return na && nb ? 0 : UINT64_MAX;
    auto key = [](float f) {
        int32_t i;
        std::memcpy(&i, &f, sizeof i);
        return i < 0 ? -static_cast<int64_t>(i & 0x7fffffff) : static_cast<int64_t>(i);
    };
    int64_t d = key(a) - key(b);
    return static_cast<uint64_t>(d < 0 ? -d : d);
}

namespace {

/// The error of one float operation producing `v` (operands x, y), under table `t`.
double opError(const Node& n, double v, double y, const UlpTable& t) {
    const double half_ulp = 0.5 * ulpOf(static_cast<float>(v));
    switch (n.op) {
        case Op::Const:
            return std::fabs(static_cast<double>(static_cast<float>(n.value)) - n.value);
        case Op::Param:
        case Op::Input:
            return 0;  // the records are floats: exact
        case Op::Add:
        case Op::Sub:
        case Op::Mul:
        case Op::Div:
        case Op::Sqrt:
            return half_ulp;
        case Op::Neg:
        case Op::Abs:
        case Op::Min:
        case Op::Max:
        case Op::Select:
            return 0;
        default:
            break;
    }
    double ulps = 0, extra = 0;
    bool flushes = false;
    switch (n.op) {
        case Op::Exp:
            ulps = t.exp, flushes = true;
            break;
        case Op::Exp2:
            ulps = t.exp2, flushes = true;
            break;
        case Op::Log:
            ulps = t.log, extra = t.log_abs;
            break;
        case Op::Log2:
            ulps = t.log2, extra = t.log2_abs;
            break;
        case Op::Pow:
            ulps = t.pow, flushes = true, extra = std::fabs(v) * M_LN2 * std::fabs(y) * t.log2_abs;
            break;
        case Op::Erf:
            ulps = 4 + t.exp;
            break;  // the emitted polynomial's own roundings + its exp
        default:
            return 0;
    }
    return ulps * ulpOf(static_cast<float>(v)) + extra +
           (flushes && t.ftz ? std::ldexp(1.0, -126) : 0);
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
    auto times = [](double d, double err) { return err == 0 ? 0.0 : std::fabs(d) * err; };
    for (size_t k = 0; k < n; ++k) {
        const Node& nd = fn.nodes[k];
        const double x = nd.a != kNone ? v[nd.a] : 0, y = nd.b != kNone ? v[nd.b] : 0;
        const double r = v[k];
        for (size_t t = 0; t < nt; ++t) {
            const std::vector<double>& E = e[t];
            const double ea = nd.a != kNone ? E[nd.a] : 0, eb = nd.b != kNone ? E[nd.b] : 0;
            double prop = 0;
            // Monotone one-argument functions: the worst case over [a - ea, a + ea] (exact, where
            // a first-order bound fails: sqrt near 0, 1/y near 0, pow with a large exponent).
            auto spread1 = [&](double (*f)(double)) {
                if (ea == 0) return 0.0;
                double lo = f(x - ea), hi = f(x + ea);
                double w = std::max(std::fabs(lo - r), std::fabs(hi - r));
                return std::isnan(w) ? std::numeric_limits<double>::infinity() : w;
            };
            switch (nd.op) {
                case Op::Add:
                case Op::Sub:
                    prop = ea + eb;
                    break;
                case Op::Mul:
                    prop = times(y, ea) + times(x, eb) + ea * eb;
                    break;
                case Op::Div:
                    if (eb >= std::fabs(y))
                        prop = ea + eb > 0 ? std::numeric_limits<double>::infinity() : 0;
                    else
                        prop = (times(1, ea) + times(x / y, eb)) / (std::fabs(y) - eb);
                    break;
                case Op::Neg:
                case Op::Abs:
                    prop = ea;
                    break;
                case Op::Sqrt:
                    prop = spread1([](double a) { return std::sqrt(std::max(a, 0.0)); });
                    break;
                case Op::Exp:
                    prop = spread1([](double a) { return std::exp(a); });
                    break;
                case Op::Exp2:
                    prop = spread1([](double a) { return std::exp2(a); });
                    break;
                case Op::Log:
                    prop = spread1([](double a) { return std::log(a); });
                    break;
                case Op::Log2:
                    prop = spread1([](double a) { return std::log2(a); });
                    break;
                case Op::Erf:
                    prop = spread1([](double a) { return std::erf(a); });
                    break;
                case Op::Pow: {
                    if (ea == 0 && eb == 0) break;
                    double w = 0;
                    for (double xa : {x - ea, x + ea})
                        for (double yb : {y - eb, y + eb})
                            w = std::max(w, std::fabs(lib::pow(std::max(xa, 0.0), yb) - r));
                    prop = std::isnan(w) ? std::numeric_limits<double>::infinity() : w;
                    break;
                }
                case Op::Min:
                case Op::Max:
                    prop = std::fabs(x - y) > ea + eb ? (r == x ? ea : eb) : std::max(ea, eb);
                    break;
                case Op::Lt:
                case Op::Le:
                case Op::Gt:
                case Op::Ge:
                case Op::Eq:
                case Op::Ne:
                    unstable[t][k] = std::fabs(x - y) <= ea + eb && (ea + eb) > 0;
                    break;
                case Op::And:
                case Op::Or:
                    unstable[t][k] = unstable[t][nd.a] || unstable[t][nd.b];
                    break;
                case Op::Not:
                    unstable[t][k] = unstable[t][nd.a];
                    break;
                case Op::Select: {
                    const double ec = E[nd.c];
                    if (unstable[t][nd.a])
                        prop = std::max(eb, ec) + std::fabs(y - v[nd.c]);
                    else
                        prop = x != 0 ? eb : ec;
                    unstable[t][k] = unstable[t][nd.a] || unstable[t][x != 0 ? nd.b : nd.c];
                    break;
                }
                default:
                    break;
            }
            e[t][k] = prop + (nd.is_bool ? 0 : opError(nd, r, y, *tables[t]));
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
            double b = flip ? std::fabs(v[o]) + e[t][o] : (lit ? e[t][o] : 0);
            out->bound[t][lane] = std::isnan(b) ? std::numeric_limits<double>::infinity() : b;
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
