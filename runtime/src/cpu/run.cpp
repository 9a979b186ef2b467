// Runs compiled models over a sample set: the records are transposed into columns (the
// batched forms take structure of arrays) and evaluated in blocks that stay in cache.
#include <algorithm>

#include "facet/runtime/cpu.h"

namespace facet::rt {

namespace {

constexpr size_t kBlock = 4096;

template <typename T, typename Fn>
void runBlocks(const SampleSet& s, Fn fn, std::vector<T>* out) {
    const size_t n = s.count(), stride = s.stride;
    out->assign(n * 3, T(0));
    std::vector<T> cols(stride * kBlock), res(3 * kBlock);
    std::vector<const T*> in(stride);
    std::vector<T*> o(3);
    for (size_t b = 0; b < n; b += kBlock) {
        size_t len = std::min(kBlock, n - b);
        for (size_t i = 0; i < len; ++i) {
            const float* r = s.record(b + i);
            for (size_t c = 0; c < stride; ++c) cols[c * kBlock + i] = static_cast<T>(r[c]);
        }
        for (size_t c = 0; c < stride; ++c) in[c] = &cols[c * kBlock];
        for (int c = 0; c < 3; ++c) o[c] = &res[c * kBlock];
        fn(len, in.data(), o.data());
        for (size_t i = 0; i < len; ++i)
            for (int c = 0; c < 3; ++c) (*out)[(b + i) * 3 + c] = res[c * kBlock + i];
    }
}

}  // namespace

void runCpuF32(const CpuModel& m, const SampleSet& s, std::vector<float>* out) {
    runBlocks<float>(s, m.f32, out);
}

void runCpuF64(const CpuModel& m, const SampleSet& s, std::vector<double>* out) {
    runBlocks<double>(s, m.f64, out);
}

}  // namespace facet::rt
