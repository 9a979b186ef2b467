// generateSamples: stratified directions and parameters plus the edge regions.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "facet/runtime/detmath.h"
#include "facet/runtime/parts.h"
#include "facet/runtime/samples.h"
#include "facet/sweep.h"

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
};

// Parameter values: the endpoints and the log-uniform rule are facet/sweep.h's, shared with
// the sweep stream.
/// One parameter lane's sampling, its constants computed once.
struct LaneSampler {
    double lo = 0, hi = 0, log2_ratio = 0;
    bool log_uniform = false;
    LaneSampler(const ParamSpec& p, int lane)
        : lo(paramLow(p, lane)), hi(paramHigh(p, lane)), log_uniform(paramLogUniform(p)) {
        if (log_uniform) log2_ratio = detail::log2Det(hi / lo);
    }
    double operator()(double u) const {
        return clamp(log_uniform ? lo * detail::exp2Det(u * log2_ratio) : lo + u * (hi - lo));
    }
    double clamp(double v) const {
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

// sin and cos of 2 pi u as sinCos2Pi computes them, the quadrant chosen by selects instead of a
// switch on an integer (exact: q is a small integer, q - 4 floor(q / 4) its residue), so that a
// loop of it vectorizes. The same operations in the same order: the same bits.
inline void sinCos2PiSelect(double u, double* s, double* c) {
    double sx = 0, cx = 0;
    const double q = detail::sinCosQuarterTurns(u, &sx, &cx);
    const double quadrant = q - 4 * std::floor(q * 0.25);
    *s = quadrant == 0 ? sx : quadrant == 1 ? cx : quadrant == 2 ? -sx : -cx;
    *c = quadrant == 0 ? cx : quadrant == 1 ? -sx : quadrant == 2 ? -cx : sx;
}

/// The directions of a block of samples (stratified, or edge samples: EdgeBlock), in columns:
/// every step is a loop over the block that the compiler vectorizes (target_clones picks AVX2
/// or AVX-512 where the host has them). The operations and their order are those of the scalar
/// generator's randomFrame, local and store (tests/samples/generate_reference.cpp), so the
/// floats are its floats (tests/samples/samples_fast_test.cpp). The random draws that feed it
/// are made before it, each lane's by its number (uniforms).
struct DirectionBlock {
    static constexpr size_t kB = 64;
    size_t m = 0;                   // samples in the block
    uint64_t index[kB], k[kB];      // each sample's index in the set and rank among its kind
    float* rec[kB];                 // its record
    uint64_t state[kB], draw[kB];   // its generator's initial state; the frame's draws
    bool axis[kB];                  // an axis frame, given in axis_t, axis_b, axis_n
    double uz[kB], ua[kB], ub[kB];  // randomFrame's three draws (ignored for an axis frame)
    double cl[kB], pl[kB], cv[kB], pv[kB];  // L's and V's cos theta, and azimuth uniforms
    double sv[kB];  // 1, or -1 where V's local x and y are negated (an opposite edge case)
    double axis_t[3][kB], axis_b[3][kB], axis_n[3][kB];
    double t[3][kB], b[3][kB], n[3][kB];  // the frame
    float out[12][kB];                    // N, L, V, T as stored (record order)
    // The parameters' fields of the records, a column of kB floats each (the caller's storage),
    // and every field's column in record order (out's, then these): toRecords writes them.
    float* params = nullptr;
    std::vector<const float*> fields;
};

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(FACET_SAMPLES_NO_CLONES) && !defined(__SANITIZE_ADDRESS__)
#define FACET_SAMPLES_CLONES \
    __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define FACET_SAMPLES_CLONES
#endif

// The loops below use detmath.h's V3 helpers, as randomFrame, local and store do; GCC keeps a
// V3 in registers and vectorizes each loop over the block.
FACET_SAMPLES_CLONES __attribute__((noinline)) void directionsOf(DirectionBlock* blk) {
    DirectionBlock& d = *blk;
    const size_t m = d.m;
    auto column = [&](double(*c)[DirectionBlock::kB], size_t j) {
        return V3{c[0][j], c[1][j], c[2][j]};
    };
    auto setColumn = [&](double(*c)[DirectionBlock::kB], size_t j, V3 v) {
        c[0][j] = v.x, c[1][j] = v.y, c[2][j] = v.z;
    };
    // randomFrame.
    for (size_t j = 0; j < m; ++j) {
        const double z = 2 * d.uz[j] - 1;
        const double r = std::sqrt(std::max(0.0, 1 - z * z));
        double s = 0, c = 0;
        sinCos2PiSelect(d.ua[j], &s, &c);
        setColumn(d.n, j, normalize({r * c, r * s, z}));
    }
    for (size_t j = 0; j < m; ++j) {
        const V3 n = column(d.n, j);
        // randomFrame's helper axis: x if |n.x| is the least, else y if |n.y| <= |n.z|, else z
        // (as 0 and 1, so that the loop has no branch; 1 - hx - hy is exact).
        const double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
        const double hx = ax <= ay ? (ax <= az ? 1.0 : 0.0) : 0.0;
        const double hy = hx == 0 ? (ay <= az ? 1.0 : 0.0) : 0.0;
        const V3 a{hx, hy, 1.0 - hx - hy};
        const V3 t0 = normalize(a + (-dot(a, n)) * n);
        const V3 b0 = cross(n, t0);
        double s = 0, c = 0;
        sinCos2PiSelect(d.ub[j], &s, &c);
        V3 t = normalize(c * t0 + s * b0);
        t = normalize(t + (-dot(t, n)) * n);
        setColumn(d.t, j, t);
        setColumn(d.b, j, cross(n, t));
    }
    for (size_t j = 0; j < m; ++j)  // the axis frames, as given
        if (d.axis[j])
            for (int c = 0; c < 3; ++c)
                d.t[c][j] = d.axis_t[c][j], d.b[c][j] = d.axis_b[c][j], d.n[c][j] = d.axis_n[c][j];
    // writeFrame: N and T normalized again and rounded.
    for (size_t j = 0; j < m; ++j) {
        const V3 n = normalize(column(d.n, j)), t = normalize(column(d.t, j));
        d.out[0][j] = static_cast<float>(n.x), d.out[1][j] = static_cast<float>(n.y);
        d.out[2][j] = static_cast<float>(n.z);
        d.out[9][j] = static_cast<float>(t.x), d.out[10][j] = static_cast<float>(t.y);
        d.out[11][j] = static_cast<float>(t.z);
    }
    // store(f.world(local(cos theta, u phi))) for L (record floats 3-5) and V (6-8); cl and cv
    // hold cos theta itself.
    for (int which = 0; which < 2; ++which) {
        const double* uc = which == 0 ? d.cl : d.cv;
        const double* up = which == 0 ? d.pl : d.pv;
        float* const o[3] = {d.out[3 + 3 * which], d.out[4 + 3 * which], d.out[5 + 3 * which]};
        for (size_t j = 0; j < m; ++j) {
            const double ct = uc[j];
            const double st = std::sqrt(std::max(0.0, 1 - ct * ct));
            double sp = 0, cp = 0;
            sinCos2PiSelect(up[j], &sp, &cp);
            const V3 a = normalize({st * cp, st * sp, ct});
            const double sign = which == 0 ? 1.0 : d.sv[j];  // exact: a product with +-1
            const V3 l{a.x * sign, a.y * sign, a.z};
            const V3 w =
                normalize(l.x * column(d.t, j) + l.y * column(d.b, j) + l.z * column(d.n, j));
            o[0][j] = static_cast<float>(w.x), o[1][j] = static_cast<float>(w.y);
            o[2][j] = static_cast<float>(w.z);
        }
    }
}

#if defined(__clang__)
typedef float V8f __attribute__((ext_vector_type(8)));
#define FACET_SHUFFLE8(a, b, i0, i1, i2, i3, i4, i5, i6, i7) \
    __builtin_shufflevector(a, b, i0, i1, i2, i3, i4, i5, i6, i7)
#elif defined(__GNUC__)
typedef float V8f __attribute__((vector_size(32)));
typedef int V8i __attribute__((vector_size(32)));
#define FACET_SHUFFLE8(a, b, i0, i1, i2, i3, i4, i5, i6, i7) \
    __builtin_shuffle(a, b, V8i{i0, i1, i2, i3, i4, i5, i6, i7})
#endif

/// Columns into records: rec[j][f] = col[f][j] for f < fields, j < m. Eight lanes by eight
/// fields at a time by vector shuffles (an 8 x 8 transposition, as the CPU runner's
/// transpose8 in templates/cpp/facet_abi_kernels.h, the other way), each lane's eight floats
/// one vector store; the remaining fields and lanes one float at a time. Only copies: the same
/// bits as storing float by float, in an eighth of the store instructions.
FACET_SAMPLES_CLONES void toRecords(size_t m, const float* const* col, size_t fields,
                                    float* const* rec) {
    size_t j = 0;
#ifdef FACET_SHUFFLE8
    for (; j + 8 <= m; j += 8) {
        size_t t = 0;
        for (; t + 8 <= fields; t += 8) {
            V8f v[8], a[8], b[8];
            for (int k = 0; k < 8; ++k) std::memcpy(&v[k], col[t + k] + j, sizeof(V8f));
            for (int k = 0; k < 8; k += 2) {
                a[k] = FACET_SHUFFLE8(v[k], v[k + 1], 0, 8, 1, 9, 4, 12, 5, 13);
                a[k + 1] = FACET_SHUFFLE8(v[k], v[k + 1], 2, 10, 3, 11, 6, 14, 7, 15);
            }
            for (int k = 0; k < 8; k += 4)
                for (int h = 0; h < 2; ++h) {
                    b[k + 2 * h] = FACET_SHUFFLE8(a[k + h], a[k + h + 2], 0, 1, 8, 9, 4, 5, 12, 13);
                    b[k + 2 * h + 1] =
                        FACET_SHUFFLE8(a[k + h], a[k + h + 2], 2, 3, 10, 11, 6, 7, 14, 15);
                }
            for (int k = 0; k < 4; ++k) {
                const V8f lo = FACET_SHUFFLE8(b[k], b[k + 4], 0, 1, 2, 3, 8, 9, 10, 11);
                const V8f hi = FACET_SHUFFLE8(b[k], b[k + 4], 4, 5, 6, 7, 12, 13, 14, 15);
                std::memcpy(rec[j + k] + t, &lo, sizeof(V8f));
                std::memcpy(rec[j + k + 4] + t, &hi, sizeof(V8f));
            }
        }
        for (; t < fields; ++t)
            for (size_t k = 0; k < 8; ++k) rec[j + k][t] = col[t][j + k];
    }
#endif
    for (; j < m; ++j)
        for (size_t t = 0; t < fields; ++t) rec[j][t] = col[t][j];
}

/// How an edge sample's L or V is made: Local from cos theta and an azimuth in the block's
/// columns; the others lane by lane (Generator::direction).
enum class Dir : uint8_t { Local, CopyN, CopyL, NegL, PlusT, MinusT, Arc, TurnedNegL, Zero };

/// A block of edge samples: DirectionBlock's columns (k[j] the sample's number among the edge
/// samples), each sample's case, how its L and V are made, and the uniforms of those made lane
/// by lane.
struct EdgeBlock {
    static constexpr size_t kB = DirectionBlock::kB;
    DirectionBlock d;
    uint64_t cycle = 1;  // the number of edge cases: an edge sample's frame alternates per cycle
    EdgeCase c[kB];
    Dir dl[kB], dv[kB];
    double x0[kB], x1[kB];
};

constexpr uint64_t kGolden = 0x9E3779B97F4A7C15ull;  // SplitMix64's increment (detmath.h)

/// Draw number c (1-based) of a generator whose state is `state`: next() called c times returns
/// mix64(state + c · kGolden), the additions wrapping as they do there.
inline uint64_t drawOf(uint64_t state, uint64_t c) {
    return detail::mix64(state + c * kGolden);
}

/// Rng(seed, stream, index[j])'s state, per lane.
FACET_SAMPLES_CLONES void streamStates(size_t m, uint64_t seed, uint64_t stream,
                                       const uint64_t* index, uint64_t* state) {
    for (size_t j = 0; j < m; ++j)
        state[j] = detail::mix64(
            seed ^ detail::mix64(stream * 0xD1B54A32D192ED03ull ^ detail::mix64(index[j] + 1)));
}

/// Rng::open01 of each lane's draw number draw[j] + after (drawOf). With `stratum`: (stratum[j] +
/// that draw) / n, a stratified value.
FACET_SAMPLES_CLONES void uniforms(size_t m, const uint64_t* state, const uint64_t* draw,
                                   uint64_t after, const uint64_t* stratum, double n, double* out) {
    for (size_t j = 0; j < m; ++j) {
        const uint64_t x = drawOf(state[j], draw[j] + after);
        // x >> 11 < 2^53 and a stratum < 2^53: exact conversions, through int64 as through
        // uint64 (which has no vector instruction before AVX-512).
        const double u = (static_cast<double>(static_cast<int64_t>(x >> 11)) + 0.5) * 0x1p-53;
        out[j] = stratum ? (static_cast<double>(static_cast<int64_t>(stratum[j])) + u) / n : u;
    }
}

/// One pass of Permutation's four rounds over [0, mask], in lanes of U; cycle walking repeats it
/// until the value is back in [0, n). It ends from inside [0, n) (the cycle through i returns
/// there); from outside it might never (a cycle wholly in [n, mask]), and no caller starts there.
/// With a domain of at most 32 bits (mask < 2^32) every value and every masked product fits in
/// 32 bits, and the low 32 bits of a product depend only on the low 32 bits of its factors, so
/// uint32_t lanes give the uint64_t bits (twice the lanes per vector, and a 32-bit multiply
/// where the 64-bit one has no vector instruction before AVX-512).
template <typename U>
inline U roundsIn(U i, const U (&key)[4], U mask, int shift) {
    for (int round = 0; round < 4; ++round) {
        const U k = key[round];
        i = (i ^ k) & mask;
        i = static_cast<U>(i * (k | 1)) & mask;
        i ^= i >> shift;
    }
    return i;
}

/// The permutation of each lane's k[j] (< n, m <= DirectionBlock::kB): a pass of rounds on
/// every lane, then, while any lane is outside [0, n), a pass on every lane that keeps the
/// new value only where the old one was outside (each lane walks its own cycle exactly as
/// Permutation does; a whole-block pass has no per-lane branch and no list to build, and
/// ~log(m) / log(1 / (1 - n / (mask + 1))) passes finish a block).
template <typename U>
inline void permutedIn(size_t m, const Permutation& p, const Permutation::Keys& keys,
                       const uint64_t* k, uint64_t* out) {
    // Locals: the loops' stores could otherwise alias them.
    const U mask = static_cast<U>(p.mask), n = static_cast<U>(p.n);
    const int shift = p.shift;
    U key[4];
    for (int r = 0; r < 4; ++r) key[r] = static_cast<U>(keys.k[r]);
    U v[DirectionBlock::kB];
    U outside = 0;
    for (size_t j = 0; j < m; ++j) {
        v[j] = roundsIn<U>(static_cast<U>(k[j]), key, mask, shift);
        outside |= v[j] >= n ? 1 : 0;
    }
    while (outside) {
        outside = 0;
        for (size_t j = 0; j < m; ++j) {
            const U w = roundsIn<U>(v[j], key, mask, shift);
            v[j] = v[j] >= n ? w : v[j];
            outside |= v[j] >= n ? 1 : 0;
        }
    }
    for (size_t j = 0; j < m; ++j) out[j] = v[j];
}

FACET_SAMPLES_CLONES void permuted(size_t m, const Permutation& p, const Permutation::Keys& keys,
                                   const uint64_t* k, uint64_t* out) {
    if (p.mask <= 0xFFFFFFFFull)
        permutedIn<uint32_t>(m, p, keys, k, out);
    else
        permutedIn<uint64_t>(m, p, keys, k, out);
}

/// LaneSampler's log-uniform values lo · exp2Det(u · log2_ratio) per lane, exp2Det's
/// ldexp(p, e) as p · 2^e (the same correctly rounded result where 2^e is a normal double);
/// `slow[j]` marks a lane whose e is outside that range, for the caller to compute as
/// LaneSampler does.
FACET_SAMPLES_CLONES void logUniformValues(size_t m, double lo, double log2_ratio, const double* u,
                                           double* out, bool* slow) {
    for (size_t j = 0; j < m; ++j) {
        const double y = u[j] * log2_ratio;
        const double e = std::floor(y + 0.5);
        const double x = (y - e) * detail::kLn2;
        double p = 1;
        for (int k = 18; k >= 1; --k) p = 1 + x * p / k;
        const double ec = std::min(std::max(e, -1022.0), 1023.0);
        const uint64_t bits =
            static_cast<uint64_t>(static_cast<int64_t>(static_cast<int>(ec)) + 1023) << 52;
        double scale;
        std::memcpy(&scale, &bits, sizeof scale);
        out[j] = lo * (p * scale);
        slow[j] = e != ec;
    }
}

/// LaneSampler's uniform values lo + u · (hi - lo), clamped to the range, per lane.
FACET_SAMPLES_CLONES void linearValues(size_t m, const LaneSampler& ls, const double* u,
                                       double* out) {
    const LaneSampler s = ls;  // a local: the stores could otherwise alias it
    for (size_t j = 0; j < m; ++j) out[j] = s.clamp(s.lo + u[j] * (s.hi - s.lo));
}

// ---- Stream version 2: samples in float, the stratified ones from a lattice (samples.h).

// v2's draws are the sweep stream's (facet/sweep.h): sweepHash, the lowbias32 mixer, and draw
// c of a key, sweepDraw(key, c) = sweepHash(key + c * 0x9E3779B9).
/// The top 23 bits of a hash as a float in (0, 1): (2m + 1) 2^-24, exact.
inline float unitF(uint32_t h) {
    return static_cast<float>(static_cast<int32_t>((h >> 9) * 2 + 1)) * 0x1p-24f;
}
/// A lattice coordinate (a 0.64 fixed-point fraction) as a float in (0, 1): its top 23 bits,
/// (2m + 1) 2^-24, exact; as a double: its top 52 bits, (2m + 1) 2^-53, exact.
inline float latticeF(uint64_t x) {
    return static_cast<float>(static_cast<int32_t>((x >> 41) * 2 + 1)) * 0x1p-24f;
}
inline double latticeD(uint64_t x) {
    return static_cast<double>(static_cast<int64_t>((x >> 12) * 2 + 1)) * 0x1p-53;
}

/// sin and cos of 2 pi u in float, from + - * / and floor only (the same bits everywhere): u
/// reduced to the nearest quarter turn q and r = u - q / 4 in [-1/8, 1/8] (exact), x = 2 pi r,
/// Taylor polynomials to x^7 and x^8 (truncation below 4e-7 and 3e-8 on |x| <= pi / 4), the
/// quadrant by selects. These make directions, which are normalized after: an azimuth off by
/// 4e-7 radians is still a uniform azimuth.
inline void sinCos2PiF(float u, float* s, float* c) {
    const float q = std::floor(u * 4.0f + 0.5f);
    const float x = (u - q * 0.25f) * 6.28318530717958648f;
    const float x2 = x * x;
    const float sx = x * (1.0f + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040))));
    const float cx =
        1.0f + x2 * (-0.5f + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320))));
    const float quadrant = q - 4.0f * std::floor(q * 0.25f);
    *s = quadrant == 0 ? sx : quadrant == 1 ? cx : quadrant == 2 ? -sx : -cx;
    *c = quadrant == 0 ? cx : quadrant == 1 ? -sx : quadrant == 2 ? -cx : sx;
}

/// A float vector for v2's directions.
struct V3f {
    float x = 0, y = 0, z = 0;
};
inline V3f operator+(V3f a, V3f b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3f operator*(float k, V3f a) {
    return {k * a.x, k * a.y, k * a.z};
}
inline float dotF(V3f a, V3f b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3f crossF(V3f a, V3f b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// v times one correctly rounded reciprocal of its length (v1 divides three times in double).
inline V3f normalizeF(V3f a) {
    const float r = 1.0f / std::sqrt(dotF(a, a));
    return {a.x * r, a.y * r, a.z * r};
}

constexpr float kMinCosF = static_cast<float>(kMinCos);

/// A block of v2 samples in columns (stratified, or edge samples: Generator::edgeBlockV2): the
/// frame's draws and L's and V's cos theta and azimuth (lattice coordinates, or the edge
/// cases' values).
struct StratifiedV2 {
    static constexpr size_t kB = DirectionBlock::kB;
    float uz[kB], ua[kB], ub[kB];          // the random frame's draws
    float cl[kB], pl[kB], cv[kB], pv[kB];  // cos theta's and the azimuths' coordinates
    uint32_t axis_code[kB];                // an axis frame's draw; used where axis[j]
    int32_t axis[kB];                      // 1: an axis frame (32 bits, as the floats: vectorizes)
    uint32_t key[kB];                      // the lane's hash key (HashDraws)
    float sv[kB];  // 1, or -1 where V's local x and y are negated (an opposite edge case)
    // cos theta = offset + scale * cl (cv): the stratified range [1e-5, 1], or as given (edges).
    float cos_offset = kMinCosF, cos_scale = 1.0f - kMinCosF;
};

/// v2's frame as directionsV2 made it, for the edge directions made lane by lane.
struct FrameV2 {
    static constexpr size_t kB = DirectionBlock::kB;
    float n[3][kB], t[3][kB], b[3][kB];
};

/// Draw c of a v2 key (sweepDraw) as a double uniform in (0, 1), exact.
inline double drawUnit(uint32_t key, uint32_t c) {
    return (static_cast<double>(sweepDraw(key, c)) + 0.5) * 0x1p-32;
}
/// Draws c = 1, 2, ... of a v2 lane (drawUnit), in order.
struct HashDraws {
    uint32_t key = 0, c = 0;
    double open01() { return drawUnit(key, ++c); }
};

/// v2's directions of a block, into d->out (record order N, L, V, T), every step a loop over
/// the block in float (sixteen lanes to a vector with AVX-512): the frame N from (z, azimuth)
/// and T from the helper axis turned by its own azimuth, as v1 but in float with one reciprocal
/// per normalization; one in eight frames (axis[j]) one of the 48 signed axis permutations
/// (exact); L and V from cos theta and azimuth in that frame, normalized.
FACET_SAMPLES_CLONES __attribute__((noinline)) void directionsV2(const StratifiedV2* in,
                                                                 DirectionBlock* blk,
                                                                 FrameV2* frame) {
    const StratifiedV2& v = *in;
    DirectionBlock& d = *blk;
    const size_t m = d.m;
    constexpr size_t kB = DirectionBlock::kB;
    float n[3][kB], t[3][kB], b[3][kB], nf[3][kB], tf[3][kB], bf[3][kB];
    for (size_t j = 0; j < m; ++j) {
        const float z = 2.0f * v.uz[j] - 1.0f;
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        float s = 0, c = 0;
        sinCos2PiF(v.ua[j], &s, &c);
        const V3f nn = normalizeF({r * c, r * s, z});
        const float ax = std::fabs(nn.x), ay = std::fabs(nn.y), az = std::fabs(nn.z);
        const float hx = ax <= ay ? (ax <= az ? 1.0f : 0.0f) : 0.0f;
        const float hy = hx == 0 ? (ay <= az ? 1.0f : 0.0f) : 0.0f;
        const V3f a{hx, hy, 1.0f - hx - hy};
        // The helper axis less its component along N, and N x that: perpendicular, of the
        // same length; turned by the azimuth and normalized once.
        const V3f t0 = a + (-dotF(a, nn)) * nn;
        const V3f b0 = crossF(nn, t0);
        sinCos2PiF(v.ub[j], &s, &c);
        const V3f tt = normalizeF(c * t0 + s * b0);
        const V3f bb = crossF(nn, tt);
        n[0][j] = nn.x, n[1][j] = nn.y, n[2][j] = nn.z;
        t[0][j] = tt.x, t[1][j] = tt.y, t[2][j] = tt.z;
        b[0][j] = bb.x, b[1][j] = bb.y, b[2][j] = bb.z;
    }
    // The axis frames: N along one axis and T along another, one of the six ordered pairs
    // (code % 6: (z, x), (z, y), (x, y), (x, z), (y, z), (y, x)), signs from bits 8 and 9; by
    // selects in loops of their own, so that every loop vectorizes.
    float an[3][kB], at[3][kB];
    for (size_t j = 0; j < m; ++j) {
        const uint32_t code = v.axis_code[j], pair = code % 6;
        const float sn = (code >> 8) & 1 ? -1.0f : 1.0f, st = (code >> 9) & 1 ? -1.0f : 1.0f;
        an[0][j] = pair - 2 < 2 ? sn : 0.0f, an[1][j] = pair >= 4 ? sn : 0.0f;
        an[2][j] = pair < 2 ? sn : 0.0f;
        at[0][j] = pair == 0 ? st : pair == 5 ? st : 0.0f, at[1][j] = pair - 1 < 2 ? st : 0.0f;
        at[2][j] = pair - 3 < 2 ? st : 0.0f;
    }
    // Blended by 1 and 0 (exact: the frames are finite): selects into the arrays read would be
    // masked stores, which do not vectorize here. Locals throughout: the loops' stores into
    // *blk could alias what they read, and the vector loops would not run.
    for (size_t j = 0; j < m; ++j) {
        const V3f na{an[0][j], an[1][j], an[2][j]}, ta{at[0][j], at[1][j], at[2][j]};
        const V3f ba = crossF(na, ta);
        const float w = static_cast<float>(v.axis[j]), o = 1.0f - w;
        nf[0][j] = w * na.x + o * n[0][j], nf[1][j] = w * na.y + o * n[1][j];
        nf[2][j] = w * na.z + o * n[2][j];
        tf[0][j] = w * ta.x + o * t[0][j], tf[1][j] = w * ta.y + o * t[1][j];
        tf[2][j] = w * ta.z + o * t[2][j];
        bf[0][j] = w * ba.x + o * b[0][j], bf[1][j] = w * ba.y + o * b[1][j];
        bf[2][j] = w * ba.z + o * b[2][j];
    }
    for (size_t j = 0; j < m; ++j)
        for (int k = 0; k < 3; ++k) d.out[k][j] = nf[k][j], d.out[9 + k][j] = tf[k][j];
    if (frame)
        for (int k = 0; k < 3; ++k)
            for (size_t j = 0; j < m; ++j)
                frame->n[k][j] = nf[k][j], frame->t[k][j] = tf[k][j], frame->b[k][j] = bf[k][j];
    const float offset = v.cos_offset, scale = v.cos_scale;
    for (int which = 0; which < 2; ++which) {
        const float* uc = which == 0 ? v.cl : v.cv;
        const float* up = which == 0 ? v.pl : v.pv;
        float* const o[3] = {d.out[3 + 3 * which], d.out[4 + 3 * which], d.out[5 + 3 * which]};
        for (size_t j = 0; j < m; ++j) {
            const float ct = offset + scale * uc[j];
            const float st = std::sqrt(std::max(0.0f, 1.0f - ct * ct));
            float sp = 0, cp = 0;
            sinCos2PiF(up[j], &sp, &cp);
            const float sign = which == 0 ? 1.0f : v.sv[j];  // exact: a product with +-1
            const V3f w = normalizeF((st * cp * sign) * V3f{tf[0][j], tf[1][j], tf[2][j]} +
                                     (st * sp * sign) * V3f{bf[0][j], bf[1][j], bf[2][j]} +
                                     ct * V3f{nf[0][j], nf[1][j], nf[2][j]});
            o[0][j] = w.x, o[1][j] = w.y, o[2][j] = w.z;
        }
    }
}

/// v2's lattice coordinates of a block's lanes in one dimension: frac(shift + k alpha) in 0.64
/// fixed point (the products and sums wrap modulo 2^64) for the consecutive ranks k = k0 + j:
/// `start` is shift + k0 alpha, steps[j] = j alpha. As floats (latticeF) or, with `wide`, as
/// doubles (latticeD).
FACET_SAMPLES_CLONES void latticeColumn(size_t m, uint64_t start, const uint64_t* steps, float* out,
                                        double* wide) {
    if (wide)
        for (size_t j = 0; j < m; ++j) wide[j] = latticeD(start + steps[j]);
    else
        for (size_t j = 0; j < m; ++j) out[j] = latticeF(start + steps[j]);
}

/// v2's frame draws of a block's lanes: 32-bit hashes of each lane's index and the seed.
FACET_SAMPLES_CLONES void frameDrawsV2(size_t m, const uint64_t* index, const uint64_t* k,
                                       uint32_t seed32, StratifiedV2* out) {
    StratifiedV2& v = *out;
    for (size_t j = 0; j < m; ++j) {
        const uint64_t i = index[j];
        const uint32_t key = sweepHash(static_cast<uint32_t>(i) ^
                                       sweepHash(static_cast<uint32_t>(i >> 32) ^ seed32));
        v.uz[j] = unitF(sweepDraw(key, 1));
        v.ua[j] = unitF(sweepDraw(key, 2));
        v.ub[j] = unitF(sweepDraw(key, 3));
        v.axis_code[j] = sweepDraw(key, 4);
        v.key[j] = key;
        v.sv[j] = 1.0f;
        v.axis[j] = k[j] % 8 == 0;
    }
}

/// Draw `c` of each lane's key (drawUnit), into out.
FACET_SAMPLES_CLONES void hashUniforms(size_t m, const uint32_t* key, uint32_t c, double* out) {
    for (size_t j = 0; j < m; ++j) out[j] = drawUnit(key[j], c);
}

/// The increments of v2's lattice: Roberts' R-sequence in `dims` dimensions (M. Roberts, "The
/// unreasonable effectiveness of quasirandom sequences", 2018): phi the positive root of
/// x^(dims + 1) = x + 1, alpha_d = phi^-(d + 1), as 0.64 fixed-point fractions. Newton's method in
/// double from + - * / only: the same increments everywhere.
std::vector<uint64_t> latticeIncrements(size_t dims) {
    double phi = 2;
    for (int it = 0; it < 60; ++it) {
        double p = 1;  // phi^dims
        for (size_t e = 0; e < dims; ++e) p *= phi;
        phi -= (p * phi - phi - 1) / ((static_cast<double>(dims) + 1) * p - 1);
    }
    std::vector<uint64_t> alpha;
    double a = 1;
    for (size_t d = 0; d < dims; ++d) {
        a /= phi;  // in (0, 1): a times 2^64 is below 2^64 and exact
        alpha.push_back(static_cast<uint64_t>(a * 0x1p64));
    }
    return alpha;
}

class Generator {
  public:
    // `strata`: the number of stratified samples (the Latin hypercube's size).
    Generator(const std::vector<ParamSpec>& params, uint64_t seed, uint64_t strata,
              SampleStream stream)
        : params_(params), seed_(seed), perm_(strata), stream_(stream) {
        for (const ParamSpec& p : params)
            for (uint32_t lane = 0; lane < p.lanes(); ++lane)
                lanes_.emplace_back(p, static_cast<int>(lane));
        // One dimension per cosine and azimuth of L and V, then per non-bool parameter lane.
        size_t dims = 4;
        for (const ParamSpec& p : params)
            if (p.type != Type::Bool) dims += p.lanes();
        for (uint64_t d = 0; d < dims; ++d)
            keys_.push_back(Permutation::roundKeys(seed_ ^ detail::mix64(d + 101)));
        if (stream_ == SampleStream::V2) {
            alpha_ = latticeIncrements(dims);
            for (uint64_t d = 0; d < dims; ++d) {
                shift_.push_back(detail::mix64(seed_ ^ detail::mix64(d + 201)));
                for (uint64_t j = 0; j < DirectionBlock::kB; ++j) steps_.push_back(j * alpha_[d]);
            }
        }
    }

    /// Stratified samples: blk->index[j] the sample, blk->k[j] its rank among the stratified
    /// ones, blk->rec[j] its record, for j < blk->m. What stratified sampling draws, in columns:
    /// each lane's draws are numbered as one generator per sample makes them (the frame's one or
    /// three, then one per dimension), so the values are those of a sample drawn alone.
    void stratifiedBlock(DirectionBlock* blk) const {
        if (stream_ == SampleStream::V2) return stratifiedBlockV2(blk);
        DirectionBlock& d = *blk;
        const size_t m = d.m;
        streamStates(m, seed_, 1, d.index, d.state);
        for (size_t j = 0; j < m; ++j) {
            d.axis[j] = d.k[j] % 8 == 0;
            d.draw[j] = d.axis[j] ? 1 : 3;  // the frame's draws
        }
        axisFrames(&d);
        frameDraws(&d);
        // One stratified value per dimension: (its stratum + a draw) / n.
        const double n = static_cast<double>(perm_.n);
        size_t dim = 0;
        auto column = [&](double* out) {
            uint64_t stratum[DirectionBlock::kB];
            if (perm_.n <= 1)
                std::fill(stratum, stratum + m, uint64_t{0});
            else
                permuted(m, perm_, keys_[dim], d.k, stratum);
            uniforms(m, d.state, d.draw, 1 + dim, stratum, n, out);
            ++dim;
        };
        column(d.cl), column(d.pl), column(d.cv), column(d.pv);
        for (size_t j = 0; j < m; ++j) {
            d.cl[j] = stratCos(d.cl[j]), d.cv[j] = stratCos(d.cv[j]);
            d.sv[j] = 1;
        }
        directionsOf(&d);
        parameterColumns(
            &d, [&](int bool_number, size_t, float* col) { alternatingBools(d, bool_number, col); },
            [&](size_t, double* u) { column(u); });
        toRecords(m, d.fields.data(), d.fields.size(), d.rec);
    }

    /// Edge samples: blk->d.index[j] the sample, blk->d.k[j] its number among the edge samples,
    /// blk->c[j] its case, blk->d.rec[j] its record. A sample's generator is Rng(seed, 2, index)
    /// and its draws are, in order: the frame's (one for an axis frame, three for a random one),
    /// one per parameter lane, then the region's. The frames, parameters and every direction of
    /// the form store(f.world(local(cos theta, u phi))) are computed in columns; the directions
    /// made otherwise (copies, the opposite turned off -L, the tangent-plane arc) and the
    /// endpoints lane by lane after them.
    void edgeBlock(EdgeBlock* blk) const {
        if (stream_ == SampleStream::V2) return edgeBlockV2(blk);
        EdgeBlock& e = *blk;
        DirectionBlock& d = e.d;
        const size_t m = d.m;
        streamStates(m, seed_, 2, d.index, d.state);
        for (size_t j = 0; j < m; ++j) {
            d.axis[j] = (d.k[j] / e.cycle) % 2 == 0;
            d.draw[j] = d.axis[j] ? 1 : 3;
        }
        axisFrames(&d);
        frameDraws(&d);
        for (size_t j = 0; j < m; ++j) regionDraws(&e, j);
        directionsOf(&d);
        // The parameters: one draw per lane, a bool's the draw's top bit.
        parameterColumns(
            &d,
            [&](int, size_t lane_index, float* col) {
                for (size_t j = 0; j < m; ++j)
                    col[j] =
                        static_cast<float>(drawOf(d.state[j], d.draw[j] + 1 + lane_index) >> 63);
            },
            [&](size_t lane_index, double* u) {
                uniforms(m, d.state, d.draw, 1 + lane_index, nullptr, 1, u);
            });
        // Every field from the columns; an L or V not made from local coordinates (its column
        // holds a direction computed and not kept) is overwritten below.
        toRecords(m, d.fields.data(), d.fields.size(), d.rec);
        for (size_t j = 0; j < m; ++j)
            finishEdge(e, j,
                       {{d.t[0][j], d.t[1][j], d.t[2][j]},
                        {d.b[0][j], d.b[1][j], d.b[2][j]},
                        {d.n[0][j], d.n[1][j], d.n[2][j]}});
    }

  private:
    /// Stream v2's edge samples: v1's cases, frames (axis-aligned in alternate cycles) and
    /// directions made the same ways, from a lane's HashDraws (a 32-bit key from its index and
    /// the seed): draws 1-3 the frame's, 4 an axis frame's, then one per parameter lane, then
    /// the region's (regionDrawsFrom); directions from cos theta and azimuth in float
    /// (directionsV2), the others lane by lane as v1 makes them, in double from v2's frame.
    void edgeBlockV2(EdgeBlock* blk) const {
        EdgeBlock& e = *blk;
        DirectionBlock& d = e.d;
        const size_t m = d.m;
        StratifiedV2 v;
        frameDrawsV2(m, d.index, d.k, static_cast<uint32_t>(detail::mix64(seed_ ^ 0xED6E5)), &v);
        for (size_t j = 0; j < m; ++j) {
            v.axis[j] = (d.k[j] / e.cycle) % 2 == 0;
            HashDraws draws{v.key[j], static_cast<uint32_t>(4 + lanes_.size())};
            regionDrawsFrom(&e, j, draws);
            v.cl[j] = static_cast<float>(d.cl[j]), v.pl[j] = static_cast<float>(d.pl[j]);
            v.cv[j] = static_cast<float>(d.cv[j]), v.pv[j] = static_cast<float>(d.pv[j]);
            v.sv[j] = static_cast<float>(d.sv[j]);
        }
        v.cos_offset = 0.0f, v.cos_scale = 1.0f;  // cos theta as given
        FrameV2 frame;
        directionsV2(&v, &d, &frame);
        // The parameters: draw 5 + lane of each lane's key, a bool's its top bit.
        auto draws = [&](size_t lane_index, double* u) {
            hashUniforms(m, v.key, static_cast<uint32_t>(5 + lane_index), u);
        };
        parameterColumns(
            &d,
            [&](int, size_t lane_index, float* col) {
                double u[DirectionBlock::kB];
                draws(lane_index, u);
                for (size_t j = 0; j < m; ++j) col[j] = u[j] < 0.5 ? 0.0f : 1.0f;
            },
            draws);
        toRecords(m, d.fields.data(), d.fields.size(), d.rec);
        for (size_t j = 0; j < m; ++j) {
            auto column = [&](const float(*c)[DirectionBlock::kB]) {
                return V3{c[0][j], c[1][j], c[2][j]};
            };
            finishEdge(e, j, {column(frame.t), column(frame.b), column(frame.n)});
        }
    }

    // Edge lane j's record after its columns are written: its L and V made otherwise than from
    // local coordinates (in frame f), and its parameter endpoints.
    void finishEdge(const EdgeBlock& e, size_t j, const Frame& f) const {
        float* rec = e.d.rec[j];
        direction(e.dl[j], f, e.x0[j], e.x1[j], rec, rec + kL);
        direction(e.dv[j], f, e.x0[j], e.x1[j], rec, rec + kV);
        const Region r = e.c[j].region;
        if (r == Region::ParamLow || r == Region::ParamHigh)
            endpoints(r == Region::ParamHigh, e.c[j].variant, rec);
    }

    /// Stream v2's stratified samples: sample k's (its rank among the stratified ones) every
    /// stratified dimension is the lattice point frac(shift_d + k alpha_d) (alpha_ the
    /// R-sequence's increments, shift_ a function of the seed), in place of v1's Latin
    /// hypercube stratum and draw; its frame's draws are 32-bit hashes of its index and the
    /// seed; directions in float (directionsV2); parameters by LaneSampler from the lattice
    /// coordinate in double, bools as v1.
    void stratifiedBlockV2(DirectionBlock* blk) const {
        DirectionBlock& d = *blk;
        const size_t m = d.m;
        StratifiedV2 v;
        frameDrawsV2(m, d.index, d.k, static_cast<uint32_t>(detail::mix64(seed_ ^ 0x5EED)), &v);
        // A block's stratified samples have consecutive ranks (generateSampleRange).
        size_t dim = 0;
        auto coordinates = [&](float* out, double* wide) {
            latticeColumn(m, shift_[dim] + d.k[0] * alpha_[dim],
                          steps_.data() + dim * DirectionBlock::kB, out, wide);
            ++dim;
        };
        for (float* col : {v.cl, v.pl, v.cv, v.pv}) coordinates(col, nullptr);
        directionsV2(&v, &d, nullptr);
        parameterColumns(
            &d, [&](int bool_number, size_t, float* col) { alternatingBools(d, bool_number, col); },
            [&](size_t, double* u) { coordinates(nullptr, u); });
        toRecords(m, d.fields.data(), d.fields.size(), d.rec);
    }

    // A block's parameter columns, lane by lane in record order: a bool lane by
    // boolColumn(its number among the bools, lane index, column), any other from its uniforms,
    // uniformsOf(lane index, u), as LaneSampler computes them. The uniforms are asked for in
    // lane order (a stratified dimension each, in the order the dimensions are numbered).
    template <typename Bools, typename Uniforms>
    void parameterColumns(DirectionBlock* blk, Bools boolColumn, Uniforms uniformsOf) const {
        DirectionBlock& d = *blk;
        int bools = 0;
        size_t lane_index = 0;
        double u[DirectionBlock::kB];
        for (const ParamSpec& p : params_) {
            for (uint32_t lane = 0; lane < p.lanes(); ++lane, ++lane_index) {
                float* col = d.params + lane_index * DirectionBlock::kB;
                if (p.type == Type::Bool) {
                    boolColumn(bools++, lane_index, col);
                    continue;
                }
                uniformsOf(lane_index, u);
                laneValues(lanes_[lane_index], d.m, u, col);
            }
        }
    }
    // A stratified block's bool number b: bit b mod 32 of each lane's rank (samples.h: bools
    // alternate).
    static void alternatingBools(const DirectionBlock& d, int b, float* col) {
        const int bit = b % 32;
        for (size_t j = 0; j < d.m; ++j) col[j] = static_cast<float>((d.k[j] >> bit) & 1);
    }

    // The axis frames of a block's lanes that have one, drawn from each lane's generator (its
    // state in d.state, streamStates's).
    static void axisFrames(DirectionBlock* blk) {
        DirectionBlock& d = *blk;
        for (size_t j = 0; j < d.m; ++j) {
            if (!d.axis[j]) continue;
            Rng rng(d.state[j]);
            const Frame f = axisFrame(rng);
            d.axis_t[0][j] = f.t.x, d.axis_t[1][j] = f.t.y, d.axis_t[2][j] = f.t.z;
            d.axis_b[0][j] = f.b.x, d.axis_b[1][j] = f.b.y, d.axis_b[2][j] = f.b.z;
            d.axis_n[0][j] = f.n.x, d.axis_n[1][j] = f.n.y, d.axis_n[2][j] = f.n.z;
        }
    }
    // randomFrame's three draws (on an axis frame's lane: a frame that is not kept).
    static void frameDraws(DirectionBlock* blk) {
        DirectionBlock& d = *blk;
        static constexpr uint64_t kNone[DirectionBlock::kB] = {};
        uniforms(d.m, d.state, kNone, 1, nullptr, 1, d.uz);
        uniforms(d.m, d.state, kNone, 2, nullptr, 1, d.ua);
        uniforms(d.m, d.state, kNone, 3, nullptr, 1, d.ub);
    }

    // A parameter lane's values from its uniforms, as LaneSampler computes them, into its
    // column.
    static void laneValues(const LaneSampler& ls, size_t m, const double* u, float* col) {
        double v[DirectionBlock::kB];
        if (ls.log_uniform) {
            bool slow[DirectionBlock::kB];
            logUniformValues(m, ls.lo, ls.log2_ratio, u, v, slow);
            for (size_t j = 0; j < m; ++j) v[j] = slow[j] ? ls(u[j]) : ls.clamp(v[j]);
        } else {
            linearValues(m, ls, u, v);
        }
        for (size_t j = 0; j < m; ++j) col[j] = static_cast<float>(v[j]);
    }

    // The region's draws of edge lane j (after the frame's and the parameters'), and how its L
    // and V are made: cos theta and the azimuth uniform in d.cl, d.pl (L) and d.cv, d.pv (V) for
    // Dir::Local, the uniforms of the others in x0, x1.
    void regionDraws(EdgeBlock* blk, size_t j) const {
        Rng rng(blk->d.state[j]);                  // Rng(seed, 2, index)'s state (streamStates)
        rng.skip(blk->d.draw[j] + lanes_.size());  // the frame's and the parameters' draws
        regionDrawsFrom(blk, j, rng);
    }
    // The same from the draws of `rng` (v1's Rng, or v2's HashDraws).
    template <typename Draws>
    void regionDrawsFrom(EdgeBlock* blk, size_t j, Draws& rng) const {
        EdgeBlock& e = *blk;
        DirectionBlock& d = e.d;
        const int v = e.c[j].variant;
        Dir& dl = e.dl[j];
        Dir& dv = e.dv[j];
        dl = dv = Dir::Local;
        d.sv[j] = 1;
        auto at = [&](double cos_theta, double* ct, double* up) {
            *ct = cos_theta;
            *up = rng.open01();
        };
        auto upper = [&](double* ct, double* up) { at(stratCos(rng.open01()), ct, up); };
        // 0: the direction is T; 1: -T; 2: at a random angle in (-90, 90) degrees from N
        // towards T.
        auto tangent = [&](Dir* dir) {
            *dir = v == 0 ? Dir::PlusT : v == 1 ? Dir::MinusT : Dir::Arc;
            if (v >= 2) e.x0[j] = rng.open01();
        };
        switch (e.c[j].region) {
            case Region::GrazingL:
                at(kGrazing[v], &d.cl[j], &d.pl[j]);
                upper(&d.cv[j], &d.pv[j]);
                break;
            case Region::GrazingV:
                upper(&d.cl[j], &d.pl[j]);
                at(kGrazing[v], &d.cv[j], &d.pv[j]);
                break;
            case Region::GrazingBoth:
                at(kGrazing[v], &d.cl[j], &d.pl[j]);
                at(kGrazing[v], &d.cv[j], &d.pv[j]);
                break;
            case Region::MirrorLV:
                // 0: L = N; else L at a random or fixed angle; V = L.
                if (v == 0) {
                    dl = Dir::CopyN;
                } else {
                    const double cos_theta = v == 1 ? stratCos(rng.open01()) : v == 2 ? 1e-4 : 0;
                    at(cos_theta, &d.cl[j], &d.pl[j]);
                }
                dv = Dir::CopyL;
                break;
            case Region::Opposite:
                // 0: V = -L exactly; 1: the same on the horizon; 2: V = -L turned by 1e-4 rad;
                // 3: NoL = NoV = 1e-4 with opposite azimuths (L + V along N).
                if (v == 0 || v == 1) {
                    if (v == 0)
                        upper(&d.cl[j], &d.pl[j]);
                    else
                        at(0, &d.cl[j], &d.pl[j]);
                    dv = Dir::NegL;
                } else if (v == 2) {
                    upper(&d.cl[j], &d.pl[j]);
                    e.x0[j] = rng.open01(), e.x1[j] = rng.open01();
                    dv = Dir::TurnedNegL;
                } else {
                    at(1e-4, &d.cl[j], &d.pl[j]);
                    d.cv[j] = d.cl[j], d.pv[j] = d.pl[j], d.sv[j] = -1;
                }
                break;
            case Region::TangentParallelL:
                tangent(&dl);
                upper(&d.cv[j], &d.pv[j]);
                break;
            case Region::TangentParallelV:
                upper(&d.cl[j], &d.pl[j]);
                tangent(&dv);
                break;
            case Region::ParamLow:
            case Region::ParamHigh:
                upper(&d.cl[j], &d.pl[j]);
                upper(&d.cv[j], &d.pv[j]);
                break;
            default:  // not a region of edgeCases()
                dl = dv = Dir::Zero;
                break;
        }
        if (dl != Dir::Local) d.cl[j] = d.pl[j] = 0;  // computed, not kept
        if (dv != Dir::Local) d.cv[j] = d.pv[j] = 0;
    }

    // A direction made otherwise than from local coordinates, into `out` (L or V of `rec`; L is
    // made first).
    static void direction(Dir dir, const Frame& f, double x0, double x1, float* rec, float* out) {
        float* l = rec + kL;
        switch (dir) {
            case Dir::Local:
                break;
            case Dir::CopyN:
                copy3(out, rec + kN, 1);
                break;
            case Dir::CopyL:
                copy3(out, l, 1);
                break;
            case Dir::NegL:
                copy3(out, l, -1);
                break;
            case Dir::PlusT:
            case Dir::MinusT:
                copy3(out, rec + kT, dir == Dir::PlusT ? 1.0f : -1.0f);
                break;
            case Dir::Arc: {
                double s = 0, c = 0;
                detail::sinCos2Pi((x0 - 0.5) / 2, &s, &c);
                store(out, f.world({s, 0, c}));
                break;
            }
            case Dir::TurnedNegL: {
                const V3 lf = reload(l);
                // A random unit vector perpendicular to L.
                V3 p = f.world(local(2 * x0 - 1, x1));
                p = normalize(p + (-dot(p, lf) / dot(lf, lf)) * lf);
                store(out, (-1.0) * lf + 1e-4 * p);
                break;
            }
            case Dir::Zero:
                std::fill(out, out + 3, 0.0f);
                break;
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
                if (set) *out = static_cast<float>(high ? paramHigh(p, ln) : paramLow(p, ln));
            }
        }
    }
    const std::vector<ParamSpec>& params_;
    uint64_t seed_;
    Permutation perm_;
    std::vector<LaneSampler> lanes_;       // every parameter lane, in record order
    std::vector<Permutation::Keys> keys_;  // per stratified dimension
    SampleStream stream_;
    // v2, per stratified dimension: the lattice's increment and shift, and j times the
    // increment for j < DirectionBlock::kB.
    std::vector<uint64_t> alpha_, shift_, steps_;
};

}  // namespace

const char* sampleStreamName(SampleStream s) {
    return s == SampleStream::V2 ? "v2" : "v1";
}

bool parseSampleStream(const std::string& text, SampleStream* out) {
    if (text == "1" || text == "v1") return *out = SampleStream::V1, true;
    if (text == "2" || text == "v2") return *out = SampleStream::V2, true;
    return false;
}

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

SampleSet generateSamples(const std::vector<ParamSpec>& params, size_t count, uint64_t seed,
                          SampleStream stream) {
    return generateSampleRange(params, count, seed, 0, count, stream);
}

SampleSet generateSampleRange(const std::vector<ParamSpec>& params, size_t count, uint64_t seed,
                              size_t first, size_t n, SampleStream stream) {
    SampleSet set;
    generateSampleRange(params, count, seed, first, n, &set, stream);
    return set;
}

void generateSampleRange(const std::vector<ParamSpec>& params, size_t count, uint64_t seed,
                         size_t first, size_t n, SampleSet* out, SampleStream stream) {
    SampleSet& set = *out;
    set.columns = sampleColumns(params);
    set.stride = static_cast<uint32_t>(set.columns.size());
    first = std::min(first, count);
    n = std::min(n, count - first);
    // Every float of every record is written below (no zero fill: reusing a set of the same
    // size touches each page once).
    set.data.resize(n * set.stride);
    set.region.assign(n, static_cast<uint8_t>(Region::Stratified));

    const size_t edges = count / 100 * 15 + count % 100 * 15 / 100;
    const size_t strata = count - edges;
    const std::vector<EdgeCase> cases = edgeCases(params.size());
    const Generator gen(params, seed, strata, stream);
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
        size_t jc = j % cases.size();  // edge sample j's case (cases is never empty)
        // Stratified and edge samples gather into blocks whose directions are computed
        // together. The loop over the samples only sorts their indices into the two blocks; a
        // block's samples have consecutive ranks, so at its flush their ranks, records and (for
        // edge samples) cases and regions are filled in.
        DirectionBlock blk;
        EdgeBlock edge;
        edge.cycle = cases.size();
        std::vector<float> param_columns(2 * (set.stride - kParams) * DirectionBlock::kB);
        for (DirectionBlock* d : {&blk, &edge.d}) {
            d->params = param_columns.data() +
                        (d == &blk ? 0 : (set.stride - kParams) * DirectionBlock::kB);
            for (int f = 0; f < kParams; ++f) d->fields.push_back(d->out[f]);
            for (size_t f = kParams; f < set.stride; ++f)
                d->fields.push_back(d->params + (f - kParams) * DirectionBlock::kB);
        }
        float* const base = set.data.data();
        const size_t stride = set.stride;
        auto flush = [&]() {
            if (blk.m == 0) return;
            for (size_t q = 0; q < blk.m; ++q) {
                blk.k[q] = k + q;
                blk.rec[q] = base + (blk.index[q] - first) * stride;
            }
            gen.stratifiedBlock(&blk);
            k += blk.m;
            blk.m = 0;
        };
        auto flushEdges = [&]() {
            DirectionBlock& d = edge.d;
            if (d.m == 0) return;
            for (size_t q = 0; q < d.m; ++q) {
                d.k[q] = j + q;
                d.rec[q] = base + (d.index[q] - first) * stride;
                edge.c[q] = cases[jc];
                set.region[d.index[q] - first] = static_cast<uint8_t>(cases[jc].region);
                jc = jc + 1 == cases.size() ? 0 : jc + 1;
            }
            gen.edgeBlock(&edge);
            j += d.m;
            d.m = 0;
        };
        // The record's lines fetched for writing when its sample is sorted: its block writes
        // it after computing the block's directions, by which time the lines are in cache
        // (without this, the record stores miss and stall on a full store buffer). The records
        // are contiguous, so the line of each one's last float covers all but the first's.
        float* last = base + (lo - first) * stride;
        __builtin_prefetch(last, 1);
        last += stride - 1;
        const size_t step = edges, period = count;  // locals: the stores could alias them
        size_t a = acc;
        for (size_t i = lo; i < hi;) {
            // Until a block is full: a loop without calls, so that its state stays in
            // registers. Without a branch on the kind (the Bresenham pattern mispredicts): the
            // index goes into both blocks' next slot, and the block it joins counts it.
            size_t em = edge.d.m, bm = blk.m;
            for (; i < hi && em < DirectionBlock::kB && bm < DirectionBlock::kB;
                 ++i, last += stride) {
                __builtin_prefetch(last, 1);
                a += step;
                const bool is_edge = a >= period;
                a -= is_edge ? period : 0;
                edge.d.index[em] = i, blk.index[bm] = i;
                em += is_edge, bm += !is_edge;
            }
            edge.d.m = em, blk.m = bm;
            if (em == DirectionBlock::kB) flushEdges();
            if (bm == DirectionBlock::kB) flush();
        }
        flush();
        flushEdges();
    };
    forEachPart(n, partsFor(n, 8192),
                [&](size_t, size_t lo, size_t hi) { fill(first + lo, first + hi); });
}

}  // namespace facet::rt
