// The accuracy rewrites (passes.h, rewriteForAccuracy): expressions that lose more in float than
// their inputs force, rewritten into equal ones that do not, in the manner of Herbie
// (Panchekha et al. 2015, "Automatically Improving Accuracy for Floating Point Expressions").
// Each rule states its identity and the domain it holds on; each uses only + - * / sqrt and
// comparisons and selects, which every target rounds the same way, so lavapipe and the CPU
// still agree bit for bit where they did. docs/ACCURACY.md has the measured gains.
#include <cmath>
#include <vector>

#include "facet/passes.h"
#include "facet/semantics.h"

namespace facet {

AccuracyRewrites& defaultAccuracyRewrites() {
    static AccuracyRewrites r;
    return r;
}

namespace {

struct Vec3 {
    uint32_t c[3];
};

class Rewriter {
  public:
    Rewriter(const Function& fn, const AccuracyRewrites& rules) : fn_(fn), rules_(rules) {}

    Function run() {
        Function out = fn_;
        out.nodes.clear();
        out.outputs.clear();
        Builder b(out, false, false);
        map_.assign(fn_.nodes.size(), kNone);
        const bool whole_fn_unrewritten =
            !fn_.traits.unrewritten_of.empty() || !fn_.traits.unguarded_of.empty();
        for (size_t i = 0; i < fn_.nodes.size(); ++i) {
            const Node& n = fn_.nodes[i];
            b.origin = n.origin;
            // A rule's new nodes are unnamed; its result takes the node's name (unless it is
            // a node that has one already).
            uint32_t r = kNone;
            if (!whole_fn_unrewritten && !unrewrittenOrigin(n.origin)) r = rewrite(b, n);
            if (r == kNone) {
                b.name = n.name;
                r = copy(b, n);
                b.name.clear();
            } else if (!n.name.empty() && b.fn().nodes[r].name.empty()) {
                b.fn().nodes[r].name = n.name;
            }
            map_[i] = r;
        }
        for (uint32_t o : fn_.outputs) out.outputs.push_back(map_[o]);
        out.guard = fn_.guard == kNone ? kNone : map_[fn_.guard];
        return out;
    }

  private:
    const Node& at(uint32_t i) const { return fn_.nodes[i]; }
    bool isConst(uint32_t i, double v) const { return at(i).op == Op::Const && at(i).value == v; }

    bool unrewrittenOrigin(const std::string& term) const {
        for (const Origin& o : fn_.origins)
            if (o.term == term) return o.unrewritten;
        return false;
    }

    uint32_t copy(Builder& b, const Node& n) {
        Node c = n;
        if (c.a != kNone) c.a = map_[c.a];
        if (c.b != kNone) c.b = map_[c.b];
        if (c.c != kNone) c.c = map_[c.c];
        c.name.clear();
        return b.add(c);
    }

    /// x·x' + y·y' + z·z' as the lowering builds a dot product: ((ax bx) + (ay by)) + az bz.
    bool matchDot(uint32_t i, Vec3* a, Vec3* v) const {
        const Node& s = at(i);
        if (s.op != Op::Add) return false;
        const Node& s1 = at(s.a);
        if (s1.op != Op::Add) return false;
        const uint32_t m[3] = {s1.a, s1.b, s.b};
        for (int k = 0; k < 3; ++k) {
            if (at(m[k]).op != Op::Mul) return false;
            a->c[k] = at(m[k]).a;
            v->c[k] = at(m[k]).b;
        }
        return true;
    }

    /// A unit vector by construction: a geometric input (N, L, V, T are unit by the language's
    /// contract), normalize(x) = x / sqrt(dot(x, x)), or a reflection 2 (a·b) a − b of unit a, b
    /// (R = reflect(L, N): |R|² = 4 (a·b)² − 4 (a·b)² + 1).
    bool isUnit(const Vec3& v) const {
        if (isReflection(v)) return true;
        bool input = true;
        for (int k = 0; k < 3; ++k) {
            const Node& n = at(v.c[k]);
            input = input && n.op == Op::Input && n.index % 3 == static_cast<uint32_t>(k) &&
                    n.index / 3 == at(v.c[0]).index / 3 && n.index / 3 <= 3;
        }
        if (input) return true;
        uint32_t len = kNone;
        Vec3 x;
        for (int k = 0; k < 3; ++k) {
            const Node& n = at(v.c[k]);
            if (n.op != Op::Div || (len != kNone && n.b != len)) return false;
            len = n.b;
            x.c[k] = n.a;
        }
        if (at(len).op != Op::Sqrt) return false;
        Vec3 p, q;
        if (!matchDot(at(len).a, &p, &q)) return false;
        for (int k = 0; k < 3; ++k)
            if (p.c[k] != x.c[k] || q.c[k] != x.c[k]) return false;
        return true;
    }

    /// v = 2 (a·b) a − b, componentwise (t · a_k) − b_k with one t = 2 · dot(a, b), a and b unit.
    bool isReflection(const Vec3& v) const {
        Vec3 a, r;
        uint32_t t = kNone;
        for (int k = 0; k < 3; ++k) {
            const Node& d = at(v.c[k]);
            if (d.op != Op::Sub || at(d.a).op != Op::Mul) return false;
            const Node& m = at(d.a);
            if (t != kNone && m.a != t) return false;
            t = m.a;
            a.c[k] = m.b;
            r.c[k] = d.b;
        }
        const Node& tn = at(t);
        if (tn.op != Op::Mul || !isConst(tn.a, 2.0)) return false;
        Vec3 p, q;
        if (!matchDot(tn.b, &p, &q)) return false;
        auto same = [](const Vec3& x, const Vec3& y) {
            return x.c[0] == y.c[0] && x.c[1] == y.c[1] && x.c[2] == y.c[2];
        };
        const bool pair = (same(p, a) && same(q, r)) || (same(p, r) && same(q, a));
        return pair && !same(a, r) && isUnit(a) && isUnit(r);
    }

    /// c = dot(a, b) of unit vectors, bare or clamped below at a constant lo in [0, 1) and
    /// optionally above at 1: clamp(dot, lo, 1) or max(dot, lo).
    bool matchUnitCosine(uint32_t i, Vec3* a, Vec3* v, uint32_t* dot, double* lo) const {
        *lo = std::nan("");
        uint32_t d = i;
        if (at(d).op == Op::Min && isConst(at(d).b, 1.0)) d = at(d).a;
        if (at(d).op == Op::Max && (at(at(d).b).op == Op::Const || at(at(d).a).op == Op::Const)) {
            const bool first = at(at(d).a).op == Op::Const;  // max(lo, dot), as terms write it
            *lo = at(first ? at(d).a : at(d).b).value;
            if (!(*lo >= 0 && *lo < 1)) return false;
            d = first ? at(d).b : at(d).a;
        } else if (d != i) {
            return false;  // min(dot, 1) alone: not a form the library writes
        }
        *dot = d;
        return matchDot(d, a, v) && isUnit(*a) && isUnit(*v);
    }

    /// Rule lagrange: 1 − dot(a, b)² = |a × b|² for unit a, b (Lagrange's identity
    /// |a|²|b|² = (a·b)² + |a × b|²). Near a·b = ±1 the left side cancels: a float cosine is
    /// rounded to ~6e-8 and 1 − c² keeps only that; the right side is a sum of squares, each
    /// correct to a few ulps, so 1 − NoH² at NoH → 1 (GGX and Beckmann D near the mirror
    /// direction, tan² in Smith Λ) is kept to relative accuracy. Domain: a, b unit (inputs or
    /// normalized); with c = clamp(a·b, lo, 1) or max(a·b, lo), 0 <= lo < 1, the form is
    /// a·b > lo ? |a × b|² : 1 − lo² (where a·b > 1 from rounding, 1 − c² is 0 and |a × b|²
    /// the tiny true value; where a·b is NaN, the comparison is false and the result the
    /// clamped form's 1 − lo², as before). Also c² − 1 = −|a × b|².
    uint32_t lagrange(Builder& b, const Node& n) {
        if (n.op != Op::Sub) return kNone;
        uint32_t sq;
        bool negate;
        if (isConst(n.a, 1.0) && at(n.b).op == Op::Mul)
            sq = n.b, negate = false;
        else if (isConst(n.b, 1.0) && at(n.a).op == Op::Mul)
            sq = n.a, negate = true;
        else
            return kNone;
        if (at(sq).a != at(sq).b) return kNone;
        const uint32_t s = oneMinusSquare(b, at(sq).a);
        if (s == kNone) return kNone;
        return negate ? b.op(Op::Neg, s) : s;
    }

    /// |a × b|² built in b from the mapped components of a and v.
    uint32_t crossSquared(Builder& b, const Vec3& a, const Vec3& v) {
        // a × b = (ay bz − az by, az bx − ax bz, ax by − ay bx), as the lowering's cross().
        auto comp = [&](int i, int j) {
            return b.op(Op::Sub, b.op(Op::Mul, map_[a.c[i]], map_[v.c[j]]),
                        b.op(Op::Mul, map_[a.c[j]], map_[v.c[i]]));
        };
        const uint32_t cx = comp(1, 2), cy = comp(2, 0), cz = comp(0, 1);
        return b.op(Op::Add, b.op(Op::Add, b.op(Op::Mul, cx, cx), b.op(Op::Mul, cy, cy)),
                    b.op(Op::Mul, cz, cz));
    }

    /// 1 − c² as |a × b|² for the unit cosine c (node of the source function), built in b
    /// from the mapped operands; kNone (and nothing built) when c is not one.
    uint32_t oneMinusSquare(Builder& b, uint32_t c) {
        Vec3 a, v;
        uint32_t dot;
        double lo;
        if (!matchUnitCosine(c, &a, &v, &dot, &lo)) return kNone;
        uint32_t s = crossSquared(b, a, v);
        if (!std::isnan(lo)) {
            const Precision p = fn_.precision;
            const double rest = evalOp(p, Op::Sub, 1.0, evalOp(p, Op::Mul, lo, lo));
            s = b.op(Op::Select, b.op(Op::Gt, map_[dot], b.constant(lo)), s, b.constant(rest));
        }
        return s;
    }

    /// Rule split_square: (s − 1)·c² + 1 = s·c² + (1 − c²), then 1 − c² = |a × b|² (rule
    /// lagrange) for the unit cosine c. GGX's denominator as engines write it (Walter et al.
    /// 2007, eq. 33, expanded: NoH² (α² − 1) + 1): at small α and NoH → 1 the left side is
    /// the difference of two numbers near 1, so it keeps only the ~6e-8 rounding of the float
    /// cosine against a true value ~α² (at α = 1e-3, 1e-6: 6 % off); the right side is a sum
    /// of two non-negative terms (for s >= 0) each correct to a few ulps. Matched: 1 + (s − 1)·c²
    /// and 1 − (1 − s)·c², in either operand order, c² as c·c or (s − 1)·c·c. Domain: c a
    /// unit cosine (as lagrange); s any (the identity is exact algebra). Applied only with
    /// lagrange on: without it the split form cancels in 1 − c² just the same.
    uint32_t splitSquare(Builder& b, const Node& n) {
        uint32_t prod;
        bool minus;  // 1 − (1 − s)·c²
        if (n.op == Op::Add && isConst(n.b, 1.0))
            prod = n.a, minus = false;
        else if (n.op == Op::Add && isConst(n.a, 1.0))
            prod = n.b, minus = false;
        else if (n.op == Op::Sub && isConst(n.a, 1.0))
            prod = n.b, minus = true;
        else
            return kNone;
        if (at(prod).op != Op::Mul) return kNone;
        // The factor (s − 1) or (1 − s), and the cosine c with c² written c·c beside it or
        // as ((s − 1)·c)·c.
        auto factorOf = [&](uint32_t f, uint32_t* s) {
            const Node& d = at(f);
            if (d.op != Op::Sub) return false;
            if (!minus && isConst(d.b, 1.0)) return *s = d.a, true;
            if (minus && isConst(d.a, 1.0)) return *s = d.b, true;
            return false;
        };
        uint32_t s = kNone, c = kNone, sq = kNone;
        const Node& p = at(prod);
        for (int k = 0; k < 2 && c == kNone; ++k) {
            const uint32_t f = k == 0 ? p.a : p.b, g = k == 0 ? p.b : p.a;
            if (factorOf(f, &s) && at(g).op == Op::Mul && at(g).a == at(g).b) {
                c = at(g).a, sq = g;  // (s − 1)·(c·c)
            } else if (at(f).op == Op::Mul && at(f).b == g && factorOf(at(f).a, &s)) {
                c = g;  // ((s − 1)·c)·c
            }
        }
        if (c == kNone) return kNone;
        const uint32_t rest = oneMinusSquare(b, c);
        if (rest == kNone) return kNone;
        const uint32_t c2 = sq != kNone ? map_[sq] : b.op(Op::Mul, map_[c], map_[c]);
        return b.op(Op::Add, b.op(Op::Mul, map_[s], c2), rest);
    }

    /// Rule sqrt1pm1: sqrt(1 + x) − 1 = x / (sqrt(1 + x) + 1) (multiplied and divided by the
    /// conjugate). For small |x| the left side cancels (below x = 2^-24 it is 0 in float); the
    /// right side does not: Smith Λ of GGX, (sqrt(1 + α² tan²θ) − 1) / 2, at small α or near
    /// normal incidence. Domain: x >= −1 and finite (below −1 both sides are NaN). At x = +Inf
    /// (tan²θ of a cosine 0) the right side is Inf / Inf = NaN where the left is Inf, so the
    /// form is x < 2^64 ? x / (sqrt(1 + x) + 1) : sqrt(1 + x) − 1 (at x >= 2^64 the left
    /// side does not cancel; NaN x takes the left side, NaN either way).
    uint32_t sqrt1pm1(Builder& b, const Node& n) {
        if (n.op != Op::Sub || !isConst(n.b, 1.0) || at(n.a).op != Op::Sqrt) return kNone;
        const uint32_t sum = at(n.a).a;
        if (at(sum).op != Op::Add) return kNone;
        uint32_t x;
        if (isConst(at(sum).a, 1.0))
            x = at(sum).b;
        else if (isConst(at(sum).b, 1.0))
            x = at(sum).a;
        else
            return kNone;
        const uint32_t root = map_[n.a];
        const uint32_t one = b.constant(1.0);
        const uint32_t conj = b.op(Op::Div, map_[x], b.op(Op::Add, root, one));
        const uint32_t plain = b.op(Op::Sub, root, one);
        return b.op(Op::Select, b.op(Op::Lt, map_[x], b.constant(0x1p64)), conj, plain);
    }

    /// Rule expm1: 1 − exp(y) = −expm1(y) and exp(y) − 1 = expm1(y), with expm1(y) =
    /// y (1 + y/2 + y²/6 + ... + y⁹/10!) where |y| < 2^-4, as written elsewhere. Near y = 0 the
    /// left sides cancel: exp(y) rounds to ~6e-8 absolute near 1, so in float 1 − exp(−x) is
    /// off by ~6e-8 / x (0 below x = 2^-25), where the series keeps y's own accuracy (a few
    /// ulps). The cut terms are below y^10/11! < 2.3e-20 of the sum: nothing in double either.
    /// Domain: y any (NaN takes the written form, NaN either way). Late run only: the fallback
    /// is its own pattern.
    uint32_t expm1(Builder& b, const Node& n) {
        if (n.op != Op::Sub) return kNone;
        bool negate;
        uint32_t e;
        if (isConst(n.a, 1.0) && at(n.b).op == Op::Exp)
            negate = true, e = n.b;
        else if (isConst(n.b, 1.0) && at(n.a).op == Op::Exp)
            negate = false, e = n.a;
        else
            return kNone;
        auto k = [&](double x) { return b.constant(x); };
        const uint32_t y = map_[at(e).a];
        // Horner from the last term: 1/9! + y/10!, then 1/8! + y (...), ..., 1 + y (...).
        double fact = 1;
        std::vector<double> inv(11);  // inv[j] = 1/j!
        for (int j = 0; j <= 10; ++j) {
            if (j > 0) fact *= j;
            inv[j] = 1 / fact;
        }
        uint32_t poly = b.op(Op::Add, k(inv[9]), b.op(Op::Mul, y, k(inv[10])));
        for (int j = 8; j >= 1; --j) poly = b.op(Op::Add, k(inv[j]), b.op(Op::Mul, y, poly));
        uint32_t series = b.op(Op::Mul, y, poly);
        if (negate) series = b.op(Op::Neg, series);
        const uint32_t plain = b.op(Op::Sub, map_[n.a], map_[n.b]);
        return b.op(Op::Select, b.op(Op::Lt, b.op(Op::Abs, y), k(0x1p-4)), series, plain);
    }

    /// log(1 − s) = 2 atanh(z), z = s / (s − 2) (so that (1 + z) / (1 − z) = 1 − s), with
    /// atanh(z) = z (1 + z²/3 + z⁴/5 + ... + z¹⁰/11) + O(z¹³), for |s| < 2^-4 (pow_cosine's
    /// and pow_one_minus' range), built in b. There |z| < 2^-4 / (2 − 2^-4) < 0.0323, z² <
    /// 1.05e-3, and the cut terms are below z¹²/13 < 1e-19 of the sum: nothing in double
    /// either. In float z carries s's error and two roundings, and the sum one more: the log
    /// is as accurate as s itself, sixteen times further from s = 0 than the plain series
    /// −Σ s^k/k to k = 7 was at the same accuracy (it reached 2^-8).
    uint32_t logOneMinusSeries(Builder& b, uint32_t s) {
        auto k = [&](double x) { return b.constant(x); };
        const uint32_t z = b.op(Op::Div, s, b.op(Op::Sub, s, k(2.0)));
        const uint32_t z2 = b.op(Op::Mul, z, z);
        // Horner from the last term: 1/9 + z²/11, then 1/7 + z² (...), ..., 1 + z² (...).
        uint32_t poly = b.op(Op::Add, k(1.0 / 9), b.op(Op::Mul, z2, k(1.0 / 11)));
        for (int j = 7; j >= 1; j -= 2) poly = b.op(Op::Add, k(1.0 / j), b.op(Op::Mul, z2, poly));
        return b.op(Op::Mul, b.op(Op::Mul, k(2.0), z), poly);
    }

    /// Rule pow_one_minus: (1 − d)^n = exp(n · log(1 − d)), with log(1 − d) by its series where
    /// |d| < 2^-4; pow(1 − d, n) as written elsewhere. Matched: pow(1 − d, n) and pow(max(lo,
    /// 1 − d), n), lo a constant in [0, 0.9] (then 1 − d > 1 − 2^-4 > lo wherever the series
    /// applies). 1 − d rounds to an absolute ~6e-8 near 1, which pow multiplies by n (at n =
    /// 10^3..10^4, 1e-4..1e-3); the series keeps d's own accuracy, so the rule gains where d is
    /// computed well: a term that writes its base as 1 − (a small, accurate quantity), as the
    /// Heidrich-Seidel lobe does. Where d cancels itself the two forms are as accurate. Domain:
    /// n finite. Late run only, as pow_cosine (its fallback is its own pattern; integer powers
    /// must be multiplications first).
    uint32_t powOneMinus(Builder& b, const Node& n) {
        if (n.op != Op::Pow) return kNone;
        uint32_t base = n.a;
        if (at(base).op == Op::Max) {
            const bool first = at(at(base).a).op == Op::Const;
            const uint32_t lo = first ? at(base).a : at(base).b;
            if (at(lo).op != Op::Const || !(at(lo).value >= 0 && at(lo).value <= 0.9)) return kNone;
            base = first ? at(base).b : at(base).a;
        }
        if (at(base).op != Op::Sub || !isConst(at(base).a, 1.0)) return kNone;
        const uint32_t d = map_[at(base).b];
        const uint32_t series = b.op(Op::Exp, b.op(Op::Mul, map_[n.b], logOneMinusSeries(b, d)));
        const uint32_t plain = b.op(Op::Pow, map_[n.a], map_[n.b]);
        const uint32_t below =
            b.op(Op::Select, b.op(Op::Gt, d, b.constant(-0x1p-4)), series, plain);
        return b.op(Op::Select, b.op(Op::Lt, d, b.constant(0x1p-4)), below, plain);
    }

    /// Rule pow_cosine: c^n = (c²)^(n/2) = exp((n/2) · log(1 − s)), s = |a × b|² (Lagrange's
    /// identity, as lagrange), for the unit cosine c = a·b > 0, with log(1 − s) by
    /// logOneMinusSeries where s < 2^-4. A float cosine near 1 is known only to its rounding,
    /// ~6e-8, and c^n multiplies that by n: near the peak of a cosine-power lobe at n =
    /// 10^3..10^4 (Blinn-Phong, Phong) the result is 1e-4..1e-3 off where the exact value, flat
    /// at its peak, is known to float accuracy; s is a sum of squares, each correct to a few
    /// ulps, so (n/2) · log(1 − s) is as good as exp's input can be. The double lowering (the
    /// same IR: the reference and the bounds) loses nothing: the series' cut is below 1e-19 of
    /// the exponent, so of the result below 5e-18 wherever the value exceeds e^-50. Beyond
    /// s = 2^-4 (c < 0.968) pow(c, n)'s loss, ~n u, is within 4 times the inputs' own,
    /// n tan(θ) u (at 2^-8, the series' former reach, it was 16 times, and normalized
    /// Blinn-Phong at n = 2800 lost 8e-5 of its lobe on the CPU there), and the form is
    /// pow(c, n) as written; also where a·b <= lo (the clamp's floor, 0 for a bare cosine) or
    /// is NaN. Domain: a, b unit; n finite (at n = ±Inf and s = 0 the series form is NaN where
    /// pow(1, Inf) is 1). In the late run only: integer exponents up to 64 are multiplications
    /// by then, and a constant one never becomes exp.
    uint32_t powCosine(Builder& b, const Node& n) {
        if (n.op != Op::Pow) return kNone;
        Vec3 a, v;
        uint32_t dot;
        double lo;
        if (!matchUnitCosine(n.a, &a, &v, &dot, &lo)) return kNone;
        const uint32_t s = crossSquared(b, a, v);
        auto k = [&](double x) { return b.constant(x); };
        const uint32_t log1ms = logOneMinusSeries(b, s);
        const Node& e = at(n.b);
        const uint32_t half_n =
            e.op == Op::Const ? b.constant(e.value * 0.5) : b.op(Op::Mul, map_[n.b], k(0.5));
        const uint32_t series = b.op(Op::Exp, b.op(Op::Mul, half_n, log1ms));
        const uint32_t plain = b.op(Op::Pow, map_[n.a], map_[n.b]);
        const uint32_t near = b.op(Op::Select, b.op(Op::Lt, s, k(0x1p-4)), series, plain);
        return b.op(Op::Select, b.op(Op::Gt, map_[dot], k(std::isnan(lo) ? 0.0 : lo)), near, plain);
    }

    /// The geometric input vector g (N, L, V, T = 0..3), or -1.
    int inputVector(const Vec3& v) const {
        for (int k = 0; k < 3; ++k)
            if (at(v.c[k]).op != Op::Input || at(v.c[k]).index != at(v.c[0]).index + k) return -1;
        return at(v.c[0]).index % 3 == 0 ? static_cast<int>(at(v.c[0]).index / 3) : -1;
    }

    /// Rule half_angle: L·H = V·H = |L + V| / 2 for unit L, V and H = (L + V) / |L + V|
    /// (L·(L + V) = 1 + L·V = |L + V|² / 2). Near L = −V the dot product cancels: with float
    /// inputs unit only to ~6e-8, 1 + L·V is dominated by their length errors and V·H can even
    /// turn negative (Cook-Torrance's G then drops to 0 where the exact value is 1e8); |L + V|
    /// is a square root of a sum of squares, never negative. Domain: L, V unit. The form is
    /// 0.5 |L + V| + 0 · H_x, so that at L = −V (|L + V| = 0, H = 0 / 0) the result is still
    /// NaN, as the guards that test for an undefined half vector expect; elsewhere 0 · H_x is ±0
    /// and the sum exact.
    uint32_t halfAngle(Builder& b, const Node& n) {
        Vec3 x, h;
        if (!matchDot(static_cast<uint32_t>(&n - fn_.nodes.data()), &x, &h)) return kNone;
        const int g = inputVector(x);
        if (g != 1 && g != 2) return kNone;  // L or V
        uint32_t len = kNone;
        for (int k = 0; k < 3; ++k) {
            const Node& d = at(h.c[k]);
            if (d.op != Op::Div || (len != kNone && d.b != len)) return kNone;
            len = d.b;
            const Node& sum = at(d.a);
            if (sum.op != Op::Add) return kNone;
            const Node &la = at(sum.a), &vb = at(sum.b);
            if (la.op != Op::Input || vb.op != Op::Input || la.index != 3u + k ||
                vb.index != 6u + k)
                return kNone;
        }
        if (at(len).op != Op::Sqrt) return kNone;
        Vec3 p, q;
        if (!matchDot(at(len).a, &p, &q)) return kNone;
        for (int k = 0; k < 3; ++k)
            if (p.c[k] != at(h.c[k]).a || q.c[k] != at(h.c[k]).a) return kNone;
        return b.op(Op::Add, b.op(Op::Mul, b.constant(0.5), map_[len]),
                    b.op(Op::Mul, b.constant(0.0), map_[h.c[0]]));
    }

    uint32_t rewrite(Builder& b, const Node& n) {
        uint32_t r = kNone;
        if (rules_.lagrange && rules_.split_square) r = splitSquare(b, n);
        if (r == kNone && rules_.lagrange) r = lagrange(b, n);
        if (r == kNone && rules_.sqrt1pm1) r = sqrt1pm1(b, n);
        if (r == kNone && rules_.half_angle) r = halfAngle(b, n);
        if (r == kNone && rules_.pow_cosine) r = powCosine(b, n);
        if (r == kNone && rules_.pow_one_minus) r = powOneMinus(b, n);
        if (r == kNone && rules_.expm1) r = expm1(b, n);
        return r;
    }

    const Function& fn_;
    const AccuracyRewrites& rules_;
    std::vector<uint32_t> map_;
};

}  // namespace

Function rewriteForAccuracy(const Function& fn, const AccuracyRewrites& rules) {
    return Rewriter(fn, rules).run();
}

Function rewriteForAccuracy(const Function& fn) {
    return rewriteForAccuracy(fn, defaultAccuracyRewrites());
}

}  // namespace facet
