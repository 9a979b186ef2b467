// facet's C ABI for compiled models: a table of entries, one per model or material, each with
// a batched float and double evaluator over columns (structure of arrays). The CPU runner
// finds the table of a unit by the symbol facet_abi_<unit> (from a shared object it compiled,
// or linked in for the standard library).
#ifndef FACET_ABI_H_
#define FACET_ABI_H_

#include <cstddef>

#define FACET_ABI_VERSION 1

extern "C" {
/// in: record_floats column pointers (N.xyz L.xyz V.xyz T.xyz, then parameter lanes);
/// out: three column pointers (r, g, b). count elements each.
typedef void (*FacetBatchF32)(std::size_t count, const float* const* in, float* const* out);
typedef void (*FacetBatchF64)(std::size_t count, const double* const* in, double* const* out);

struct FacetAbiEntry {
    const char* name;
    const char* kind;  // "model", "material" or "term" (a term alone: no horizon rule)
    unsigned record_floats;
    FacetBatchF32 f32;
    FacetBatchF64 f64;
};
}

#endif  // FACET_ABI_H_
