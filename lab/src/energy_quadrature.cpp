// Deterministic quadrature over the hemisphere for the energy lab: polar coordinates around a
// lobe's centre, geometric panels, the horizon handled exactly ring by ring (see energy.h,
// Lobe). The error of a value is stated as |E_2m - E_m|, the difference to the same rule with
// the points doubled in theta and in phi.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <mutex>

#include "facet/lab/energy.h"

namespace facet::energy {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Rule {
    std::vector<double> x, w;  // on (0, 1)
};

// Gauss-Legendre nodes and weights on (0, 1): Newton's iteration on P_m from the Chebyshev
// guesses (Golub-Welsch would do as well; this is exact to rounding for m <= a few hundred).
const Rule& gaussLegendre(int m) {
    static std::mutex mu;
    static std::map<int, Rule> cache;
    std::lock_guard<std::mutex> lock(mu);
    auto it = cache.find(m);
    if (it != cache.end()) return it->second;
    Rule r;
    r.x.resize(m);
    r.w.resize(m);
    for (int i = 0; i < m; ++i) {
        double z = std::cos(kPi * (i + 0.75) / (m + 0.5)), dp = 0;
        for (int it2 = 0; it2 < 100; ++it2) {
            double p0 = 1, p1 = 0;
            for (int j = 1; j <= m; ++j) {
                double p2 = p1;
                p1 = p0;
                p0 = ((2.0 * j - 1) * z * p1 - (j - 1.0) * p2) / j;
            }
            dp = m * (z * p0 - p1) / (z * z - 1);
            double dz = p0 / dp;
            z -= dz;
            if (std::fabs(dz) < 1e-16) break;
        }
        // Recompute the derivative at the converged node for the weight.
        double p0 = 1, p1 = 0;
        for (int j = 1; j <= m; ++j) {
            double p2 = p1;
            p1 = p0;
            p0 = ((2.0 * j - 1) * z * p1 - (j - 1.0) * p2) / j;
        }
        dp = m * (z * p0 - p1) / (z * z - 1);
        r.x[i] = 0.5 * (1 - z);
        r.w[i] = 1.0 / ((1 - z * z) * dp * dp);  // 2 / ((1 - z^2) P'^2), halved for (0, 1)
    }
    return cache.emplace(m, std::move(r)).first->second;
}

Vec3 add(Vec3 a, Vec3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
Vec3 mul(Vec3 a, double s) {
    return {a.x * s, a.y * s, a.z * s};
}
double dot(Vec3 a, Vec3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3 normalize(Vec3 a) {
    return mul(a, 1 / std::sqrt(dot(a, a)));
}

// Polar coordinates around P: d = cos(t) P + sin(t) (cos(p) e1 + sin(p) e2). The support of a
// ring is cos(kappa t) cos(te) + sin(kappa t) sin(te) cos(p) > 0: with kappa = 1 and te the
// angle of P from N this is N.d > 0; with kappa = 2, P = N and te = theta_v it is NoL > 0 for
// L = reflect(V) about h = d.
struct Frame {
    Vec3 P, e1, e2;
    int kappa = 1;
    double te = 0;    // the support's effective axis angle
    double peak = 0;  // polar angle of the lobe's peak
    double width = 1;
    std::vector<double> kinks;  // polar angles where the integrand has a kink (panel breaks)
    std::function<std::vector<double>(double)> phi_kinks;  // cos(phi) of kinks on ring theta
};

double halfArc(const Frame& f, double t) {
    double a = std::cos(f.kappa * t) * std::cos(f.te);
    double b = std::sin(f.kappa * t) * std::sin(f.te);
    if (std::fabs(b) < 1e-300) return a > 0 ? kPi : 0;
    double c = -a / b;
    if (b < 0) return 0;  // not reached for kappa t, te in [0, pi]
    if (c <= -1) return kPi;
    if (c >= 1) return 0;
    return std::acos(c);
}

// A panel [a, b]; `sa` / `sb`: the arc length of the rings has a square-root behaviour at that
// end (the ring starts or stops being clipped by the horizon), removed by theta = a + L s^2
// (or its mirror image at b; both ends: the smoothstep a + L s^2 (3 - 2 s)).
struct Panel {
    double a, b;
    bool sa, sb;
};

std::vector<Panel> panels(const Frame& f) {
    const double tmax = std::min(kPi, (kPi / 2 + f.te) / f.kappa);
    const double t1 = std::fabs(kPi / 2 - f.te) / f.kappa;
    // Where the clipping of the rings starts or ends (none when every ring is a full circle
    // or the support does not depend on phi): the arc length behaves like a square root there.
    const bool clipped = std::sin(f.te) > 1e-12 && std::fabs(std::cos(f.te)) > 1e-12;
    std::vector<double> b = {0, tmax, t1, f.peak};
    for (double x : f.kinks) b.push_back(x);
    double w = std::max(f.width, 1e-9);
    for (double s = w / 8; s < 2 * kPi; s *= 2) {
        b.push_back(f.peak + s);
        b.push_back(f.peak - s);
    }
    // Where a kink curve enters or leaves the rings (cos(phi) = +-1 or the arc's end): scan
    // and bisect.
    if (f.phi_kinks) {
        const int kScan = 1024;
        auto gaps = [&](double t) {
            std::vector<double> c = f.phi_kinks(t), g;
            const double ca = std::cos(halfArc(f, t));
            for (double x : c) {
                g.push_back(x - 1);
                g.push_back(x + 1);
                g.push_back(x - ca);
            }
            return g;
        };
        std::vector<double> prev = gaps(tmax * 0.5 / kScan);
        for (int i = 1; i < kScan; ++i) {
            const double t0 = tmax * (i - 0.5) / kScan, t = tmax * (i + 0.5) / kScan;
            std::vector<double> cur = gaps(t);
            for (size_t k = 0; k < cur.size() && k < prev.size(); ++k) {
                if (!(prev[k] * cur[k] < 0)) continue;
                double lo = t0, hi = t;
                for (int it = 0; it < 60; ++it) {
                    double mid = 0.5 * (lo + hi);
                    double gm = gaps(mid)[k];
                    if ((gm < 0) == (prev[k] < 0))
                        lo = mid;
                    else
                        hi = mid;
                }
                b.push_back(0.5 * (lo + hi));
            }
            prev = std::move(cur);
        }
    }
    // Graded geometrically on both sides of each square-root point, with nothing closer to it
    // than the finest grading: no panel is much longer than its distance to the singularity.
    // (Also where nothing is clipped: features at the scale of a small NoV or NoL near the
    // horizon, e.g. Lommel-Seeliger's NoL / (NoL + NoV) at grazing view.)
    std::vector<double> sing;
    if (clipped) sing = {t1, tmax};
    for (double sp : {t1, tmax}) {
        const double up = tmax - sp, down = sp;
        for (double g = 0.5; g > 1.0 / 128; g *= 0.5) {
            if (up > 0) b.push_back(sp + g * up);
            if (down > 0) b.push_back(sp - g * down);
        }
    }
    std::vector<double> in;
    for (double x : b)
        if (x >= 0 && x <= tmax) in.push_back(x);
    std::sort(in.begin(), in.end());
    std::vector<double> u;
    for (double x : in)
        if (u.empty() || x - u.back() > 1e-13) u.push_back(x);
    // No panel longer than its distance to a square-root point (GL converges slowly on a
    // panel with a singularity just outside it): split such panels geometrically.
    for (double sp : sing) {
        std::vector<double> v;
        for (size_t i = 0; i + 1 < u.size(); ++i) {
            double a = u[i], c = u[i + 1];
            v.push_back(a);
            if (a >= sp + 1e-13)
                for (double x = sp + 2 * (a - sp); x < c - 1e-13; x = sp + 2 * (x - sp))
                    v.push_back(x);
            else if (c <= sp - 1e-13) {
                std::vector<double> w;
                for (double x = sp - 2 * (sp - c); x > a + 1e-13; x = sp - 2 * (sp - x))
                    w.push_back(x);
                v.insert(v.end(), w.rbegin(), w.rend());
            }
        }
        v.push_back(u.back());
        u = std::move(v);
    }
    auto singular = [&](double x) {
        for (double sp : sing)
            if (std::fabs(x - sp) < 1e-12) return true;
        return false;
    };
    std::vector<Panel> out;
    for (size_t i = 0; i + 1 < u.size(); ++i)
        out.push_back({u[i], u[i + 1], singular(u[i]), singular(u[i + 1])});
    return out;
}

// The nodes of the rule with m points per theta panel and m per phi sub-arc.
template <class Sink>
void nodes(const Frame& f, int m, Sink&& sink) {
    const Rule& r = gaussLegendre(m);
    constexpr size_t kMaxCuts = 48;
    double last_cuts[kMaxCuts];
    size_t last_nc = 0;                                              // none yet
    std::vector<double> cosines(kMaxCuts * m), sines(kMaxCuts * m);  // of the last cuts' nodes
    for (const Panel& p : panels(f)) {
        const double a = p.a, len = p.b - p.a;
        for (int i = 0; i < m; ++i) {
            const double s = r.x[i];
            double u = s, du = 1;  // the map s -> u on (0, 1)
            if (p.sa && p.sb)
                u = s * s * (3 - 2 * s), du = 6 * s * (1 - s);
            else if (p.sa)
                u = s * s, du = 2 * s;
            else if (p.sb)
                u = 1 - (1 - s) * (1 - s), du = 2 * (1 - s);
            const double t = a + len * u;
            const double wt = r.w[i] * len * du * std::sin(t);
            const double ph = halfArc(f, t);
            if (ph <= 0 || wt == 0) continue;
            // The arc [-ph, ph] is cut symmetrically about phi = 0 (the quarter turns, the
            // grading toward a clipped arc's ends, the kinks as +-acos), so each sub-arc of
            // [0, ph] has its mirror image on [-ph, 0]: its nodes are the negated nodes (the same
            // Gauss-Legendre rule, the nodes reflected), so one sincos serves both.
            double cuts[kMaxCuts];
            size_t nc = 0;
            cuts[nc++] = 0, cuts[nc++] = ph;
            if (kPi / 2 < ph) cuts[nc++] = kPi / 2;
            if (ph < kPi)  // a clipped arc: graded toward the horizon at its ends
                for (double g = 1.0 / 32; g < 0.5; g *= 2) cuts[nc++] = ph * (1 - g);
            if (f.phi_kinks)
                for (double c : f.phi_kinks(t))
                    if (c > -1 && c < 1 && nc < std::size(cuts)) {
                        const double k = std::acos(c);
                        if (k < ph) cuts[nc++] = k;
                    }
            std::sort(cuts, cuts + nc);
            // The rings the horizon does not clip (ph = pi) all have the same cuts, and so the
            // same nodes: their cosines and sines are the last ring's where its cuts were these.
            const bool same = nc == last_nc && std::equal(cuts, cuts + nc, last_cuts);
            if (!same) {
                std::copy(cuts, cuts + nc, last_cuts);
                last_nc = nc;
                for (size_t k = 0; k + 1 < nc; ++k) {
                    const double pa = cuts[k], pl = cuts[k + 1] - pa;
                    for (int j = 0; j < m; ++j) {
                        const double phi = pa + pl * r.x[j];
                        cosines[k * m + j] = std::cos(phi);
                        sines[k * m + j] = std::sin(phi);
                    }
                }
            }
            const double ct = std::cos(t), st = std::sin(t);
            const Vec3 pc = mul(f.P, ct);
            for (size_t k = 0; k + 1 < nc; ++k) {
                const double pl = cuts[k + 1] - cuts[k];
                for (int j = 0; j < m; ++j) {
                    const double c = cosines[k * m + j], sn = sines[k * m + j];
                    const double w = wt * pl * r.w[j];
                    sink(add(pc, mul(add(mul(f.e1, c), mul(f.e2, sn)), st)), w);
                    sink(add(pc, mul(add(mul(f.e1, c), mul(f.e2, -sn)), st)), w);
                }
            }
        }
    }
}

// The integral over the frame of g(d) dw, g given for a batch of directions as columns
// (g(n, dx, dy, dz, out)); evaluated in chunks of kChunk directions (small buffers: no page
// faults from large allocations).
constexpr size_t kChunk = 1024;

template <class G>
double integrate(const Frame& f, int m, G&& g) {
    double dx[kChunk], dy[kChunk], dz[kChunk], w[kChunk], v[kChunk];
    size_t n = 0;
    double sum = 0, comp = 0;  // Kahan summation: ~1e5 terms
    auto flush = [&] {
        if (n == 0) return;
        g(n, dx, dy, dz, v);
        for (size_t i = 0; i < n; ++i) {
            double y = w[i] * v[i] - comp;
            double t = sum + y;
            comp = (t - sum) - y;
            sum = t;
        }
        n = 0;
    };
    nodes(f, m, [&](const Vec3& d, double wt) {
        dx[n] = d.x, dy[n] = d.y, dz[n] = d.z, w[n] = wt;
        if (++n == kChunk) flush();
    });
    flush();
    return sum;
}

template <class G>
double integrateWithError(const Frame& f, int m, G&& g, double* error) {
    double coarse = integrate(f, m, g);
    double fine = integrate(f, 2 * m, g);
    if (error) *error = std::fabs(fine - coarse);
    return fine;
}

Frame frameFor(const Lobe& lobe, double theta_v) {
    const Vec3 N{0, 0, 1}, T{1, 0, 0};
    const Vec3 V{std::sin(theta_v), 0, std::cos(theta_v)};
    Frame f;
    f.width = lobe.width;
    switch (lobe.centre) {
        case Lobe::Centre::Normal:
            f.P = N, f.e1 = T, f.kappa = 1, f.te = 0;
            f.kinks = {theta_v};  // max(NoL, NoV) (Oren-Nayar, Neumann)
            break;
        case Lobe::Centre::Mirror: {
            f.P = {-V.x, -V.y, V.z};
            f.kappa = 1, f.te = theta_v;
            Vec3 t = add(N, mul(f.P, -f.P.z));
            f.e1 = dot(t, t) > 1e-24 ? normalize(t) : T;
            f.kinks = {kPi / 2};  // max(0, VoR)
            break;
        }
        case Lobe::Centre::HalfVector:
            f.P = N, f.e1 = T, f.kappa = 2, f.te = theta_v;
            break;
        case Lobe::Centre::TangentCone:
            f.P = T, f.e1 = N, f.kappa = 1, f.te = kPi / 2;
            f.peak = kPi - std::acos(std::max(-1.0, std::min(1.0, dot(V, T))));
            f.kinks = {f.peak - kPi / 2, f.peak + kPi / 2};  // max(0, -cos(theta_l + theta_v))
            break;
    }
    f.e2 = cross(f.P, f.e1);
    if (lobe.phi_kinks) {
        auto k = lobe.phi_kinks;
        f.phi_kinks = [k, theta_v](double t) { return k(t, theta_v); };
    }
    return f;
}

}  // namespace

std::function<std::vector<double>(double, double)> halfVectorKinks(const std::string& g,
                                                                   double alpha) {
    // h = (sin t cos p, sin t sin p, cos t), V = (sin tv, 0, cos tv):
    // VoH = cos t cos tv + sin t sin tv cos p, NoL = 2 VoH cos t - cos tv.
    if (g == "v_cavity")
        return [](double t, double tv) {
            const double ct = std::cos(t), st = std::sin(t), cv = std::cos(tv), sv = std::sin(tv);
            // At normal view (sv = 0) the curves become rings: the huge values change sign there
            // (2 NoH NoL = VoH at theta = 30 degrees), which the theta scan finds.
            const double d = std::max(st * sv, 1e-300);
            std::vector<double> c(3, NAN);
            c[0] = ct * cv / d;  // 2 NoH NoV = VoH
            if (ct > 0)
                c[2] = std::tan(t) / std::max(std::tan(tv), 1e-300);  // NoL = NoV (the two meet)
            const double q =
                4 * ct * ct - 1;  // 2 NoH NoL = VoH  <=>  VoH (4 NoH^2 - 1) = 2 NoH NoV
            if (std::fabs(q) > 1e-12) c[1] = (2 * ct * cv / q - ct * cv) / d;
            return c;
        };
    if (g == "clamped_lambda" && alpha > 0) {
        // Walter's fit (1 - 1.259 a + 0.396 a^2) / (3.535 a + 2.181 a^2) reaches 0 at the smaller
        // root a0 of its numerator and is clamped there: a kink at NoL = mu0, a = mu / (alpha
        // sqrt(1 - mu^2)). NoL = mu0 on the ring: 2 VoH cos t - cos tv = mu0.
        const double a0 = (1.259 - std::sqrt(1.259 * 1.259 - 4 * 0.396)) / (2 * 0.396);
        const double mu0 = a0 * alpha / std::sqrt(1 + a0 * a0 * alpha * alpha);
        return [mu0](double t, double tv) {
            const double ct = std::cos(t), st = std::sin(t), cv = std::cos(tv), sv = std::sin(tv);
            std::vector<double> c(1, NAN);
            if (ct <= 0) return c;
            c[0] = ((cv + mu0) / (2 * ct) - ct * cv) / std::max(st * sv, 1e-300);
            return c;
        };
    }
    if (g == "min_nol_nov")
        return [](double t, double tv) {
            std::vector<double> c(1, NAN);
            if (std::cos(t) <= 0) return c;
            c[0] = std::tan(t) / std::max(std::tan(tv), 1e-300);  // NoL = NoV
            return c;
        };
    return {};
}

double directionalAlbedo(const Library& lib, const Brdf& brdf, const Lobe& lobe, double theta_v,
                         const QuadratureOptions& q, double* error) {
    const Frame f = frameFor(lobe, theta_v);
    const Vec3 V{std::sin(theta_v), 0, std::cos(theta_v)};
    const bool half = lobe.centre == Lobe::Centre::HalfVector;
    BrdfColumns fr(lib, brdf);
    fr.resize(kChunk);
    double* l[3] = {fr.l(0), fr.l(1), fr.l(2)};
    for (int a = 0; a < 3; ++a)
        std::fill(fr.v(a), fr.v(a) + kChunk, a == 0 ? V.x : a == 1 ? V.y : V.z);
    double jac[kChunk];
    auto g = [&](size_t n, const double* dx, const double* dy, const double* dz, double* v) {
        for (size_t i = 0; i < n; ++i) {
            if (half) {
                // L = reflect(V) about h = d, dw_l = 4 VoH dw_h.
                const double voh = V.x * dx[i] + V.y * dy[i] + V.z * dz[i];
                l[0][i] = dx[i] * (2 * voh) + V.x * -1.0;
                l[1][i] = dy[i] * (2 * voh) + V.y * -1.0;
                l[2][i] = dz[i] * (2 * voh) + V.z * -1.0;
                jac[i] = 4 * voh;
            } else {
                l[0][i] = dx[i], l[1][i] = dy[i], l[2][i] = dz[i];
                jac[i] = 1.0;
            }
        }
        fr.evaluate(n);
        const double *r = fr.out(0), *gr = fr.out(1), *b = fr.out(2);
        for (size_t i = 0; i < n; ++i)
            v[i] = l[2][i] > 0 ? std::max(r[i], std::max(gr[i], b[i])) * l[2][i] * jac[i] : 0;
    };
    return integrateWithError(f, q.points, g, error);
}

double integrateD(const Library& lib, const Factor& d, double width, const QuadratureOptions& q,
                  double* error) {
    Lobe lobe{Lobe::Centre::Normal, width};
    const Frame f = frameFor(lobe, 0);
    Brdf b;
    b.name = d.fn->name;
    b.factors = {d};
    BrdfColumns fr(lib, b);
    fr.resize(kChunk);
    auto g = [&](size_t n, const double* dx, const double* dy, const double* dz, double* v) {
        // L = V = h (so that H = h).
        const double* in[3] = {dx, dy, dz};
        for (int a = 0; a < 3; ++a) {
            std::copy(in[a], in[a] + n, fr.l(a));
            std::copy(in[a], in[a] + n, fr.v(a));
        }
        fr.evaluate(n);
        const double *r = fr.out(0), *gr = fr.out(1), *bl = fr.out(2);
        for (size_t i = 0; i < n; ++i) v[i] = std::max(r[i], std::max(gr[i], bl[i])) * dz[i];
    };
    return integrateWithError(f, q.points, g, error);
}

}  // namespace facet::energy
