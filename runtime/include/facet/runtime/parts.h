// Work split over the cores in contiguous parts, for stages whose every item is computed alone
// (so the split changes no result): the sample generator, the compiled bounds, the comparison of
// two backends and the exact reference.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace facet::rt {

/// How many parts `n` items make with at least `min_part` each, on `threads` threads (0: every
/// core): at least 1.
inline size_t partsFor(size_t n, size_t min_part, unsigned threads = 0) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    return std::max<size_t>(1, std::min<size_t>(threads, n / min_part));
}

/// fn(p, lo, hi) for each part p < parts, [lo, hi) = [n·p/parts, n·(p+1)/parts) of [0, n):
/// part 0 on the calling thread, the others on threads of their own; returns when all have.
template <typename Fn>
void forEachPart(size_t n, size_t parts, Fn fn) {
    std::vector<std::thread> pool;
    for (size_t p = 1; p < parts; ++p)
        pool.emplace_back([&fn, n, p, parts] { fn(p, n * p / parts, n * (p + 1) / parts); });
    fn(size_t{0}, size_t{0}, n / parts);
    for (std::thread& t : pool) t.join();
}

/// fn(i) for each i < n, the items taken one at a time by whichever of `threads` threads (0: every
/// core; the calling thread is one) is free: for items of very unequal cost (the energy lab's
/// integrals), where contiguous parts would leave a core idle. The first exception an item throws
/// is rethrown here once every thread has stopped; the items not yet started are then skipped.
template <typename Fn>
void forEachIndex(size_t n, Fn fn, unsigned threads = 0) {
    std::atomic<size_t> next{0};
    std::exception_ptr failed;
    std::mutex mu;
    auto work = [&] {
        for (size_t i = next++; i < n; i = next++) {
            try {
                fn(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(mu);
                if (!failed) failed = std::current_exception();
                next = n;
            }
        }
    };
    const size_t workers = partsFor(n, 1, threads);
    std::vector<std::thread> pool;
    for (size_t t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    if (failed) std::rethrow_exception(failed);
}

}  // namespace facet::rt
