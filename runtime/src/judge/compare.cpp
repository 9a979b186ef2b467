// Comparing two backends value by value, in chunks: running counts and maxima, an ulp histogram
// for the p99, the worst values with their inputs.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "facet/runtime/judge.h"
#include "facet/runtime/parts.h"

namespace facet::rt {

namespace {

using Worst = PairReport::Worst;

// Failures: the largest excess over the tolerance first (NaN excess, a non-finite value, before
// any number); ties keep the earlier value.
bool worseFailure(const Worst& x, const Worst& y) {
    double ex = std::fabs(x.a - x.b) - x.allowed, ey = std::fabs(y.a - y.b) - y.allowed;
    if (std::isnan(ex) != std::isnan(ey)) return std::isnan(ex);
    return ex > ey;
}
// Distances: the largest ulp distance first; ties keep the earlier value.
bool fartherApart(const Worst& x, const Worst& y) {
    return x.ulp > y.ulp;
}

int log2Floor(uint64_t u) {
    return 63 - __builtin_clzll(u);
}

}  // namespace

PairAccumulator::PairAccumulator(Backend a, Backend b, std::string tolerance_words)
    : exact_(kExactUlps, 0) {
    r_.a = a;
    r_.b = b;
    r_.tolerance = std::move(tolerance_words);
}

void PairAccumulator::keep(std::vector<Worst>* list, bool failure, Worst w, const float* records,
                           uint32_t stride, size_t chunk_sample, const uint8_t* regions) {
    auto before = failure ? worseFailure : fartherApart;
    if (list->size() == kWorst && !before(w, list->back())) return;
    if (records)
        w.inputs.assign(records + chunk_sample * stride, records + (chunk_sample + 1) * stride);
    if (regions) w.region = regions[chunk_sample];
    // After the entries it is not worse than: among equals the earlier value stays first.
    auto at = std::upper_bound(list->begin(), list->end(), w,
                               [&](const Worst& x, const Worst& y) { return before(x, y); });
    list->insert(at, std::move(w));
    if (list->size() > kWorst) list->pop_back();
}

// max_rel is max_i diff_i / max(|b_i|, F), F = 1e-6 × the largest |b| of the whole stream,
// known only at its end. As a function of F each value is g_i(F) = diff_i / max(|b_i|, F),
// non-increasing; g_k >= g_i for every F when diff_k >= diff_i and r_k >= r_i (r = diff / |b|;
// this holds for the rounded quotients too, division being monotone). So the values no other
// value dominates that way, a front sorted by diff ascending and so r descending, give the
// maximum exactly; a value with |b_i| at or below the floor so far (which only grows) counts as
// diff_i / F, and of those only the largest diff is kept.
void PairAccumulator::noteRelative(double diff, double abs_b) {
    if (!(diff > 0)) return;
    if (abs_b <= 1e-6 * largest_b_) {
        small_diff_ = std::max(small_diff_, diff);
        return;
    }
    const RelPoint p{diff, abs_b, diff / abs_b};
    // Dominated by the front's last point (its largest difference, its smallest ratio): most
    // values are, and the search below would find the same.
    if (!rel_front_.empty() && rel_front_.back().diff >= diff && rel_front_.back().r >= p.r) return;
    auto at = std::lower_bound(rel_front_.begin(), rel_front_.end(), diff,
                               [](const RelPoint& x, double d) { return x.diff < d; });
    if (at != rel_front_.end() && at->r >= p.r) return;  // dominated
    auto from = at;
    while (from != rel_front_.begin() && (from - 1)->r <= p.r) --from;
    auto to = at;
    while (to != rel_front_.end() && to->diff <= diff && to->r <= p.r) ++to;
    rel_front_.insert(rel_front_.erase(from, to), p);
}

void PairAccumulator::add(size_t first_sample, size_t n, const double* a, const double* b,
                          const double* allowed_abs, const uint8_t* unstable, const float* records,
                          uint32_t stride, const uint8_t* regions, unsigned threads) {
    const size_t samples = n / 3;
    const size_t parts = n % 3 != 0 ? 1 : partsFor(samples, 32768, threads);
    if (parts == 1) {
        addSerial(first_sample, n, a, b, allowed_abs, unstable, records, stride, regions);
        return;
    }
    // Each part of the samples into an accumulator of its own, part 0 into this one.
    std::vector<PairAccumulator> later(parts - 1, PairAccumulator(r_.a, r_.b, ""));
    forEachPart(samples, parts, [&](size_t p, size_t lo, size_t hi) {
        PairAccumulator& into = p == 0 ? *this : later[p - 1];
        into.addSerial(
            first_sample + lo, (hi - lo) * 3, a + lo * 3, b + lo * 3,
            allowed_abs ? allowed_abs + lo * 3 : nullptr, unstable ? unstable + lo * 3 : nullptr,
            records ? records + lo * stride : nullptr, stride, regions ? regions + lo : nullptr);
    });
    for (const PairAccumulator& part : later) merge(part);
}

void PairAccumulator::merge(const PairAccumulator& later) {
    const PairReport& o = later.r_;
    r_.values += o.values;
    r_.nonfinite_mismatch += o.nonfinite_mismatch;
    r_.over_tolerance += o.over_tolerance;
    r_.unstable += o.unstable;
    r_.max_ulp = std::max(r_.max_ulp, o.max_ulp);
    r_.bounded = r_.bounded || o.bounded;
    r_.max_over_bound = std::max(r_.max_over_bound, o.max_over_bound);
    for (size_t d = 0; d < kExactUlps; ++d) exact_[d] += later.exact_[d];
    for (size_t e = 0; e < log2_.size(); ++e) log2_[e] += later.log2_[e];
    // The relative error: each value's contribution is diff / max(|b|, floor) whichever list it
    // sits in (see noteRelative), so the later points are noted again against the larger |b|.
    largest_b_ = std::max(largest_b_, later.largest_b_);
    small_diff_ = std::max(small_diff_, later.small_diff_);
    for (const RelPoint& p : later.rel_front_) noteRelative(p.diff, p.abs_b);
    // Each list is the stream's first kWorst by its order, ties to the earlier value: the
    // later part's entries, in their order, after ours among equals.
    for (const Worst& w : later.fails_) keep(&fails_, true, w, nullptr, 0, 0, nullptr);
    for (const Worst& w : later.largest_) keep(&largest_, false, w, nullptr, 0, 0, nullptr);
}

void PairAccumulator::addSerial(size_t first_sample, size_t n, const double* a, const double* b,
                                const double* allowed_abs, const uint8_t* unstable,
                                const float* records, uint32_t stride, const uint8_t* regions) {
    r_.values += n;
    for (size_t i = 0; i < n; ++i) {
        const double allowed = allowed_abs ? allowed_abs[i] : 0.0;
        // The same finite value on both sides (lavapipe and the CPU agree bit for bit on every
        // model of + - * / sqrt): what the general case below records for it, without its
        // work: distance 0, no relative error, within any tolerance, nothing to keep.
        if (std::memcmp(&a[i], &b[i], sizeof(double)) == 0 && std::isfinite(a[i]) && allowed >= 0) {
            largest_b_ = std::max(largest_b_, std::fabs(b[i]));
            if (unstable && unstable[i]) ++r_.unstable;
            if (allowed > 0) r_.bounded = true;
            ++exact_[0];
            continue;
        }
        const float fa = static_cast<float>(a[i]), fb = static_cast<float>(b[i]);
        const bool finite_a = std::isfinite(a[i]), finite_b = std::isfinite(b[i]);
        const uint64_t u = ulpDistance(fa, fb);
        if (finite_b) largest_b_ = std::max(largest_b_, std::fabs(b[i]));
        // The distance that enters the p99 and the largest distances: 0 for NaN against a
        // number and at unstable branches.
        uint64_t dist = u == UINT64_MAX ? 0 : u;
        bool failed = false;
        if (finite_a != finite_b || (!finite_a && !(fa == fb || (fa != fa && fb != fb)))) {
            ++r_.nonfinite_mismatch;
            failed = true;
        } else if (finite_a) {
            const double diff = std::fabs(a[i] - b[i]);
            if (unstable && unstable[i]) {
                ++r_.unstable;
                dist = 0;
            } else {
                r_.max_ulp = std::max(r_.max_ulp, dist);
                noteRelative(diff, std::fabs(b[i]));
            }
            const bool ok = allowed == 0 ? fa == fb || (fa == 0 && fb == 0) : diff <= allowed;
            if (allowed > 0) {
                r_.bounded = true;
                r_.max_over_bound = std::max(r_.max_over_bound, diff / allowed);
            }
            if (!ok) {
                ++r_.over_tolerance;
                failed = true;
            }
        }
        if (dist < kExactUlps)
            ++exact_[dist];
        else
            ++log2_[log2Floor(dist)];
        const size_t chunk_sample = i / 3;
        const size_t sample = first_sample + chunk_sample;
        const int channel = static_cast<int>(i % 3);
        if (failed)
            keep(&fails_, true, {sample, channel, a[i], b[i], allowed, u, 0, {}}, records, stride,
                 chunk_sample, regions);
        if (dist != 0 && (largest_.size() < kWorst || dist > largest_.back().ulp))
            keep(&largest_, false, {sample, channel, a[i], b[i], allowed, dist, 0, {}}, records,
                 stride, chunk_sample, regions);
    }
}

void PairAccumulator::takeFiguresOf(const PairAccumulator& other) {
    const Backend a = r_.a, b = r_.b;
    std::string words = std::move(r_.tolerance);
    *this = other;
    r_.a = a, r_.b = b, r_.tolerance = std::move(words);
}

PairReport PairAccumulator::finish() const {
    PairReport r = r_;
    const double floor = std::max(1e-6 * largest_b_, 1e-30);
    r.max_rel = small_diff_ / floor;
    for (const RelPoint& p : rel_front_)
        r.max_rel = std::max(r.max_rel, p.diff / std::max(p.abs_b, floor));
    if (r.values) {
        // The k-th smallest distance (0-based), k = floor(0.99 n), at most n - 1.
        const uint64_t k = std::min<uint64_t>(
            r.values - 1, static_cast<uint64_t>(0.99 * static_cast<double>(r.values)));
        uint64_t seen = 0;
        bool found = false;
        for (uint64_t d = 0; d < kExactUlps && !found; ++d) {
            seen += exact_[d];
            if (seen > k) r.p99_ulp = d, found = true;
        }
        for (int e = log2Floor(kExactUlps); e < 64 && !found; ++e) {
            seen += log2_[e];
            if (seen > k) {
                // An upper bound: the bucket's top edge.
                r.p99_ulp = e == 63 ? UINT64_MAX - 1 : (uint64_t{1} << (e + 1)) - 1;
                r.p99_exact = false;
                found = true;
            }
        }
    }
    // Failures first, then the largest distances not already listed.
    for (const Worst& w : fails_) r.worst.push_back(w);
    const size_t want = kWorst - r.worst.size();
    for (size_t j = 0; j < want && j < largest_.size(); ++j) {
        const Worst& w = largest_[j];
        bool dup = false;
        for (const Worst& x : r.worst) dup |= x.sample == w.sample && x.channel == w.channel;
        if (!dup) r.worst.push_back(w);
    }
    return r;
}

PairReport comparePair(Backend a_backend, Backend b_backend, const std::vector<double>& a,
                       const std::vector<double>& b, const std::vector<double>& allowed_abs,
                       const std::string& tolerance_words, const std::vector<uint8_t>* unstable) {
    PairAccumulator acc(a_backend, b_backend, tolerance_words);
    acc.add(0, a.size(), a.data(), b.data(), allowed_abs.data(),
            unstable ? unstable->data() : nullptr, nullptr, 0, nullptr);
    return acc.finish();
}

}  // namespace facet::rt
