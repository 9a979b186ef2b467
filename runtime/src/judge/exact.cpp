// The exact reference (exact.h): an MPFR number type and the IR interpreter templated on it.
#include "facet/runtime/exact.h"

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "double_double.h"

namespace facet::rt::mp {

/// MPFR keeps caches per thread (constants such as log 2, tables of exp): a thread that ends
/// without freeing them leaks them (LeakSanitizer names them under mpfr_exp_2). Made on a
/// thread's first number, freed as that thread exits. Only with thread-local caches (Debian's
/// MPFR has them); a shared cache stays MPFR's own.
struct ThreadCaches {
    ~ThreadCaches() {
        if (mpfr_buildopt_tls_p()) mpfr_free_cache2(MPFR_FREE_LOCAL_CACHE);
    }
};

/// A multiple-precision real with value semantics; the precision of new values is the
/// thread's current one (Mp::bits). A value of up to kInlineBits keeps its significand in the
/// object (MPFR's custom interface): the interpreter makes a value per operation, and an
/// allocation each was a third of the exact reference's time.
class Mp {
  public:
    static int& bits() {
        thread_local ThreadCaches caches;
        (void)caches;
        thread_local int b = kExactBits;
        return b;
    }
    Mp() { init(bits()); }
    Mp(double d) {  // NOLINT: implicit, as a double converts to it exactly
        init(bits());
        mpfr_set_d(v_, d, MPFR_RNDN);
    }
    Mp(const Mp& o) {
        init(mpfr_get_prec(o.v_));
        mpfr_set(v_, o.v_, MPFR_RNDN);
    }
    Mp(Mp&& o) noexcept : Mp(static_cast<const Mp&>(o)) {}
    Mp& operator=(const Mp& o) {
        if (this != &o) mpfr_set(v_, o.v_, MPFR_RNDN);
        return *this;
    }
    /// Takes the other's precision, as a swap of the two would.
    Mp& operator=(Mp&& o) noexcept {
        if (this == &o) return *this;
        if (mpfr_get_prec(v_) != mpfr_get_prec(o.v_)) {
            release();
            init(mpfr_get_prec(o.v_));
        }
        mpfr_set(v_, o.v_, MPFR_RNDN);
        return *this;
    }
    ~Mp() { release(); }

    double toDouble() const { return mpfr_get_d(v_, MPFR_RNDN); }
    bool isNan() const { return mpfr_nan_p(v_) != 0; }
    mpfr_ptr raw() { return v_; }
    mpfr_srcptr raw() const { return v_; }

    template <int (*F)(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, mpfr_rnd_t)>
    static Mp binary(const Mp& a, const Mp& b) {
        Mp r;
        F(r.v_, a.v_, b.v_, MPFR_RNDN);
        return r;
    }
    template <int (*F)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t)>
    static Mp unary(const Mp& a) {
        Mp r;
        F(r.v_, a.v_, MPFR_RNDN);
        return r;
    }

    friend Mp operator+(const Mp& a, const Mp& b) { return binary<mpfr_add>(a, b); }
    friend Mp operator-(const Mp& a, const Mp& b) { return binary<mpfr_sub>(a, b); }
    friend Mp operator*(const Mp& a, const Mp& b) { return binary<mpfr_mul>(a, b); }
    friend Mp operator/(const Mp& a, const Mp& b) { return binary<mpfr_div>(a, b); }
    friend Mp operator-(const Mp& a) { return unary<mpfr_neg>(a); }
    // IEEE comparisons: false when either is NaN, except !=.
    friend bool operator<(const Mp& a, const Mp& b) { return mpfr_less_p(a.v_, b.v_); }
    friend bool operator<=(const Mp& a, const Mp& b) { return mpfr_lessequal_p(a.v_, b.v_); }
    friend bool operator>(const Mp& a, const Mp& b) { return mpfr_greater_p(a.v_, b.v_); }
    friend bool operator>=(const Mp& a, const Mp& b) { return mpfr_greaterequal_p(a.v_, b.v_); }
    friend bool operator==(const Mp& a, const Mp& b) { return mpfr_equal_p(a.v_, b.v_); }
    friend bool operator!=(const Mp& a, const Mp& b) { return !mpfr_equal_p(a.v_, b.v_); }

  private:
    static constexpr int kInlineLimbs = 2;
    static constexpr mpfr_prec_t kInlineBits = kInlineLimbs * GMP_NUMB_BITS;
    void init(mpfr_prec_t prec) {
        if (prec <= kInlineBits) {
            mpfr_custom_init(limbs_, prec);
            mpfr_custom_init_set(v_, MPFR_ZERO_KIND, 0, prec, limbs_);
        } else {
            mpfr_init2(v_, prec);
        }
    }
    void release() {
        if (mpfr_custom_get_significand(v_) != static_cast<void*>(limbs_)) mpfr_clear(v_);
    }
    mpfr_t v_;
    mp_limb_t limbs_[kInlineLimbs];
};

/// The thread's precision (Mp::bits) set to `b` for a scope, and the one before given back as
/// the scope ends, by whichever return.
class PrecisionScope {
  public:
    explicit PrecisionScope(int b) : saved_(Mp::bits()) { Mp::bits() = b; }
    ~PrecisionScope() { Mp::bits() = saved_; }
    PrecisionScope(const PrecisionScope&) = delete;
    PrecisionScope& operator=(const PrecisionScope&) = delete;

  private:
    int saved_;
};

// The functions evalOpAs finds by argument-dependent lookup: the mathematical functions,
// correctly rounded at the working precision.
inline Mp sqrt(const Mp& x) {
    return Mp::unary<mpfr_sqrt>(x);
}
inline Mp exp(const Mp& x) {
    return Mp::unary<mpfr_exp>(x);
}
inline Mp exp2(const Mp& x) {
    return Mp::unary<mpfr_exp2>(x);
}
inline Mp log(const Mp& x) {
    return Mp::unary<mpfr_log>(x);
}
inline Mp log2(const Mp& x) {
    return Mp::unary<mpfr_log2>(x);
}
inline Mp fabs(const Mp& x) {
    return Mp::unary<mpfr_abs>(x);
}
inline Mp erf(const Mp& x) {
    return Mp::unary<mpfr_erf>(x);
}
inline Mp pow(const Mp& x, const Mp& y) {
    return Mp::binary<mpfr_pow>(x, y);
}

}  // namespace facet::rt::mp

namespace facet::rt::dd {

inline Dd exp(const Dd& x) {
    return expDd(x);
}
inline Dd exp2(const Dd& x) {
    return expDd(x * kLn2);
}
inline Dd log(const Dd& x) {
    return logDd(x);
}
inline Dd log2(const Dd& x) {
    return logDd(x) / kLn2;
}
/// erf in MPFR at 128 bits on the exact value hi + lo (two doubles of |lo| <= ulp(hi) / 2 sum
/// exactly in 107 bits), rounded back to a pair.
inline Dd erf(const Dd& x) {
    const mp::PrecisionScope precision(kExactBits);
    const mp::Mp r = mp::erf(mp::Mp(x.hi()) + mp::Mp(x.lo()));
    const double hi = r.toDouble();
    const double lo = std::isfinite(hi) ? (r - mp::Mp(hi)).toDouble() : 0.0;
    return Dd::raw(hi, lo);
}
/// x^y for x > 0 (lib::pow, the only caller, decides x <= 0 and NaN y): e^(y ln x).
inline Dd pow(const Dd& x, const Dd& y) {
    return expDd(y * logDd(x));
}

}  // namespace facet::rt::dd

namespace std {
template <>
class numeric_limits<facet::rt::dd::Dd> {
  public:
    static constexpr bool is_specialized = true;
    static facet::rt::dd::Dd quiet_NaN() { return std::numeric_limits<double>::quiet_NaN(); }
    static facet::rt::dd::Dd infinity() { return std::numeric_limits<double>::infinity(); }
};
template <>
class numeric_limits<facet::rt::mp::Mp> {
  public:
    static constexpr bool is_specialized = true;
    static facet::rt::mp::Mp quiet_NaN() {
        return facet::rt::mp::Mp(std::numeric_limits<double>::quiet_NaN());
    }
    static facet::rt::mp::Mp infinity() {
        return facet::rt::mp::Mp(std::numeric_limits<double>::infinity());
    }
};
}  // namespace std

// After the Mp declarations: evalOpAs<Mp> resolves lib::pow's and lib::min's operations on
// them.
#include "facet/semantics_generic.h"

namespace facet::rt {

namespace {

using mp::Mp;

/// A value that is 0, not finite or below 2^-900: where a pair of doubles may have lost its low
/// half or underflowed (MPFR's exponent range does not end at double's: exp(-1000) is 0 in a
/// pair, not in MPFR), and where double cannot stand in for the exact value.
bool outsidePairRange(double v) {
    return !(std::fabs(v) >= 0x1p-900) || std::isinf(v);
}

/// Which of an evaluation's values the double-double evaluator may not stand behind (interpret's
/// `doubt`). A value outside the pair range is doubted, as sampleOf always doubted an output
/// there, and so is every value computed from a doubted one (a branch taken on it may be the
/// other branch in MPFR), except a 0 that is exact whatever its operands' last bits are:
/// - a constant, a parameter or an input that is 0 (a record's float, or a direction's 0
///   component, which renormalizing keeps 0);
/// - a bool: a comparison of values neither doubted nor equal (equal pairs may be two roundings
///   of different exact values, Exact.AComparisonOfEqualComputedPairsGoesToMpfr; no library
///   sample the tests take has such a pair), unless both are constants or parameters, which
///   are exact;
/// - 0 · x for a finite x, 0 / x for a finite nonzero x, the sqrt and the erf of 0, pow(0, y),
///   0 + 0, and what min, max, abs, negation and a select pass on;
/// - an output where the horizon rule's guard is not doubted and unlit.
/// A 0 from a cancellation (a − a), an underflow (exp, pow, a product of tiny values) or a log
/// stays doubted. With `doubt` clear for an output 0, MPFR's value there is 0 too: both
/// evaluators then give the same sample (Exact.ExactZerosNeedNoMpfr).
struct Doubt {
    std::vector<uint8_t> node;
    bool out[3] = {false, false, false};
};

template <typename T>
double asDouble(const T& x) {
    return x.toDouble();
}
inline double asDouble(double x) {
    return x;
}
inline double asDouble(float x) {
    return x;
}

/// Node k's doubt, its value and its operands' values and doubts known (Doubt).
template <typename T>
bool doubted(const Function& fn, size_t k, const std::vector<T>& v, const std::vector<uint8_t>& d) {
    const Node& nd = fn.nodes[k];
    const double r = asDouble(v[k]);
    const bool zero = r == 0;
    auto leaf = [&](uint32_t i) {
        const Op op = fn.nodes[i].op;
        return op == Op::Const || op == Op::Param;
    };
    switch (nd.op) {
        case Op::Const:
        case Op::Param:
        case Op::Input:
            return !zero && outsidePairRange(r);
        default:
            break;
    }
    if (nd.op == Op::Select) {
        const bool taken = asDouble(v[nd.a]) != 0;
        return d[nd.a] || d[taken ? nd.b : nd.c];
    }
    if ((nd.a != kNone && d[nd.a]) || (nd.b != kNone && d[nd.b]) || (nd.c != kNone && d[nd.c]))
        return true;
    const double x = nd.a != kNone ? asDouble(v[nd.a]) : 0.0;
    const double y = nd.b != kNone ? asDouble(v[nd.b]) : 0.0;
    if (opIsBool(nd.op)) {  // a comparison, or And, Or, Not of bools not doubted
        const bool compares = nd.op != Op::And && nd.op != Op::Or && nd.op != Op::Not;
        return compares && v[nd.a] == v[nd.b] && !(leaf(nd.a) && leaf(nd.b));
    }
    switch (nd.op) {
        case Op::Min:
        case Op::Max:
        case Op::Abs:
        case Op::Neg:
            return false;  // an operand or its magnitude, neither doubted
        default:
            break;
    }
    if (!zero) return outsidePairRange(r);
    switch (nd.op) {
        case Op::Mul:
            return !((x == 0 && std::isfinite(y)) || (y == 0 && std::isfinite(x)));
        case Op::Div:
            return !(x == 0 && std::isfinite(y) && y != 0);
        case Op::Sqrt:
        case Op::Erf:
        case Op::Pow:
            return x != 0;
        case Op::Add:
        case Op::Sub:
            return !(x == 0 && y == 0);
        default:
            return true;
    }
}

/// Every node's value on a record (record[i] as T), the horizon rule applied to the outputs;
/// with `doubt`, which values the double-double evaluator may not stand behind (Doubt).
template <typename T>
void interpret(const Function& fn, const RecordLayout& layout, const T* record,
               std::vector<T>* values, T out[3], Doubt* doubt = nullptr) {
    std::vector<T>& v = *values;
    v.resize(fn.nodes.size());
    if (doubt) doubt->node.resize(fn.nodes.size());
    const T zero(0.0);
    for (size_t k = 0; k < fn.nodes.size(); ++k) {
        const Node& nd = fn.nodes[k];
        switch (nd.op) {
            case Op::Const:
                v[k] = T(nd.value);
                break;
            case Op::Param:
                v[k] = record[layout.paramLane(nd.index)];
                if (nd.is_bool) v[k] = T(v[k] != zero ? 1.0 : 0.0);
                break;
            case Op::Input:
                v[k] = record[nd.index];
                break;
            default:
                v[k] = evalOpAs<T>(nd.op, nd.a != kNone ? v[nd.a] : zero,
                                   nd.b != kNone ? v[nd.b] : zero, nd.c != kNone ? v[nd.c] : zero);
        }
        if (doubt) doubt->node[k] = doubted(fn, k, v, doubt->node);
    }
    const bool lit = fn.guard == kNone || v[fn.guard] != zero;
    for (size_t lane = 0; lane < 3; ++lane) {
        const size_t o = std::min(lane, fn.outputs.size() - 1);
        out[lane] = lit ? v[fn.outputs[o]] : zero;
        if (doubt)
            doubt->out[lane] =
                (fn.guard != kNone && doubt->node[fn.guard]) || (lit && doubt->node[fn.outputs[o]]);
    }
}

/// An exact value rounded to double, a 0 as +0: a real 0 has no sign, and the sign that each
/// arithmetic's rules give a 0 (MPFR's IEEE rules; a pair's hi + lo, where -0 + 0 is +0) is
/// not the model's. Every consumer reads |value| and differences (accuracy.cpp).
double unsignedZero(double x) {
    return x == 0 ? 0.0 : x;
}

/// The evaluator over number type T: Mp (MPFR at `bits`) or dd::Dd (double-double).
template <typename T>
struct Eval {
    const Function& fn;
    RecordLayout layout;
    int bits;
    std::vector<T> values, record, work;
    std::vector<bool> perturbable;  // record floats that kappa perturbs
    std::vector<double> kappa_record, kappa_work, kappa_values;  // kappa's evaluations in double
    FacetBatchF64 compiled = nullptr;  // the function compiled (setCompiledDouble), or null
    Doubt doubt;                       // the last run's, where run was given it
    // kappaInDouble's records in columns for `compiled`, and its results.
    std::vector<std::vector<double>> batch_in;
    std::vector<double> batch_out[3];

    Eval(const Function& f, int b) : fn(f), layout(RecordLayout::of(f)), bits(b) {
        perturbable.assign(layout.floats, true);
        for (size_t p = 0; p < fn.params.size(); ++p)
            if (fn.params[p].type == Type::Bool) perturbable[layout.offset[p]] = false;
    }

    /// Loads `rec` (as given) into `record`, renormalizing the directions for Intended.
    template <typename R>
    void load(const R* rec) {
        record.resize(layout.floats);
        for (uint32_t i = 0; i < layout.floats; ++i) record[i] = T(static_cast<double>(rec[i]));
    }
    static bool isNaN(const T& x) { return x.isNan(); }
    static bool isNaN(double x) { return std::isnan(x); }

    /// Renormalizes the record's directions (Intended), in T or in double.
    template <typename U>
    static void normalize(std::vector<U>* r) {
        using std::sqrt;
        for (uint32_t g = 0; g < kGeomFloats; g += 3) {
            U len = sqrt((*r)[g] * (*r)[g] + (*r)[g + 1] * (*r)[g + 1] + (*r)[g + 2] * (*r)[g + 2]);
            if (len == U(0.0) || isNaN(len)) continue;  // a zero vector stays as it is
            for (int c = 0; c < 3; ++c) (*r)[g + c] = (*r)[g + c] / len;
        }
    }
    /// f on `r` in double, the directions renormalized (Intended): kappa's perturbed values.
    void runDouble(const std::vector<double>& r, double out[3]) {
        kappa_work = r;
        normalize(&kappa_work);
        interpret<double>(fn, layout, kappa_work.data(), &kappa_values, out);
    }
    /// f on `r`; with `d`, the outputs' doubts too (Doubt).
    void run(const std::vector<T>& r, ExactMode mode, T out[3], Doubt* d = nullptr) {
        if (mode == ExactMode::Intended) {
            work = r;
            normalize(&work);
            interpret<T>(fn, layout, work.data(), &values, out, d);
        } else {
            interpret<T>(fn, layout, r.data(), &values, out, d);
        }
    }
    /// Whether the lanes `v` of a run whose outputs' doubts are `d` are values this evaluator
    /// stands behind: in the pair range, or a 0 not doubted (Doubt).
    static bool vouched(const T v[3], const Doubt& d) {
        for (int c = 0; c < 3; ++c) {
            const double x = v[c].toDouble();
            if (outsidePairRange(x) && !(x == 0 && !d.out[c])) return false;
        }
        return true;
    }

    /// The lanes' values; with `check`, false (and `out` unspecified) where they are not
    /// vouched for.
    template <typename R>
    bool valueOf(const R* rec, ExactMode mode, double out[3], bool check = false) {
        const mp::PrecisionScope precision(bits);
        load(rec);
        T r[3];
        run(record, mode, r, check ? &doubt : nullptr);
        for (int c = 0; c < 3; ++c) out[c] = unsignedZero(r[c].toDouble());
        return !check || vouched(r, doubt);
    }

    /// kappa[c] += the sum over the perturbable record floats of the larger side's
    /// |f(x_i (1 ± h)) − f(x)| / (|f| h), f evaluated over U by `eval` (false: give up) from
    /// `center`, the unperturbed value over U; |f| and whether it is 0 from `f`, in T.
    template <typename U, typename EvalFn>
    bool kappaBy(const std::vector<U>& rec, const U center[3], const T f[3], EvalFn eval,
                 double kappa[3]) {
        const U h(8 * kFloatUnitRoundoff);
        std::vector<U> pert = rec;
        for (uint32_t i = 0; i < layout.floats; ++i) {
            if (!perturbable[i] || rec[i] == U(0.0)) continue;  // exact in float
            if (i >= RecordLayout::kT && i < RecordLayout::kT + 3 && !layout.reads_tangent)
                continue;
            double worst[3] = {0, 0, 0};
            for (int sign : {1, -1}) {
                pert[i] = sign > 0 ? rec[i] + rec[i] * h : rec[i] - rec[i] * h;
                U fp[3];
                if (!eval(pert, fp)) return false;
                for (int c = 0; c < 3; ++c) {
                    const U d = fabs(fp[c] - center[c]);
                    if (d == U(0.0)) continue;
                    // The quotient in T: an MPFR f may lie below double's range.
                    worst[c] = f[c] == T(0.0) || isNaN(d)
                                   ? std::numeric_limits<double>::infinity()
                                   : std::max(worst[c], (T(d) / (fabs(f[c]) * T(h))).toDouble());
                }
            }
            pert[i] = rec[i];
            for (int c = 0; c < 3; ++c) kappa[c] += worst[c];
        }
        return true;
    }

    /// kappaBy in double, if double can (see sampleOf): false where the double value of the
    /// sample is not within 2^-46 of T's `f` relatively (cancellation), where f is 0, or f or
    /// a perturbed value is below 2^-900 and not 0, or not finite (MPFR's exponent range is
    /// wider than double's). Measured over the library at 1M samples against kappa in T
    /// throughout: kappa · u moved by at most 1.8e-15 absolute and 1.5e-8 relative.
    bool kappaInDouble(const T f[3], double kappa[3]) {
        auto in_range = [](double v) { return v == 0 || std::fabs(v) >= 0x1p-900; };
        // outsidePairRange takes f = 0 too: kappa is then 0 or +Inf by whether a perturbed
        // value is 0, which a double that underflows cannot tell. Tested before the double
        // evaluation, which such an f does not need.
        for (int c = 0; c < 3; ++c)
            if (outsidePairRange(f[c].toDouble())) return false;
        std::vector<double>& rec = kappa_record;
        rec.resize(layout.floats);
        for (uint32_t i = 0; i < layout.floats; ++i) rec[i] = record[i].toDouble();
        double fd[3];
        runDouble(rec, fd);
        for (int c = 0; c < 3; ++c) {
            const double t = f[c].toDouble();
            if (!(std::fabs(fd[c] - t) <= 0x1p-46 * std::fabs(t))) return false;
        }
        if (!compiled)
            return kappaBy<double>(
                rec, fd, f,
                [&](const std::vector<double>& r, double out[3]) {
                    runDouble(r, out);
                    return in_range(out[0]) && in_range(out[1]) && in_range(out[2]);
                },
                kappa);
        // Compiled: kappaBy once to collect its perturbed records (each renormalized as
        // runDouble does; it is given the centre's values, and its result is dropped), one batch
        // over all of them, and kappaBy again, given the batch's values in the order it asks for
        // them.
        const size_t floats = layout.floats;
        batch_in.resize(floats);
        for (auto& col : batch_in) col.clear();
        double ignored[3] = {0, 0, 0};
        kappaBy<double>(
            rec, fd, f,
            [&](const std::vector<double>& r, double out[3]) {
                kappa_work = r;
                normalize(&kappa_work);
                for (size_t c = 0; c < floats; ++c) batch_in[c].push_back(kappa_work[c]);
                for (int c = 0; c < 3; ++c) out[c] = fd[c];  // no difference: nothing to divide
                return true;
            },
            ignored);
        const size_t m = floats == 0 ? 0 : batch_in[0].size();
        std::vector<const double*> in(floats);
        for (size_t c = 0; c < floats; ++c) in[c] = batch_in[c].data();
        for (auto& o : batch_out) o.resize(m);
        double* outs[3] = {batch_out[0].data(), batch_out[1].data(), batch_out[2].data()};
        if (m > 0) compiled(m, in.data(), outs);
        size_t next = 0;
        return kappaBy<double>(
            rec, fd, f,
            [&](const std::vector<double>&, double out[3]) {
                for (int c = 0; c < 3; ++c) out[c] = batch_out[c][next];
                ++next;
                return in_range(out[0]) && in_range(out[1]) && in_range(out[2]);
            },
            kappa);
    }

    /// Value, AsGiven value and kappa (its perturbed values in double where double can, if
    /// `kappa_in_double`); with `check`, false (and `out` unspecified) where the values or a
    /// perturbed value kappa needs are not vouched for (Doubt): the double-double evaluator's
    /// samples that MPFR must evaluate instead.
    template <typename R>
    bool sampleOf(const R* rec, bool kappa_in_double, ExactSample* out, bool check = false) {
        const mp::PrecisionScope precision(bits);
        load(rec);
        ExactSample& s = *out;
        T f[3], g[3];
        Doubt* d = check ? &doubt : nullptr;
        // A run not vouched for ends the sample here: MPFR evaluates it again, whole.
        run(record, ExactMode::AsGiven, g, d);
        if (check && !vouched(g, doubt)) return false;
        run(record, ExactMode::Intended, f, d);
        if (check && !vouched(f, doubt)) return false;
        for (int c = 0; c < 3; ++c) {
            s.as_given[c] = unsignedZero(g[c].toDouble());
            s.value[c] = unsignedZero(f[c].toDouble());
        }
        // kappa from perturbations of the size of float's own rounding: x_i -> x_i (1 ± h),
        // h = 8 u, u = 2^-24, one record float at a time; kappa_i = max |f' - f| / (|f| u). At that
        // step a branch (the horizon rule, a select) within the inputs' rounding of flipping shows
        // as kappa · u ~ 1, and a flat extremum (D at the mirror) by its second order, which an
        // infinitesimal step would miss; where f is smooth it is the derivative's kappa.
        // The step is 8 u, divided back out: the rounding of the components of L and V moves
        // L + V (and so H) together, up to several single roundings at once, and a flip of a
        // branch (H's sign against V at L ≈ −V) must show at the size the inputs' rounding
        // reaches, not only at one component's.
        // The perturbed values, and the unperturbed one they are taken from, are evaluated in
        // double where double can: kappa is a quotient of differences at the scale h = 2^-21,
        // and double's 53 bits leave it about 32 where the evaluation loses no more than a few
        // bits to cancellation, while the value itself, the denominator, stays in T. The perturbed
        // records are exact in double (a float times 1 ± 2^-21 takes 45 bits), and a function that
        // does not read a float gives d = 0 exactly, as in T. Double-double or MPFR for each of the
        // ~30 perturbed values per sample was nine tenths of the exact reference's time. In T where
        // double cannot (kappaInDouble: a centre off T's by more than 2^-46, or a value near
        // underflow).
        // Where f is 0 (a vouched-for 0, with `check`), kappa is 0 or +Inf by whether a
        // perturbed value is 0, so each such value must be vouched for too.
        double kappa[3] = {0, 0, 0};
        if (!kappa_in_double || !kappaInDouble(f, kappa)) {
            for (int c = 0; c < 3; ++c) kappa[c] = 0;
            const bool kept = kappaBy<T>(
                record, f, f,
                [&](const std::vector<T>& r, T out[3]) {
                    run(r, ExactMode::Intended, out, d);
                    for (int c = 0; c < 3 && check; ++c)
                        if (f[c] == T(0.0) && doubt.out[c]) return false;
                    return true;
                },
                kappa);
            if (!kept) return false;
        }
        for (int c = 0; c < 3; ++c) s.kappa[c] = kappa[c];
        return true;
    }
};

}  // namespace

struct ExactEvaluator::Impl {
    Impl(const Function& f, int b, ExactArithmetic arith) : fn(f), bits(b) {
        if (arith == ExactArithmetic::DoubleDouble)
            dd = std::make_unique<Eval<dd::Dd>>(fn, bits);
        else
            mp = std::make_unique<Eval<Mp>>(fn, bits);
    }
    const RecordLayout& layout() const { return dd ? dd->layout : mp->layout; }
    Eval<Mp>& oracle() {
        if (!mp) {
            mp = std::make_unique<Eval<Mp>>(fn, bits);
            mp->compiled = compiled;
        }
        return *mp;
    }
    /// The double-double evaluator's sample where it vouches for it, else the oracle's.
    template <typename R>
    ExactSample sample(const R* record) {
        ExactSample s;
        if (dd && dd->sampleOf(record, kappa_in_double, &s, true)) return s;
        ++oracle_samples;
        oracle().sampleOf(record, kappa_in_double, &s);
        return s;
    }
    template <typename R>
    void value(const R* record, ExactMode mode, double out[3]) {
        if (!dd) {
            mp->valueOf(record, mode, out);
            return;
        }
        if (!dd->valueOf(record, mode, out, true)) oracle().valueOf(record, mode, out);
    }
    const Function& fn;
    int bits;
    bool kappa_in_double = true;
    size_t oracle_samples = 0;  // samples the double-double evaluator left to MPFR
    FacetBatchF64 compiled = nullptr;
    std::unique_ptr<Eval<Mp>> mp;
    std::unique_ptr<Eval<dd::Dd>> dd;
};

ExactEvaluator::ExactEvaluator(const Function& fn, int bits, ExactArithmetic arith)
    : impl_(std::make_unique<Impl>(fn, bits, arith)) {}
ExactEvaluator::~ExactEvaluator() = default;

const RecordLayout& ExactEvaluator::layout() const {
    return impl_->layout();
}

void ExactEvaluator::value(const double* record, ExactMode mode, double out[3]) {
    impl_->value(record, mode, out);
}
void ExactEvaluator::value(const float* record, ExactMode mode, double out[3]) {
    impl_->value(record, mode, out);
}
ExactSample ExactEvaluator::sample(const float* record) {
    return impl_->sample(record);
}
ExactSample ExactEvaluator::sample(const double* record) {
    return impl_->sample(record);
}
size_t ExactEvaluator::oracleSamples() const {
    return impl_->oracle_samples;
}
void ExactEvaluator::setKappaInDouble(bool on) {
    impl_->kappa_in_double = on;
}
void ExactEvaluator::setCompiledDouble(FacetBatchF64 batch) {
    impl_->compiled = batch;
    if (impl_->dd) impl_->dd->compiled = batch;
    if (impl_->mp) impl_->mp->compiled = batch;
}

void evaluateF32(const Function& fn, const float* record, float out[3]) {
    const RecordLayout layout = RecordLayout::of(fn);
    std::vector<float> values;
    interpret<float>(fn, layout, record, &values, out);
}

}  // namespace facet::rt
