// Runs compiled models over a sample set. The compiled code reads the records in place (each
// block of FACET_ABI_BLOCK records transposed into columns in cache, facet_abi_kernels.h);
// the runner splits the samples over threads by index, at block boundaries, so every sample is
// evaluated in the same block position whatever the thread count: the same bits.
#include <algorithm>
#include <thread>

#include "facet/runtime/cpu.h"

namespace facet::rt {

namespace {

// Below this many samples per thread a thread costs more than it saves.
constexpr size_t kMinPerThread = 16 * FACET_ABI_BLOCK;

// Calls fn(first, n) over [0, count) in ranges that start at multiples of FACET_ABI_BLOCK.
template <typename Fn>
void parallelFor(size_t count, unsigned threads, Fn fn) {
    const size_t blocks = (count + FACET_ABI_BLOCK - 1) / FACET_ABI_BLOCK;
    size_t t = std::min<size_t>(cpuThreads(threads), std::max<size_t>(1, count / kMinPerThread));
    t = std::min(t, std::max<size_t>(blocks, 1));
    if (t <= 1) {
        if (count) fn(size_t(0), count);
        return;
    }
    const size_t per = (blocks + t - 1) / t * FACET_ABI_BLOCK;
    std::vector<std::thread> pool;
    for (size_t k = 1; k < t; ++k) {
        const size_t first = k * per;
        if (first >= count) break;
        pool.emplace_back([=] { fn(first, std::min(per, count - first)); });
    }
    fn(size_t(0), std::min(per, count));
    for (std::thread& th : pool) th.join();
}

}  // namespace

unsigned cpuThreads(unsigned threads) {
    if (threads) return threads;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw ? hw : 1;
}

void runCpuF32(const CpuModel& m, const SampleSet& s, std::vector<float>* out, unsigned threads) {
    const size_t n = s.count();
    out->resize(n * 3);
    parallelFor(n, threads, [&](size_t first, size_t len) {
        m.f32_records(len, s.record(first), out->data() + first * 3);
    });
}

void runCpuF64(const CpuModel& m, const SampleSet& s, std::vector<double>* out, unsigned threads) {
    const size_t n = s.count();
    out->resize(n * 3);
    parallelFor(n, threads, [&](size_t first, size_t len) {
        m.f64_records(len, s.record(first), out->data() + first * 3);
    });
}

void runCpuColumnsF32(const CpuModel& m, size_t count, const float* const* in, float* const* out,
                      unsigned threads) {
    parallelFor(count, threads, [&](size_t first, size_t len) {
        std::vector<const float*> i(m.record_floats);
        for (size_t c = 0; c < i.size(); ++c) i[c] = in[c] + first;
        float* o[3] = {out[0] + first, out[1] + first, out[2] + first};
        m.f32(len, i.data(), o);
    });
}

}  // namespace facet::rt
