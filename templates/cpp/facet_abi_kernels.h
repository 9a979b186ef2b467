// Helpers of the generated ABI sources (cpp/<unit>_abi.cpp): the attribute of the out-of-line
// column kernels and the evaluation of sample records block by block: FACET_ABI_BLOCK records
// are transposed into columns that stay in the first-level cache (eight records at a time, by
// vector shuffles), the columns kernel runs on them, and its three result columns are
// interleaved into the output.
#ifndef FACET_ABI_KERNELS_H_
#define FACET_ABI_KERNELS_H_

#include <cstddef>
#include <cstring>

#if defined(__GNUC__) || defined(__clang__)
// The batch inlined into a caller whose pointers are not __restrict does not vectorize (GCC 12:
// "no vectype for stmt"). A kernel is therefore a function of its own with __restrict column
// pointers, into which everything it calls is inlined (flatten): the loop sees the pointers
// do not alias, and no code compiled with this unit's flags leaves as a shared inline symbol.
#define FACET_KERNEL __attribute__((noinline, flatten))
#else
#define FACET_KERNEL
#endif

namespace facet::abi {

#if defined(__clang__)
typedef float v8f __attribute__((ext_vector_type(8)));
#define FACET_SHUFFLE8(a, b, i0, i1, i2, i3, i4, i5, i6, i7) \
    __builtin_shufflevector(a, b, i0, i1, i2, i3, i4, i5, i6, i7)
#elif defined(__GNUC__)
typedef float v8f __attribute__((vector_size(32)));
typedef int v8i __attribute__((vector_size(32)));
#define FACET_SHUFFLE8(a, b, i0, i1, i2, i3, i4, i5, i6, i7) \
    __builtin_shuffle(a, b, v8i{i0, i1, i2, i3, i4, i5, i6, i7})
#endif

/// Eight records of S floats at `rec` into columns: cols[k * B + j] = rec[j * S + k], j < 8.
template <unsigned S>
inline void transpose8(const float* rec, float* cols, std::size_t B) {
    unsigned t = 0;
#ifdef FACET_SHUFFLE8
    // 8 x 8 tiles: pairs interleaved, then pairs of pairs, then halves (unpck, shufps, perm2f128).
    for (; t + 8 <= S; t += 8) {
        v8f v[8], a[8], b[8];
        for (int j = 0; j < 8; ++j) std::memcpy(&v[j], rec + j * S + t, sizeof(v8f));
        for (int j = 0; j < 8; j += 2) {
            a[j] = FACET_SHUFFLE8(v[j], v[j + 1], 0, 8, 1, 9, 4, 12, 5, 13);
            a[j + 1] = FACET_SHUFFLE8(v[j], v[j + 1], 2, 10, 3, 11, 6, 14, 7, 15);
        }
        for (int j = 0; j < 8; j += 4)
            for (int h = 0; h < 2; ++h) {
                b[j + 2 * h] = FACET_SHUFFLE8(a[j + h], a[j + h + 2], 0, 1, 8, 9, 4, 5, 12, 13);
                b[j + 2 * h + 1] =
                    FACET_SHUFFLE8(a[j + h], a[j + h + 2], 2, 3, 10, 11, 6, 7, 14, 15);
            }
        for (int k = 0; k < 4; ++k) {
            const v8f lo = FACET_SHUFFLE8(b[k], b[k + 4], 0, 1, 2, 3, 8, 9, 10, 11);
            const v8f hi = FACET_SHUFFLE8(b[k], b[k + 4], 4, 5, 6, 7, 12, 13, 14, 15);
            std::memcpy(cols + (t + k) * B, &lo, sizeof(v8f));
            std::memcpy(cols + (t + k + 4) * B, &hi, sizeof(v8f));
        }
    }
#endif
    for (; t < S; ++t)
        for (unsigned j = 0; j < 8; ++j) cols[t * B + j] = rec[j * S + t];
}

/// Records [0, n) of `rec` (n <= B) into the columns cols[k * B + j].
template <unsigned S>
inline void toColumns(const float* rec, std::size_t n, float* cols, std::size_t B) {
    std::size_t j = 0;
    for (; j + 8 <= n; j += 8) transpose8<S>(rec + j * S, cols + j, B);
    for (; j < n; ++j)
        for (unsigned k = 0; k < S; ++k) cols[k * B + j] = rec[j * S + k];
}

template <unsigned S>
inline void recordsF32(std::size_t count, const float* rec, float* out,
                       void (*kernel)(std::size_t, const float* const*, float* const*)) {
    constexpr std::size_t B = FACET_ABI_BLOCK;
    alignas(64) float cols[S * B];
    alignas(64) float res[3 * B];
    const float* in[S];
    float* o[3] = {res, res + B, res + 2 * B};
    for (unsigned k = 0; k < S; ++k) in[k] = cols + k * B;
    for (std::size_t b = 0; b < count; b += B) {
        const std::size_t n = count - b < B ? count - b : B;
        toColumns<S>(rec + b * S, n, cols, B);
        kernel(n, in, o);
        float* d = out + b * 3;
        for (std::size_t j = 0; j < n; ++j) {
            d[3 * j] = res[j];
            d[3 * j + 1] = res[B + j];
            d[3 * j + 2] = res[2 * B + j];
        }
    }
}

template <unsigned S>
inline void recordsF64(std::size_t count, const float* rec, double* out,
                       void (*kernel)(std::size_t, const double* const*, double* const*)) {
    constexpr std::size_t B = FACET_ABI_BLOCK;
    alignas(64) float cols[S * B];
    alignas(64) double dcols[S * B];
    alignas(64) double res[3 * B];
    const double* in[S];
    double* o[3] = {res, res + B, res + 2 * B};
    for (unsigned k = 0; k < S; ++k) in[k] = dcols + k * B;
    for (std::size_t b = 0; b < count; b += B) {
        const std::size_t n = count - b < B ? count - b : B;
        toColumns<S>(rec + b * S, n, cols, B);
        for (unsigned k = 0; k < S; ++k)
            for (std::size_t j = 0; j < n; ++j) dcols[k * B + j] = cols[k * B + j];
        kernel(n, in, o);
        double* d = out + b * 3;
        for (std::size_t j = 0; j < n; ++j) {
            d[3 * j] = res[j];
            d[3 * j + 1] = res[B + j];
            d[3 * j + 2] = res[2 * B + j];
        }
    }
}

}  // namespace facet::abi

#endif  // FACET_ABI_KERNELS_H_
