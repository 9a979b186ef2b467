// Timing shared by `facet bench` and `facet chart`: the median of repeated runs after an
// untimed one, and a split of [0, n) over threads by index.
#pragma once

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "facet/runtime/sweep.h"
#include "facet/runtime/vulkan.h"

namespace facet::rt::timing {

inline double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

struct Timing {
    double median = 0, min = 0, max = 0;
};

// One untimed run, then `reps` timed ones.
template <typename Fn>
bool timeRuns(unsigned reps, Fn fn, Timing* t) {
    if (!fn()) return false;
    std::vector<double> s;
    for (unsigned r = 0; r < reps; ++r) {
        const double t0 = now();
        if (!fn()) return false;
        s.push_back(now() - t0);
    }
    std::sort(s.begin(), s.end());
    const size_t n = s.size();
    t->median = n % 2 ? s[n / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
    t->min = s.front();
    t->max = s.back();
    return true;
}

// fn(first, len) over [0, n) on `threads` threads, by index (as the CPU runner splits).
template <typename Fn>
void split(size_t n, unsigned threads, Fn fn) {
    std::vector<std::thread> pool;
    const size_t per = (n + threads - 1) / threads;
    for (unsigned t = 1; t < threads; ++t) {
        const size_t lo = t * per;
        if (lo < n) pool.emplace_back([=] { fn(lo, std::min(per, n - lo)); });
    }
    fn(0, std::min(per, n));
    for (auto& th : pool) th.join();
}

// A device sweep by `kernel` (createSweepKernel) of `count` samples of the stream of `seed`,
// timed as timeRuns times.
inline bool timeSweep(VulkanContext& vk, const Kernel& kernel, uint64_t seed, size_t count,
                      unsigned reps, Timing* t, std::string* error) {
    SweepRequest req;
    req.seed = seed;
    req.count = std::min<size_t>(count, size_t{1} << 32);
    SweepStats stats;
    return timeRuns(
        reps, [&] { return vk.sweep(kernel, req, &stats, nullptr, error); }, t);
}

}  // namespace facet::rt::timing
