// The hand-written baseline of `facet bench` (hand_standard.h).
#include "hand_standard.h"

#include <vector>

#include "hand/standard_soa.h"

namespace facet::rt {
namespace {

template <typename T>
bool timeHand(const SampleSet& s, unsigned reps, unsigned threads, timing::Timing* t) {
    const size_t n = s.count();
    std::vector<std::vector<T>> c(s.stride, std::vector<T>(n));
    for (size_t i = 0; i < n; ++i)
        for (size_t k = 0; k < s.stride; ++k) c[k][i] = static_cast<T>(s.record(i)[k]);
    std::vector<T> r(n), g(n), b(n);
    return timing::timeRuns(
        reps,
        [&] {
            timing::split(n, threads, [&](size_t lo, size_t len) {
                auto p = [&](int k) { return c[k].data() + lo; };
                hand::standardSoa<T>(len, p(0), p(1), p(2), p(3), p(4), p(5), p(6), p(7), p(8),
                                     p(12), p(13), p(14), p(15), p(16), r.data() + lo,
                                     g.data() + lo, b.data() + lo);
            });
            return true;
        },
        t);
}

}  // namespace

bool timeHandStandardF32(const SampleSet& s, unsigned reps, unsigned threads, timing::Timing* t) {
    return timeHand<float>(s, reps, threads, t);
}

bool timeHandStandardF64(const SampleSet& s, unsigned reps, unsigned threads, timing::Timing* t) {
    return timeHand<double>(s, reps, threads, t);
}

}  // namespace facet::rt
