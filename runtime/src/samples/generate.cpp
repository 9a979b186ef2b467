// generateSamples: stratified directions and parameters plus the edge regions.
#include <algorithm>
#include <cmath>
#include <thread>

#include "facet/runtime/detmath.h"
#include "facet/runtime/samples.h"

namespace facet::rt {
namespace {

using detail::Rng;

using detail::cross;
using detail::dot;
using detail::normalize;
using detail::V3;

// Normalizes in double, rounds to float, stores.
void store(float* p, V3 a) {
    const V3 u = normalize(a);
    p[0] = static_cast<float>(u.x), p[1] = static_cast<float>(u.y), p[2] = static_cast<float>(u.z);
}
// Reads back floats just stored. Through volatile: GCC 12.2 at -O2 (SLP vectorizer) forwards
// the double from before the rounding to a plain read-back, so the result depended on the
// compiler and options.
V3 reload(const float* p) {
    const volatile float* v = p;
    return {v[0], v[1], v[2]};
}
void copy3(float* dst, const float* src, float sign) {
    for (int k = 0; k < 3; ++k) dst[k] = sign * src[k];
}

// Record offsets.
constexpr int kN = RecordLayout::kN, kL = RecordLayout::kL, kV = RecordLayout::kV,
              kT = RecordLayout::kT, kParams = RecordLayout::kGeometry;

// Lower bound of cos theta for stratified and random directions: NoL, NoV stay > 0 after the
// vectors are rounded to float (the rounding moves a cosine by at most about 2e-7).
constexpr double kMinCos = 1e-5;
constexpr double kGrazing[] = {0, 1e-7, 1e-4, 1e-2, -1e-7, -1e-4};
constexpr int kGrazingCount = 6;

// An orthonormal frame in double; b = cross(n, t).
struct Frame {
    V3 t, b, n;
    V3 world(V3 local) const { return local.x * t + local.y * b + local.z * n; }
};

V3 axisVector(int axis, double sign) {
    double c[3] = {0, 0, 0};  // no negative zeros
    c[axis] = sign;
    return {c[0], c[1], c[2]};
}

// One of the 48 signed axis permutations: products with it are exact.
Frame axisFrame(Rng& rng) {
    static constexpr int kPerms[6][2] = {{2, 0}, {2, 1}, {0, 1}, {0, 2}, {1, 2}, {1, 0}};
    const uint64_t r = rng.next();
    const int* p = kPerms[r % 6];
    Frame f;
    f.n = axisVector(p[0], (r >> 8) & 1 ? -1.0 : 1.0);
    f.t = axisVector(p[1], (r >> 9) & 1 ? -1.0 : 1.0);
    f.b = cross(f.n, f.t);
    return f;
}

Frame randomFrame(Rng& rng) {
    Frame f;
    const double z = 2 * rng.open01() - 1;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    double s = 0, c = 0;
    detail::sinCos2Pi(rng.open01(), &s, &c);
    f.n = normalize({r * c, r * s, z});
    // A helper axis far from n, made perpendicular, then turned by a random angle about n.
    const double ax = std::fabs(f.n.x), ay = std::fabs(f.n.y), az = std::fabs(f.n.z);
    const V3 a = ax <= ay && ax <= az ? V3{1, 0, 0} : ay <= az ? V3{0, 1, 0} : V3{0, 0, 1};
    const V3 t0 = normalize(a + (-dot(a, f.n)) * f.n);
    const V3 b0 = cross(f.n, t0);
    detail::sinCos2Pi(rng.open01(), &s, &c);
    f.t = normalize(c * t0 + s * b0);
    f.t = normalize(f.t + (-dot(f.t, f.n)) * f.n);
    f.b = cross(f.n, f.t);
    return f;
}

// Local direction (t, b, n components) with the given cos theta and azimuth 2 pi u_phi.
V3 local(double cos_theta, double u_phi) {
    const double s = std::sqrt(std::max(0.0, 1 - cos_theta * cos_theta));
    double sp = 0, cp = 0;
    detail::sinCos2Pi(u_phi, &sp, &cp);
    return normalize({s * cp, s * sp, cos_theta});
}
double stratCos(double u) {
    return kMinCos + (1 - kMinCos) * u;
}
V3 randomUpper(Rng& rng) {
    const double c = stratCos(rng.open01());
    return local(c, rng.open01());
}

// A bijection of [0, n) chosen by a key (cycle walking over a hashed power-of-two domain), so
// that Latin hypercube strata need no stored permutations. The four round keys are a function
// of the key alone: mix64 chained from it (Permutation::roundKeys), computed once per dimension.
struct Permutation {
    uint64_t n = 0, mask = 0;
    int shift = 0;
    explicit Permutation(uint64_t count) : n(count) {
        int bits = 1;
        while (bits < 64 && (uint64_t{1} << bits) < n) ++bits;
        mask = bits == 64 ? ~uint64_t{0} : (uint64_t{1} << bits) - 1;
        shift = bits / 2 + 1;
    }
    struct Keys {
        uint64_t k[4];
    };
    static Keys roundKeys(uint64_t key) {
        Keys r;
        uint64_t k = key;
        for (int round = 0; round < 4; ++round)
            r.k[round] = k = detail::mix64(k + 0x9E3779B97F4A7C15ull);
        return r;
    }
    uint64_t operator()(uint64_t i, const Keys& keys) const {
        if (n <= 1) return 0;
        // Cycle walking ends only from inside [0, n): the cycle through i returns there. From
        // outside it might never (a cycle wholly in [n, mask]); no caller does, but fold it in.
        if (i >= n) i %= n;
        do {
            for (int round = 0; round < 4; ++round) {
                const uint64_t k = keys.k[round];
                i = (i ^ k) & mask;
                i = (i * (k | 1)) & mask;
                i ^= i >> shift;
            }
        } while (i >= n);
        return i;
    }
};

// Parameter values.
bool logUniform(const ParamSpec& p) {
    return p.has_range && std::isfinite(p.lo) && std::isfinite(p.hi) && p.lo > 0 &&
           p.hi / p.lo > 100;
}
double lowEnd(const ParamSpec& p, int lane) {
    if (p.type == Type::Bool) return 0;
    if (p.has_range) return p.lo;
    return p.default_value[lane] == 0 ? 0 : 0.5 * p.default_value[lane];
}
double highEnd(const ParamSpec& p, int lane) {
    if (p.type == Type::Bool) return 1;
    if (p.has_range) return p.hi;
    return p.default_value[lane] == 0 ? 1 : 1.5 * p.default_value[lane];
}
/// One parameter lane's sampling, its constants computed once.
struct LaneSampler {
    double lo = 0, hi = 0, log2_ratio = 0;
    bool log_uniform = false;
    LaneSampler(const ParamSpec& p, int lane)
        : lo(lowEnd(p, lane)), hi(highEnd(p, lane)), log_uniform(logUniform(p)) {
        if (log_uniform) log2_ratio = detail::log2Det(hi / lo);
    }
    double operator()(double u) const {
        const double v = log_uniform ? lo * detail::exp2Det(u * log2_ratio) : lo + u * (hi - lo);
        return std::min(std::max(v, std::min(lo, hi)), std::max(lo, hi));
    }
};

}  // namespace

double sampleParamLane(const ParamSpec& p, int lane, double u) {
    return LaneSampler(p, lane)(u);
}

namespace {

// Edge cases: a region and its variant; the table cycles through the regions round-robin.
struct EdgeCase {
    Region region;
    int variant;
};
std::vector<EdgeCase> edgeCases(size_t param_count) {
    const int p = static_cast<int>(param_count);
    const std::pair<Region, int> regions[] = {
        {Region::GrazingL, kGrazingCount},
        {Region::GrazingV, kGrazingCount},
        {Region::GrazingBoth, kGrazingCount},
        {Region::MirrorLV, 4},
        {Region::Opposite, 4},
        {Region::TangentParallelL, 3},
        {Region::TangentParallelV, 3},
        {Region::ParamLow, p == 0 ? 0 : 1 + p},
        {Region::ParamHigh, p == 0 ? 0 : 1 + p},
    };
    int rounds = 0;
    for (const auto& r : regions) rounds = std::max(rounds, r.second);
    std::vector<EdgeCase> cases;
    for (int v = 0; v < rounds; ++v) {
        for (const auto& r : regions) {
            if (v < r.second) cases.push_back({r.first, v});
        }
    }
    return cases;
}

class Generator {
  public:
    // `strata`: the number of stratified samples (the Latin hypercube's size).
    Generator(const std::vector<ParamSpec>& params, uint64_t seed, uint64_t strata)
        : params_(params), seed_(seed), perm_(strata) {
        for (const ParamSpec& p : params)
            for (uint32_t lane = 0; lane < p.lanes(); ++lane)
                lanes_.emplace_back(p, static_cast<int>(lane));
        // One dimension per cosine and azimuth of L and V, then per non-bool parameter lane.
        size_t dims = 4;
        for (const ParamSpec& p : params)
            if (p.type != Type::Bool) dims += p.lanes();
        for (uint64_t d = 0; d < dims; ++d)
            keys_.push_back(Permutation::roundKeys(seed_ ^ detail::mix64(d + 101)));
    }

    void stratified(size_t i, uint64_t k, float* rec) const {
        Rng rng(seed_, 1, i);
        const Frame f = k % 8 == 0 ? axisFrame(rng) : randomFrame(rng);
        size_t dim = 0;
        const double n = static_cast<double>(perm_.n);
        auto u = [&]() {
            const uint64_t stratum = perm_(k, keys_[dim++]);
            return (static_cast<double>(stratum) + rng.open01()) / n;
        };
        const double cl = stratCos(u()), pl = u(), cv = stratCos(u()), pv = u();
        writeFrame(f, rec);
        store(rec + kL, f.world(local(cl, pl)));
        store(rec + kV, f.world(local(cv, pv)));
        float* out = rec + kParams;
        int bools = 0;
        size_t lane_index = 0;
        for (const ParamSpec& p : params_) {
            for (uint32_t lane = 0; lane < p.lanes(); ++lane, ++lane_index) {
                if (p.type == Type::Bool) {
                    *out++ = static_cast<float>((k >> (bools++ % 32)) & 1);
                } else {
                    *out++ = static_cast<float>(lanes_[lane_index](u()));
                }
            }
        }
    }

    void edge(size_t i, uint64_t j, const EdgeCase& c, uint64_t cycle, float* rec) const {
        Rng rng(seed_, 2, i);
        const Frame f = (j / cycle) % 2 == 0 ? axisFrame(rng) : randomFrame(rng);
        writeFrame(f, rec);
        randomParams(rng, rec);
        const int v = c.variant;
        float* l = rec + kL;
        float* vv = rec + kV;
        switch (c.region) {
            case Region::GrazingL:
                store(l, f.world(local(kGrazing[v], rng.open01())));
                store(vv, f.world(randomUpper(rng)));
                break;
            case Region::GrazingV:
                store(l, f.world(randomUpper(rng)));
                store(vv, f.world(local(kGrazing[v], rng.open01())));
                break;
            case Region::GrazingBoth:
                store(l, f.world(local(kGrazing[v], rng.open01())));
                store(vv, f.world(local(kGrazing[v], rng.open01())));
                break;
            case Region::MirrorLV:
                if (v == 0) {
                    copy3(l, rec + kN, 1);
                } else {
                    const double cos_theta = v == 1 ? stratCos(rng.open01()) : v == 2 ? 1e-4 : 0;
                    store(l, f.world(local(cos_theta, rng.open01())));
                }
                copy3(vv, l, 1);
                break;
            case Region::Opposite:
                opposite(f, v, rng, l, vv);
                break;
            case Region::TangentParallelL:
                tangentPlane(f, v, rng, rec, l);
                store(vv, f.world(randomUpper(rng)));
                break;
            case Region::TangentParallelV:
                store(l, f.world(randomUpper(rng)));
                tangentPlane(f, v, rng, rec, vv);
                break;
            case Region::ParamLow:
            case Region::ParamHigh:
                store(l, f.world(randomUpper(rng)));
                store(vv, f.world(randomUpper(rng)));
                endpoints(c.region == Region::ParamHigh, v, rec);
                break;
            default:
                break;
        }
    }

  private:
    static void writeFrame(const Frame& f, float* rec) {
        store(rec + kN, f.n);
        store(rec + kT, f.t);
    }

    void randomParams(Rng& rng, float* rec) const {
        float* out = rec + kParams;
        size_t lane_index = 0;
        for (const ParamSpec& p : params_) {
            for (uint32_t lane = 0; lane < p.lanes(); ++lane, ++lane_index) {
                if (p.type == Type::Bool) {
                    *out++ = static_cast<float>(rng.next() >> 63);
                } else {
                    *out++ = static_cast<float>(lanes_[lane_index](rng.open01()));
                }
            }
        }
    }

    // Variant 0: every parameter at the endpoint; variant k: parameter k - 1 only.
    void endpoints(bool high, int variant, float* rec) const {
        float* out = rec + kParams;
        for (size_t q = 0; q < params_.size(); ++q) {
            const ParamSpec& p = params_[q];
            const bool set = variant == 0 || static_cast<size_t>(variant - 1) == q;
            for (uint32_t lane = 0; lane < p.lanes(); ++lane, ++out) {
                const int ln = static_cast<int>(lane);
                if (set) *out = static_cast<float>(high ? highEnd(p, ln) : lowEnd(p, ln));
            }
        }
    }

    // 0: L = -V exactly; 1: the same on the horizon; 2: V = -L turned by 1e-4 rad;
    // 3: NoL = NoV = 1e-4 with opposite azimuths (L + V along N).
    static void opposite(const Frame& f, int v, Rng& rng, float* l, float* vv) {
        if (v == 0 || v == 1) {
            store(l, f.world(v == 0 ? randomUpper(rng) : local(0, rng.open01())));
            copy3(vv, l, -1);
        } else if (v == 2) {
            store(l, f.world(randomUpper(rng)));
            const V3 lf = reload(l);
            // A random unit vector perpendicular to L.
            const double z = 2 * rng.open01() - 1;   // separate statements: argument order
            V3 p = f.world(local(z, rng.open01()));  // is unspecified
            p = normalize(p + (-dot(p, lf) / dot(lf, lf)) * lf);
            store(vv, (-1.0) * lf + 1e-4 * p);
        } else {
            const double u = rng.open01();
            const V3 a = local(1e-4, u);
            store(l, f.world(a));
            store(vv, f.world({-a.x, -a.y, a.z}));
        }
    }

    // The direction `d` in the plane of N and T: 0: d = T; 1: d = -T; 2: at a random angle
    // in (-90, 90) degrees from N towards T.
    static void tangentPlane(const Frame& f, int v, Rng& rng, const float* rec, float* d) {
        if (v < 2) {
            copy3(d, rec + kT, v == 0 ? 1.0f : -1.0f);
            return;
        }
        double s = 0, c = 0;
        detail::sinCos2Pi((rng.open01() - 0.5) / 2, &s, &c);
        store(d, f.world({s, 0, c}));
    }

    const std::vector<ParamSpec>& params_;
    uint64_t seed_;
    Permutation perm_;
    std::vector<LaneSampler> lanes_;       // every parameter lane, in record order
    std::vector<Permutation::Keys> keys_;  // per stratified dimension
};

}  // namespace

const char* regionName(Region r) {
    switch (r) {
        case Region::Stratified:
            return "stratified";
        case Region::GrazingL:
            return "grazing_l";
        case Region::GrazingV:
            return "grazing_v";
        case Region::GrazingBoth:
            return "grazing_both";
        case Region::MirrorLV:
            return "mirror_lv";
        case Region::Opposite:
            return "opposite";
        case Region::TangentParallelL:
            return "tangent_parallel_l";
        case Region::TangentParallelV:
            return "tangent_parallel_v";
        case Region::ParamLow:
            return "param_low";
        case Region::ParamHigh:
            return "param_high";
        case Region::User:
            return "user";
    }
    return "?";
}

SampleSet generateSamples(const std::vector<ParamSpec>& params, size_t count, uint64_t seed) {
    return generateSampleRange(params, count, seed, 0, count);
}

SampleSet generateSampleRange(const std::vector<ParamSpec>& params, size_t count, uint64_t seed,
                              size_t first, size_t n) {
    SampleSet set;
    generateSampleRange(params, count, seed, first, n, &set);
    return set;
}

void generateSampleRange(const std::vector<ParamSpec>& params, size_t count, uint64_t seed,
                         size_t first, size_t n, SampleSet* out) {
    SampleSet& set = *out;
    set.columns = sampleColumns(params);
    set.stride = static_cast<uint32_t>(set.columns.size());
    first = std::min(first, count);
    n = std::min(n, count - first);
    set.data.assign(n * set.stride, 0.0f);
    set.region.assign(n, static_cast<uint8_t>(Region::Stratified));

    const size_t edges = count / 100 * 15 + count % 100 * 15 / 100;
    const size_t strata = count - edges;
    const std::vector<EdgeCase> cases = edgeCases(params.size());
    const Generator gen(params, seed, strata);
    // Samples [lo, hi) of the set into the records from `first` on. Edge samples are spread
    // evenly through the set (Bresenham), so a prefix has some. After samples [0, lo) the
    // accumulator is lo * edges mod count (edges < count, so it never needs more than one
    // subtraction per step), floor(lo * edges / count) of them were edge samples and the rest
    // stratified: the state at `lo` in closed form. So every sample depends on its index
    // alone, and the range splits across threads without changing a bit.
    auto fill = [&](size_t lo, size_t hi) {
        const unsigned __int128 done = static_cast<unsigned __int128>(lo) * edges;
        size_t acc = count == 0 ? 0 : static_cast<size_t>(done % count);
        size_t j = count == 0 ? 0 : static_cast<size_t>(done / count);
        size_t k = lo - j;
        for (size_t i = lo; i < hi; ++i) {
            float* rec = set.data.data() + (i - first) * set.stride;
            acc += edges;
            if (acc >= count) {
                acc -= count;
                const EdgeCase& c = cases[j % cases.size()];
                gen.edge(i, j, c, cases.size(), rec);
                set.region[i - first] = static_cast<uint8_t>(c.region);
                ++j;
            } else {
                gen.stratified(i, k++, rec);
            }
        }
    };
    const size_t min_block = 8192;
    const size_t threads = std::max(1u, std::thread::hardware_concurrency());
    const size_t parts = std::max<size_t>(1, std::min(threads, n / min_block));
    std::vector<std::thread> pool;
    for (size_t p = 1; p < parts; ++p)
        pool.emplace_back(fill, first + n * p / parts, first + n * (p + 1) / parts);
    fill(first, first + n / parts);
    for (std::thread& t : pool) t.join();
}

}  // namespace facet::rt
