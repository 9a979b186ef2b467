// The stability matrix's regions and their samples (stability.h).
#include <algorithm>
#include <cmath>
#include <map>

#include "facet/lab/stability.h"
#include "facet/layout.h"
#include "facet/runtime/detmath.h"
#include "roles.h"

namespace facet::rt {
namespace {

using detail::Rng;

using detail::cross;
using detail::dot;
using detail::neg;
using detail::normalize;
using detail::V3;

// A unit vector uniform on the sphere: rejection in the cube (sqrt only, so deterministic).
V3 randomUnit(Rng& rng) {
    for (;;) {
        V3 v{2 * rng.open01() - 1, 2 * rng.open01() - 1, 2 * rng.open01() - 1};
        double d = dot(v, v);
        if (d > 1e-4 && d <= 1) return normalize(v);
    }
}
// (cos phi, sin phi) for a uniform phi.
void randomAzimuth(Rng& rng, double* c, double* s) {
    detail::sinCos2Pi(rng.open01(), s, c);
}

// A local direction (z along N) with cos theta = z exactly and a random azimuth.
V3 withCos(Rng& rng, double z) {
    double c, s;
    randomAzimuth(rng, &c, &s);
    double r = std::sqrt(std::max(0.0, 1 - z * z));
    return {r * c, r * s, z};
}
// A local direction uniform over the upper hemisphere, cos theta in [1e-5, 1].
V3 upper(Rng& rng) {
    return withCos(rng, 1e-5 + (1 - 1e-5) * rng.open01());
}

struct Frame {
    V3 t, b, n;
    V3 world(V3 l) const { return l.x * t + l.y * b + l.z * n; }
};
// Sample k of a region: even k in the axis frame N = z, T = x (edge values exact in float),
// odd k in a random orthonormal frame.
Frame frameFor(Rng& rng, size_t k) {
    Frame f;
    if (k % 2 == 0) {
        f.t = {1, 0, 0}, f.b = {0, 1, 0}, f.n = {0, 0, 1};
        return f;
    }
    f.n = randomUnit(rng);
    V3 a = randomUnit(rng);
    V3 t = a + (-dot(a, f.n)) * f.n;
    while (dot(t, t) < 1e-6) {
        a = randomUnit(rng);
        t = a + (-dot(a, f.n)) * f.n;
    }
    f.t = normalize(t);
    f.b = cross(f.n, f.t);
    return f;
}

void store(float* p, V3 a) {
    p[0] = static_cast<float>(a.x), p[1] = static_cast<float>(a.y), p[2] = static_cast<float>(a.z);
}

// The lab reads what a parameter is from its declared role (@role, roles.h), never its name.
bool isWidth(const IrParam& p) {
    return p.role == Role::Width && p.type == Type::Float;
}

// A parameter lane at random over its range (the one sampler of samples.h).
double randomParam(Rng& rng, const IrParam& p, int lane) {
    if (p.type == Type::Bool) return rng.next() & 1 ? 1.0 : 0.0;
    return sampleParamLane(p, lane, rng.open01());
}

struct RegionInfo {
    const char* name;
    const char* what;
};
const RegionInfo kRegions[] = {
    {"random",
     "no constraint: directions uniform over the upper hemisphere, parameters over their ranges"},
    {"nol_0", "NoL = 0 exactly (in the axis-aligned half; to rounding in the random frames)"},
    {"nol_1e-7", "NoL = 1e-7"},
    {"nol_1e-4", "NoL = 1e-4"},
    {"nol_neg", "NoL = -1e-7 (just below the horizon)"},
    {"nov_0", "NoV = 0 exactly (in the axis-aligned half)"},
    {"nov_1e-7", "NoV = 1e-7"},
    {"nov_1e-4", "NoV = 1e-4"},
    {"nov_neg", "NoV = -1e-7"},
    {"both_0", "NoL = NoV = 0"},
    {"alpha_0",
     "alpha (alpha_t, alpha_b) = 0, a model's roughness = 0; half the samples a tilted mirror V = "
     "reflect(L)"},
    {"alpha_1e-10",
     "alpha = 1e-10 (alpha^2 subnormal in float), roughness = 1e-5; half a tilted mirror"},
    {"alpha_1e-4", "alpha = 1e-4, roughness = 1e-2; half a tilted mirror"},
    {"alpha_1", "alpha = 1, roughness = 1; half a tilted mirror"},
    {"alpha_lo", "a model's roughness at the low end of its range; half a tilted mirror"},
    {"n_1", "exponent n = 1; half the samples near the lobe's peak"},
    {"n_10", "n = 10; half near the peak"},
    {"n_100", "n = 100; half near the peak"},
    {"n_1000", "n = 1000; half near the peak"},
    {"n_10000", "n = 10000; half near the peak"},
    {"mirror", "L = V = N (half the samples with the alpha parameters at 0)"},
    {"opposite",
     "L = -V exactly (half; a quarter on the horizon) and 1e-6 apart (half; a quarter both just "
     "above the horizon)"},
    {"tangent_l", "T parallel to L: L = T, L = -T (a quarter each), or L in the plane of N and T"},
    {"tangent_v", "T parallel to V likewise"},
    {"f0_0", "f0 = 0 (every channel)"},
    {"f0_1", "f0 = 1"},
    {"ior_1", "ior = 1 (half the samples with LoH near 0: V within 1e-6..1e-2 of -L)"},
    {"colour_0",
     "every rgb parameter whose range starts at 0 (albedo, f0, ks, ...) at 0: channel r, g, b in "
     "turn, or all three"},
};

bool hasWidthParam(const Function& fn) {
    for (const IrParam& p : fn.params)
        if (isWidth(p)) return true;
    return false;
}
int roleParam(const Function& fn, Role role, bool float_only) {
    for (size_t i = 0; i < fn.params.size(); ++i)
        if (fn.params[i].role == role && (!float_only || fn.params[i].type == Type::Float))
            return static_cast<int>(i);
    return -1;
}
int roughnessParam(const Function& fn) {
    return roleParam(fn, Role::Roughness, true);
}
bool hasColourZero(const Function& fn) {
    for (const IrParam& p : fn.params)
        if (p.type == Type::Rgb && p.has_range && p.lo <= 0 && p.hi >= 0) return true;
    return false;
}

}  // namespace

const std::vector<std::string>& stabilityRegionNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (const RegionInfo& r : kRegions) v.push_back(r.name);
        return v;
    }();
    return names;
}

std::string stabilityRegionDescription(const std::string& region) {
    for (const RegionInfo& r : kRegions)
        if (region == r.name) return r.what;
    return "";
}

std::vector<std::string> stabilityRegions(const Function& fn) {
    std::vector<std::string> out;
    bool alpha = hasWidthParam(fn) || roughnessParam(fn) >= 0;
    bool exponent = roleParam(fn, Role::Exponent, true) >= 0;
    bool f0 = roleParam(fn, Role::Reflectance, false) >= 0;
    bool ior = roleParam(fn, Role::Ior, true) >= 0;
    for (const std::string& r : stabilityRegionNames()) {
        if (r.rfind("alpha_", 0) == 0) {
            if (!alpha || (r == "alpha_lo" && roughnessParam(fn) < 0)) continue;
        } else if (r.rfind("n_", 0) == 0) {
            if (!exponent) continue;
        } else if (r.rfind("tangent_", 0) == 0) {
            if (!needsTangent(fn)) continue;
        } else if (r.rfind("f0_", 0) == 0) {
            if (!f0) continue;
        } else if (r == "ior_1") {
            if (!ior) continue;
        } else if (r == "colour_0") {
            if (!hasColourZero(fn)) continue;
        }
        out.push_back(r);
    }
    return out;
}

SampleSet stabilitySamples(const Function& fn, const std::string& region, size_t count,
                           uint64_t seed) {
    SampleSet s;
    std::vector<std::string> applies = stabilityRegions(fn);
    if (std::find(applies.begin(), applies.end(), region) == applies.end()) return s;
    const RecordLayout lay = RecordLayout::of(fn);
    s.stride = lay.floats;
    s.columns = sampleColumns(paramSpecs(fn));
    s.data.assign(count * s.stride, 0.0f);
    s.region.assign(count, static_cast<uint8_t>(Region::User));
    size_t region_index = static_cast<size_t>(
        std::find(stabilityRegionNames().begin(), stabilityRegionNames().end(), region) -
        stabilityRegionNames().begin());
    const int rough = roughnessParam(fn);
    const int n_param = roleParam(fn, Role::Exponent, true);

    for (size_t k = 0; k < count; ++k) {
        Rng rng(seed, region_index + 1, k);
        float* rec = s.data.data() + k * s.stride;
        Frame f = frameFor(rng, k);
        V3 l = upper(rng), v = upper(rng);
        // Parameters first (some regions override them below).
        for (size_t p = 0; p < fn.params.size(); ++p)
            for (uint32_t c = 0; c < fn.params[p].lanes(); ++c)
                rec[lay.offset[p] + c] =
                    static_cast<float>(randomParam(rng, fn.params[p], static_cast<int>(c)));
        auto setAlpha = [&](double alpha) {
            for (size_t p = 0; p < fn.params.size(); ++p)
                if (isWidth(fn.params[p]))
                    rec[lay.offset[p]] = static_cast<float>(lab::valueForAlpha(Role::Width, alpha));
            if (rough >= 0)
                rec[lay.offset[rough]] =
                    static_cast<float>(lab::valueForAlpha(Role::Roughness, alpha));
        };
        // Every parameter of the role (a reflectance only at normal incidence: f0).
        auto setRole = [&](Role role, double value) {
            for (size_t p = 0; p < fn.params.size(); ++p)
                if (fn.params[p].role == role && fn.params[p].reflectance_at == 1)
                    for (uint32_t c = 0; c < fn.params[p].lanes(); ++c)
                        rec[lay.offset[p] + c] = static_cast<float>(value);
        };
        auto mirrorOf = [](V3 a) { return V3{-a.x, -a.y, a.z}; };
        // Near the peak of a lobe: the mirror direction of L moved by up to ~0.02 rad.
        auto nearMirror = [&](V3 a) {
            V3 m = mirrorOf(a);
            V3 d = randomUnit(rng);
            double e = 0.02 * rng.open01() * rng.open01();
            V3 r = normalize(m + e * d);
            if (r.z < 1e-5) r = m;
            return r;
        };

        if (region.rfind("nol_", 0) == 0 || region.rfind("nov_", 0) == 0) {
            std::string what = region.substr(4);
            double c = what == "0" ? 0.0 : what == "1e-7" ? 1e-7 : what == "1e-4" ? 1e-4 : -1e-7;
            (region[2] == 'l' ? l : v) = withCos(rng, c);
        } else if (region == "both_0") {
            l = withCos(rng, 0), v = withCos(rng, 0);
        } else if (region.rfind("alpha_", 0) == 0) {
            if (region == "alpha_lo") {
                if (rough >= 0) rec[lay.offset[rough]] = static_cast<float>(fn.params[rough].lo);
            } else {
                std::string what = region.substr(6);
                setAlpha(what == "0" ? 0.0 : what == "1e-10" ? 1e-10 : what == "1e-4" ? 1e-4 : 1.0);
            }
            if (k % 4 < 2) v = mirrorOf(l);
        } else if (region.rfind("n_", 0) == 0) {
            rec[lay.offset[n_param]] =
                static_cast<float>(std::stod(region.substr(2)));  // n_1 .. n_10000
            if (k % 4 < 2) v = nearMirror(l);
        } else if (region == "mirror") {
            l = v = V3{0, 0, 1};
            if (k % 4 < 2) setAlpha(0);
        } else if (region == "opposite") {
            switch (k % 8 / 2) {
                case 0:
                    v = neg(l);
                    break;
                case 1: {
                    l = withCos(rng, 0);
                    v = neg(l);
                    break;
                }
                case 2:
                    v = normalize(neg(l) + 1e-6 * randomUnit(rng));
                    break;
                default: {
                    double c, sn;
                    randomAzimuth(rng, &c, &sn);
                    l = normalize(V3{c, sn, 1e-6 * rng.open01()});
                    v = normalize(V3{-c, -sn, 1e-6 * rng.open01()});
                    break;
                }
            }
        } else if (region == "tangent_l" || region == "tangent_v") {
            V3& d = region == "tangent_l" ? l : v;
            switch (k % 8 / 2) {
                case 0:
                    d = {1, 0, 0};
                    break;
                case 1:
                    d = {-1, 0, 0};
                    break;
                default: {
                    double c, sn;
                    randomAzimuth(rng, &c, &sn);  // theta over the whole upper half of the plane
                    d = V3{c, 0, std::abs(sn)};
                    break;
                }
            }
        } else if (region == "f0_0" || region == "f0_1") {
            setRole(Role::Reflectance, region == "f0_0" ? 0.0 : 1.0);
        } else if (region == "ior_1") {
            setRole(Role::Ior, 1.0);
            if (k % 4 < 2)
                v = normalize(neg(l) +
                              (1e-6 * detail::exp2Det(rng.open01() * 13.3)) * randomUnit(rng));
        } else if (region == "colour_0") {
            int mode = static_cast<int>(k % 4);  // 0, 1, 2: that channel; 3: all
            for (size_t p = 0; p < fn.params.size(); ++p) {
                const IrParam& q = fn.params[p];
                if (q.type != Type::Rgb || !q.has_range || q.lo > 0 || q.hi < 0) continue;
                for (int c = 0; c < 3; ++c)
                    if (mode == 3 || mode == c) rec[lay.offset[p] + c] = 0.0f;
            }
        }
        store(rec + 0, f.n);
        store(rec + 3, f.world(l));
        store(rec + 6, f.world(v));
        store(rec + 9, f.t);
    }
    return s;
}

}  // namespace facet::rt
