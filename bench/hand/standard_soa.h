// A hand-written structure-of-arrays loop of the standard library's `standard` model (GGX
// metallic-roughness), the baseline facet's emitted batch is measured against (bench/, and
// `facet bench`). Written by hand from templates/terms/models.facet (`model standard`) and the
// terms it calls, not generated; it computes the same function, as a C++ programmer would write
// it (its operation order and its min/max are not facet's, so values agree to rounding, not to
// the bit: tests/check/hand_baseline_test.cpp checks the relative error):
//
//   alpha = roughness^2, f0 = mix(0.04, base_color, metallic) per channel
//   f = base_color / pi (1 - metallic) + F Vis D, and f = 0 unless NoL > 0 and NoV > 0, where
//   D   = ggx(alpha):     a2 = max(alpha^2, 1e-18), c = clamp(NoH, 0, 1),
//                         d = (1 - c^2) + c^2 a2, D = a2 / (pi d^2)          (distribution.facet)
//   Vis = smith_ggx_correlated(alpha), the visibility form, k = alpha^2 (no floor):
//         0.5 / max(NoL sqrt(NoV^2 (1 - k) + k) + NoV sqrt(NoL^2 (1 - k) + k), 1e-20)
//         (geometry.facet)
//   F   = schlick(f0):    f0 + (1 - f0) (1 - clamp(LoH, 0, 1))^5            (fresnel.facet)
//   H = normalize(L + V); NoL, NoV, NoH, LoH dot products.
//
// The inputs are columns of the record (facet/layout.h): N, L, V (T is not read), base_color
// r g b, metallic, roughness; the outputs three columns.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace facet::hand {

template <typename T>
void standardSoa(std::size_t n, const T* __restrict nx, const T* __restrict ny,
                 const T* __restrict nz, const T* __restrict lx, const T* __restrict ly,
                 const T* __restrict lz, const T* __restrict vx, const T* __restrict vy,
                 const T* __restrict vz, const T* __restrict base_r, const T* __restrict base_g,
                 const T* __restrict base_b, const T* __restrict metallic,
                 const T* __restrict roughness, T* __restrict out_r, T* __restrict out_g,
                 T* __restrict out_b) {
    const T pi = T(3.14159265358979323846);
    for (std::size_t i = 0; i < n; ++i) {
        const T nol = nx[i] * lx[i] + ny[i] * ly[i] + nz[i] * lz[i];
        const T nov = nx[i] * vx[i] + ny[i] * vy[i] + nz[i] * vz[i];
        const T hx = lx[i] + vx[i], hy = ly[i] + vy[i], hz = lz[i] + vz[i];
        const T len = std::sqrt(hx * hx + hy * hy + hz * hz);
        const T inv_len = T(1) / len;
        const T noh = (nx[i] * hx + ny[i] * hy + nz[i] * hz) * inv_len;
        // As facet's accuracy rewrites compute them (docs/ACCURACY.md): LoH = |L + V| / 2
        // (half_angle) and 1 - NoH^2 = |N x H|^2 for NoH in [0, 1] (lagrange, Filament's form).
        const T loh = T(0.5) * len;
        const T ux = hx * inv_len, uy = hy * inv_len, uz = hz * inv_len;
        const T cx = ny[i] * uz - nz[i] * uy, cy = nz[i] * ux - nx[i] * uz,
                cz = nx[i] * uy - ny[i] * ux;

        const T alpha = roughness[i] * roughness[i];
        const T k = alpha * alpha;
        const T a2 = std::max(k, T(1e-18));
        const T c = std::min(T(1), std::max(T(0), noh));  // NaN (L = -V) -> 0, as the guard
        const T sin2 = (noh >= T(0) && noh <= T(1)) ? cx * cx + cy * cy + cz * cz : T(1) - c * c;
        const T d = sin2 + c * c * a2;
        const T dist = a2 / (pi * d * d);
        const T vis = T(0.5) / std::max(nol * std::sqrt(nov * nov * (T(1) - k) + k) +
                                            nov * std::sqrt(nol * nol * (T(1) - k) + k),
                                        T(1e-20));
        const T s = T(1) - std::min(T(1), std::max(T(0), loh));
        const T s2 = s * s;
        const T s5 = s2 * s2 * s;
        const T spec = vis * dist;

        const T m = metallic[i];
        const T diffuse = (T(1) - m) / pi;
        const T f0_base = T(0.04) * (T(1) - m);
        const bool lit = nol > T(0) && nov > T(0);
        const T fr = f0_base + base_r[i] * m, fg = f0_base + base_g[i] * m,
                fb = f0_base + base_b[i] * m;
        out_r[i] = lit ? base_r[i] * diffuse + (fr + (T(1) - fr) * s5) * spec : T(0);
        out_g[i] = lit ? base_g[i] * diffuse + (fg + (T(1) - fg) * s5) * spec : T(0);
        out_b[i] = lit ? base_b[i] * diffuse + (fb + (T(1) - fb) * s5) * spec : T(0);
    }
}

}  // namespace facet::hand
