// What a parameter's declared role (@role, docs/LANGUAGE.md "Traits") means to the lab, in one
// place: the values a sweep takes, the lobe width the quadrature centres on, the microfacet
// alpha a G gets, and the value a stability region sets for "alpha".
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "facet/ir.h"

namespace facet::lab {

/// A role the lab sweeps (a lobe's width in one way or another).
inline bool sweeps(Role r) {
    return r == Role::Width || r == Role::Roughness || r == Role::Exponent || r == Role::Angle;
}
/// The values a sweep of a parameter with role `r` takes.
inline std::vector<double> sweepValues(Role r) {
    switch (r) {
        case Role::Exponent:
            return {1, 2, 5, 10, 20, 50, 100, 1000, 10000};
        case Role::Width:
            return {0.002, 0.01, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1};
        case Role::Roughness:
            return {0.045, 0.1, 0.2, 0.35, 0.5, 0.75, 1};
        case Role::Angle:
            return {0, 0.2, 0.35, 0.5, 0.8, 1.2, 1.5707963};
        default:
            return {0};
    }
}
/// The microfacet alpha of a value: a width is alpha, a perceptual roughness r gives
/// alpha = r^2, an exponent n gives Walter's sqrt(2 / (n + 2)) (Walter et al. 2007, eq. 33).
inline double alphaOf(Role r, double v) {
    switch (r) {
        case Role::Width:
            return v;
        case Role::Roughness:
            return v * v;
        case Role::Exponent:
            return std::sqrt(2 / (v + 2));
        default:
            return 0;
    }
}
/// The lobe's angular width in radians for the quadrature: alpha (floored at 1e-4) for a
/// width or a roughness, 1 / sqrt(n) (at most 1) for an exponent, 1 otherwise.
inline double widthOf(Role r, double v) {
    switch (r) {
        case Role::Width:
        case Role::Roughness:
            return std::max(alphaOf(r, v), 1e-4);
        case Role::Exponent:
            return std::min(1.0, 1 / std::sqrt(v));
        default:
            return 1;
    }
}
/// The value a parameter with role `r` takes for a microfacet alpha `a` (the stability
/// matrix's alpha regions): a itself for a width, sqrt(a) for a roughness.
inline double valueForAlpha(Role r, double a) {
    return r == Role::Roughness ? std::sqrt(a) : a;
}

}  // namespace facet::lab
