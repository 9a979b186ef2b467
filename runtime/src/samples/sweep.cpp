// The sweep stream on the CPU: the operations of sweepGlslStream (generator/src/sweep.cpp) in
// the same order, one IEEE float operation each (this file is compiled with
// -ffp-contract=off), so that a record is the bits the shader generates.
#include "facet/runtime/sweep.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "facet/layout.h"
#include "facet/runtime/parts.h"

namespace facet::rt {
namespace {

float unitOf(uint32_t d) {
    return static_cast<float>(d >> 8) * 5.9604644775390625e-8f;
}

void direction(uint32_t key, uint32_t k, float* out) {
    const uint32_t d0 = sweepDraw(key, k), d1 = sweepDraw(key, k + 1);
    const float c = 1.0f - unitOf(d0) * kSweepCosScale;
    const float s = std::sqrt(std::max(1.0f - c * c, 0.0f));
    const float t = 2.0f * unitOf(d1) - 1.0f;
    const float t2 = t * t;
    const float den = 1.0f + t2;
    float x = (1.0f - t2) / den;
    const float y = (2.0f * t) / den;
    if (d1 & 1u) x = -x;
    out[0] = s * x;
    out[1] = s * y;
    out[2] = c;
}

float pow2(float e) {
    const uint32_t bits = static_cast<uint32_t>(static_cast<int>(e) + 127) << 23;
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
}

float lane(const SweepLane& s, uint32_t key, uint32_t k) {
    const uint32_t d = sweepDraw(key, k);
    if (s.kind == SweepLane::Kind::Bool) return static_cast<float>((d >> 8) & 1u);
    float x;
    if (s.kind == SweepLane::Kind::LogUniform) {
        const float t = s.b * unitOf(d);
        const float e = std::min(std::floor(t), 127.0f);
        const float fr = t - e;
        float p = kSweepExp2[7];
        for (int i = 6; i >= 0; --i) p = p * fr + kSweepExp2[i];
        x = s.a * (p * pow2(e));
    } else {
        x = s.a + s.b * unitOf(d);
    }
    return std::min(std::max(x, std::min(s.a, s.hi)), std::max(s.a, s.hi));
}

// Merges one lane's error candidate as the shader does: the larger wins, ties to the lower index.
void takeWorst(SweepStats* st, float e, uint64_t index) {
    if (e > st->max_error || (e == st->max_error && index < st->worst_index)) {
        st->max_error = e;
        st->worst_index = index;
    }
}

}  // namespace

void generateSweepRange(const std::vector<ParamSpec>& params, uint64_t seed, size_t first, size_t n,
                        SampleSet* out) {
    const RecordLayout layout(params, false);
    out->stride = layout.floats;
    out->columns = RecordLayout::columns(params);
    out->data.resize(n * out->stride);
    out->region.assign(n, static_cast<uint8_t>(Region::Stratified));
    struct Lane {
        SweepLane s;
        uint32_t at;
    };
    std::vector<Lane> lanes;
    for (size_t i = 0; i < params.size(); ++i)
        for (uint32_t l = 0; l < params[i].lanes(); ++l)
            lanes.push_back({sweepLane(params[i], static_cast<int>(l)), layout.offset[i] + l});
    const uint32_t stride = out->stride;
    float* data = out->data.data();
    forEachPart(n, partsFor(n, 16384), [&](size_t, size_t lo, size_t hi) {
        for (size_t i = lo; i < hi; ++i) {
            float* r = data + i * stride;
            const uint32_t key = sweepKey(static_cast<uint32_t>(first + i), seed);
            std::fill(r, r + 12, 0.0f);
            r[2] = 1.0f;
            direction(key, 0, r + 3);
            direction(key, 2, r + 6);
            r[9] = 1.0f;
            for (size_t j = 0; j < lanes.size(); ++j)
                r[lanes[j].at] = lane(lanes[j].s, key, static_cast<uint32_t>(4 + j));
        }
    });
}

SweepStats reduceSweep(const float* f, const float* reference, size_t first, size_t n,
                       float abs_floor) {
    SweepStats st;
    for (size_t i = 0; i < n; ++i) {
        const float* v = f + 3 * i;
        ++st.count;
        bool nan = false, inf = false, neg = false;
        for (int k = 0; k < 3; ++k) {
            nan = nan || std::isnan(v[k]);
            inf = inf || std::isinf(v[k]);
            neg = neg || v[k] < 0;
            const bool finite = std::isfinite(v[k]);
            if (finite) st.max_value = std::max(st.max_value, std::fabs(v[k]));
            if (!reference || !finite || !std::isfinite(reference[3 * i + k])) continue;
            const float r = reference[3 * i + k];
            takeWorst(&st, std::fabs(v[k] - r) / std::max(std::fabs(r), abs_floor), first + i);
        }
        st.nan += nan, st.inf += inf, st.negative += neg;
    }
    return st;
}

void mergeSweep(SweepStats* total, const SweepStats& part) {
    total->count += part.count;
    total->nan += part.nan;
    total->inf += part.inf;
    total->negative += part.negative;
    total->max_value = std::max(total->max_value, part.max_value);
    if (part.worst_index != UINT64_MAX) takeWorst(total, part.max_error, part.worst_index);
}

}  // namespace facet::rt
