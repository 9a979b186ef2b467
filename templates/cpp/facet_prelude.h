// facet prelude for generated C++: the geometry records and the helpers whose semantics every
// target shares (docs/LANGUAGE.md). Each generated header carries a copy of this text; the
// include guard makes several generated headers coexist. The generator folds constants with
// these same functions, so a folded constant is what the emitted code would have computed.
#ifndef FACET_PRELUDE_H_
#define FACET_PRELUDE_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <glm/vec3.hpp>
#include <limits>

namespace facet {

/// The inputs of a float variant: unit vectors, used as given. T is read only by
/// anisotropic models.
struct Geometry {
    glm::vec3 N, L, V, T;
};

/// The inputs of the double reference.
struct GeometryD {
    glm::dvec3 N, L, V, T;
};

namespace lib {

/// minNum: if exactly one operand is NaN, the other is returned (as lavapipe's min does).
template <typename T>
inline T min(T a, T b) {
    return (a < b || b != b) ? a : b;
}

/// maxNum: if exactly one operand is NaN, the other is returned.
template <typename T>
inline T max(T a, T b) {
    return (a > b || b != b) ? a : b;
}

/// pow with pow(0, 0) = 1, pow(0, y > 0) = 0, pow(0, y < 0) = +Inf, NaN for x < 0 or NaN y.
template <typename T>
inline T pow(T x, T y) {
    if (y != y) return std::numeric_limits<T>::quiet_NaN();
    using std::pow;  // a multiple-precision T brings its own pow (runtime judge/exact.cpp)
    if (x > T(0)) return pow(x, y);
    if (x == T(0)) return y == T(0) ? T(1) : (y > T(0) ? T(0) : std::numeric_limits<T>::infinity());
    return std::numeric_limits<T>::quiet_NaN();
}

/// c ? v : +0, as a bit mask: the batched forms' horizon rule. The value is computed whether or
/// not c holds, so the loop has no branch (a select would let GCC sink the value's loads and
/// divisions under one, and then vectorize only with masked loads: AVX-512, AVX).
inline float keep(bool c, float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    u &= std::uint32_t(0) - std::uint32_t(c);
    std::memcpy(&v, &u, sizeof u);
    return v;
}
inline double keep(bool c, double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    u &= std::uint64_t(0) - std::uint64_t(c);
    std::memcpy(&v, &u, sizeof u);
    return v;
}

/// erf in float: Abramowitz & Stegun 7.1.26, max absolute error 1.5e-7. The GLSL helper
/// performs the same operations in the same order.
inline float erf(float x) {
    const float s = x < 0.0f ? -1.0f : 1.0f;
    const float a = std::fabs(x);
    const float t = 1.0f / (1.0f + 0.3275911f * a);
    const float poly =
        ((((1.061405429f * t - 1.453152027f) * t + 1.421413741f) * t - 0.284496736f) * t +
         0.254829592f) *
        t;
    return s * (1.0f - poly * std::exp(-(a * a)));
}

/// erf in double: the C library's (the reference).
inline double erf(double x) {
    return std::erf(x);
}

}  // namespace lib
}  // namespace facet

#endif  // FACET_PRELUDE_H_
