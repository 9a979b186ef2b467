// The sweep stream's constants and its GLSL (facet/sweep.h).
#include "facet/sweep.h"

#include <cmath>

#include "facet/emit.h"

namespace facet {

double paramLow(const IrParam& p, int lane) {
    if (p.type == Type::Bool) return 0;
    if (p.has_range) return p.lo;
    return p.default_value[lane] == 0 ? 0 : 0.5 * p.default_value[lane];
}

double paramHigh(const IrParam& p, int lane) {
    if (p.type == Type::Bool) return 1;
    if (p.has_range) return p.hi;
    return p.default_value[lane] == 0 ? 1 : 1.5 * p.default_value[lane];
}

bool paramLogUniform(const IrParam& p) {
    return p.has_range && std::isfinite(p.lo) && std::isfinite(p.hi) && p.lo > 0 &&
           p.hi / p.lo > 100;
}

SweepLane sweepLane(const IrParam& p, int lane) {
    SweepLane s;
    const double lo = paramLow(p, lane), hi = paramHigh(p, lane);
    s.a = static_cast<float>(lo);
    s.hi = static_cast<float>(hi);
    if (p.type == Type::Bool) {
        s.kind = SweepLane::Kind::Bool;
    } else if (paramLogUniform(p)) {
        s.kind = SweepLane::Kind::LogUniform;
        s.b = static_cast<float>(std::log2(hi / lo));
    } else {
        s.b = static_cast<float>(hi - lo);
    }
    return s;
}

std::string sweepGlslStream() {
    auto f = [](double v) { return floatLiteral(v, Precision::F32, ""); };
    std::string poly = "    precise float p = " + f(kSweepExp2[7]) + ";\n";
    for (int k = 6; k >= 0; --k) poly += "    p = p * fr + " + f(kSweepExp2[k]) + ";\n";
    return R"(// The sweep stream, version )" + std::to_string(kSweepVersion) +
           R"( (generator/include/facet/sweep.h): every float
// operation `precise`, so that it rounds as the CPU's stream does.
uint facet_sweep_hash(uint x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}
uint facet_sweep_key(uint index, uint seed_lo, uint seed_hi) {
    return facet_sweep_hash(index ^ seed_lo) + facet_sweep_hash(seed_hi);
}
uint facet_sweep_draw(uint key, uint k) { return facet_sweep_hash(key + k * 0x9E3779B9u); }
float facet_sweep_unit(uint d) { return float(d >> 8u) * 5.9604644775390625e-8; }
// Draws k and k + 1: cos theta in (2^-17, 1], the azimuth by the rational circle.
vec3 facet_sweep_direction(uint key, uint k) {
    uint d0 = facet_sweep_draw(key, k);
    uint d1 = facet_sweep_draw(key, k + 1u);
    precise float c = 1.0 - facet_sweep_unit(d0) * )" +
           f(kSweepCosScale) + R"(;
    precise float s = sqrt(max(1.0 - c * c, 0.0));
    precise float t = 2.0 * facet_sweep_unit(d1) - 1.0;
    precise float t2 = t * t;
    precise float den = 1.0 + t2;
    precise float x = (1.0 - t2) / den;
    precise float y = (2.0 * t) / den;
    if ((d1 & 1u) != 0u) x = -x;
    precise vec3 d = vec3(s * x, s * y, c);
    return d;
}
float facet_sweep_uniform(uint key, uint k, float a, float b, float hi) {
    precise float x = a + b * facet_sweep_unit(facet_sweep_draw(key, k));
    return min(max(x, min(a, hi)), max(a, hi));
}
float facet_sweep_log(uint key, uint k, float a, float b, float hi) {
    precise float t = b * facet_sweep_unit(facet_sweep_draw(key, k));
    precise float e = min(floor(t), 127.0);
    precise float fr = t - e;
)" + poly + R"(    precise float x = a * (p * uintBitsToFloat(uint(int(e) + 127) << 23));
    return min(max(x, min(a, hi)), max(a, hi));
}
float facet_sweep_bool(uint key, uint k) { return float((facet_sweep_draw(key, k) >> 8u) & 1u); }
)";
}

}  // namespace facet
