// The sweep stream: samples a shader generates itself from a seed and an index, so that a sweep
// over a model's domain uploads no records and downloads no results (the device reduces them).
// The same stream is computed on the CPU (facet/runtime/sweep.h) with the same IEEE float
// operations in the same order, so the two are bit-identical (tests/check/sweep_test.cpp).
//
// Version 1 (kSweepVersion). Sample i of seed s, in the canonical frame N = (0, 0, 1),
// T = (1, 0, 0):
//   key    = hash(i ^ lo32(s)) + hash(hi32(s))          (hash: the "lowbias32" integer mixer)
//   draw k = hash(key + k * 0x9E3779B9), u_k = (draw >> 8) * 2^-24 in [0, 1), exact in float
//   L from draws 0, 1 and V from draws 2, 3 (sweepDirection): cos theta = 1 - u (1 - 2^-17) in
//     (2^-17, 1], the azimuth from the rational parametrization of the circle,
//     ((1 - t^2) / (1 + t^2), 2t / (1 + t^2)) with t = 2u - 1, its x mirrored by bit 0 of the
//     draw (so the density in azimuth varies by 2x; no sin or cos, so no library call)
//   parameter lane j from draw 4 + j (sweepLane): uniform over [lo, hi], log-uniform where
//     lo > 0 and hi / lo > 100 (lo · 2^(u log2(hi / lo)) with 2^f by a fixed polynomial), bools
//     from bit 8 of the draw; a parameter without a range as the sample generator's
//     (paramLow / paramHigh).
// Every operation is one IEEE float operation (GLSL `precise`, C++ -ffp-contract=off).
// Directions are not renormalized: |L| differs from 1 by a few ulp, like a float record's.
#pragma once

#include <cstdint>
#include <string>

#include "facet/ir.h"

namespace facet {

/// The version of the sweep stream, reported with every sweep's figures.
inline constexpr uint32_t kSweepVersion = 1;

/// A parameter lane's endpoints as the samplers use them: its range, or without one its default
/// times [0.5, 1.5] ([0, 1] for a 0 default); a bool is [0, 1].
double paramLow(const IrParam& p, int lane);
double paramHigh(const IrParam& p, int lane);
/// Sampled log-uniformly: a finite range with lo > 0 and hi / lo > 100.
bool paramLogUniform(const IrParam& p);

/// One parameter lane of the sweep stream: x = clamp(a + b u) (uniform), clamp(a · 2^(b u))
/// (log-uniform), or bit 8 of the draw (bool); clamp to [min(a, hi), max(a, hi)]. The constants
/// are floats, computed once on the host: the emitter writes them into the shader and the CPU
/// stream reads them from here.
struct SweepLane {
    enum class Kind : uint8_t { Uniform, LogUniform, Bool } kind = Kind::Uniform;
    float a = 0, b = 0, hi = 0;
};
SweepLane sweepLane(const IrParam& p, int lane);

/// The lowbias32 mixer (Chris Wellons' hash-prospector, 2018): a bijection of uint32.
constexpr uint32_t sweepHash(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}
constexpr uint32_t sweepKey(uint32_t index, uint64_t seed) {
    return sweepHash(index ^ static_cast<uint32_t>(seed)) +
           sweepHash(static_cast<uint32_t>(seed >> 32));
}
constexpr uint32_t sweepDraw(uint32_t key, uint32_t k) {
    return sweepHash(key + k * 0x9E3779B9u);
}

/// cos theta = 1 - u · kSweepCosScale: u in [0, 1) gives (2^-17, 1] (1 - 2^-17 is a float).
inline constexpr float kSweepCosScale = 1.0f - 0x1p-17f;

/// 2^f for f in [0, 1): Taylor's polynomial of exp(f ln 2) to degree 7 by Horner's rule (error
/// below 1.4e-6 relative: only the spread of the log-uniform lanes depends on it), the
/// coefficients (ln 2)^k / k! rounded to float. The emitter writes the same coefficients.
inline constexpr float kSweepExp2[8] = {
    1.0f,           0.693147182f,   0.240226507f,    0.0555041097f,
    0.00961812865f, 0.00133335579f, 0.000154035297f, 1.52527336e-05f};

/// The GLSL of the stream (hash, draws, directions, lanes): the functions the sweep harness
/// (templates/glsl/sweep.glsl) calls; the stream's one GLSL definition.
std::string sweepGlslStream();

}  // namespace facet
