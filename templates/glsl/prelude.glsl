// facet prelude: the geometry record and the helpers whose semantics every target shares
// (docs/LANGUAGE.md). The C++ prelude (templates/cpp/facet_prelude.h) matches it operation
// for operation.
#ifndef FACET_PRELUDE_GLSL
#define FACET_PRELUDE_GLSL

struct FacetGeometry {
    vec3 N;
    vec3 L;
    vec3 V;
    vec3 T;
};

// minNum / maxNum: if exactly one operand is NaN, the other is returned.
float facet_min(float a, float b) { return (a < b || b != b) ? a : b; }
float facet_max(float a, float b) { return (a > b || b != b) ? a : b; }

// pow(0, 0) = 1, pow(0, y > 0) = 0, pow(0, y < 0) = +Inf, NaN for x < 0 or a NaN y.
float facet_pow(float x, float y) {
    if (y != y) return uintBitsToFloat(0x7fc00000u);
    if (x > 0.0) return pow(x, y);
    if (x == 0.0) return y == 0.0 ? 1.0 : (y > 0.0 ? 0.0 : uintBitsToFloat(0x7f800000u));
    return uintBitsToFloat(0x7fc00000u);
}

// erf: Abramowitz & Stegun 7.1.26, max absolute error 1.5e-7 (GLSL has no erf).
float facet_erf(float x) {
    precise float s = x < 0.0 ? -1.0 : 1.0;
    precise float a = abs(x);
    precise float t = 1.0 / (1.0 + 0.3275911 * a);
    precise float poly =
        ((((1.061405429 * t - 1.453152027) * t + 1.421413741) * t - 0.284496736) * t +
         0.254829592) * t;
    precise float r = s * (1.0 - poly * exp(-(a * a)));
    return r;
}

#endif
