// facet's C ABI for compiled models: a table of entries, one per model or material, each with
// batched float and double evaluators over columns (structure of arrays) and over sample
// records (the record layout of facet/layout.h, record_floats floats per sample). The CPU
// runner finds the table of a unit by the symbol facet_abi_<unit> (from a shared object it
// compiled, or linked in for the standard library).
#ifndef FACET_ABI_H_
#define FACET_ABI_H_

#include <cstddef>

#define FACET_ABI_VERSION 2

extern "C" {
/// in: record_floats column pointers (N.xyz L.xyz V.xyz T.xyz, then parameter lanes);
/// out: three column pointers (r, g, b). count elements each.
typedef void (*FacetBatchF32)(std::size_t count, const float* const* in, float* const* out);
typedef void (*FacetBatchF64)(std::size_t count, const double* const* in, double* const* out);
/// records: count records of record_floats floats; out: count * 3 values (r, g, b per
/// sample). The double form evaluates the reference on the same float records. A sample's
/// value does not depend on where in `records` it is (the loop is cut into the same blocks of
/// FACET_ABI_BLOCK samples from the first record whatever count is).
typedef void (*FacetRecordsF32)(std::size_t count, const float* records, float* out);
typedef void (*FacetRecordsF64)(std::size_t count, const float* records, double* out);

struct FacetAbiEntry {
    const char* name;
    const char* kind;  // "model", "material" or "term" (a term alone: no horizon rule)
    unsigned record_floats;
    FacetBatchF32 f32;
    FacetBatchF64 f64;
    FacetRecordsF32 f32_records;
    FacetRecordsF64 f64_records;
};
}

/// Samples per block of the record evaluators: a block's columns stay in the first-level cache.
#define FACET_ABI_BLOCK 256

#endif  // FACET_ABI_H_
