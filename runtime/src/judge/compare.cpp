// Comparing two backends value by value, in chunks: running counts and maxima, an ulp histogram
// for the p99, the worst values with their inputs.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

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
    : exact_(kFirstExact, 0) {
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
    for (PairAccumulator& part : later) part.blocks_ = blocks_;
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
    if (later.exact_.size() > exact_.size()) exact_.resize(later.exact_.size(), 0);
    for (size_t d = 0; d < later.exact_.size(); ++d) exact_[d] += later.exact_[d];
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

namespace {

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(FACET_COMPARE_NO_CLONES) && !defined(__SANITIZE_ADDRESS__)
#define FACET_COMPARE_CLONES \
    __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define FACET_COMPARE_CLONES
#endif

inline uint64_t bitsOf(double v) {
    uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
}
inline uint64_t maskOf(bool keep) {
    return uint64_t{0} - static_cast<uint64_t>(keep);
}
inline double doubleOf(uint64_t u) {
    double v;
    std::memcpy(&v, &u, sizeof v);
    return v;
}

// The running state a block of values is measured against, taken at the block's start.
struct BlockState {
    uint64_t keep_ulp;  // a distance above it would enter the largest distances
    double small_b;     // |b| at or below it: the relative error's small list (noteRelative)
    // kFrontPoints points of the relative front, spread over it from its first point to its
    // last (repeated where it has fewer); (0, -1) where it is empty: no value is below it.
    static constexpr size_t kFrontPoints = 8;
    double front_diff[kFrontPoints], front_r[kFrontPoints];
};

// What a block of plain values adds to the figures.
struct BlockFigures {
    static constexpr size_t kB = 64;         // values per block
    static constexpr uint64_t kCounted = 4;  // distances below it are counted here, not stored
    uint64_t dist[kB];                       // the histogram's distance of each value
    uint64_t counts[kCounted];
    uint64_t largest_dist;  // of dist[], 0 where every distance is below kCounted
    bool all_equal;         // every value bit-equal (plainBlock): equalBlock would have done
    size_t unstable;
    bool bounded;
    uint64_t max_ulp;
    double max_over_bound, largest_b, small_diff;
};

// Whether every value of the block [0, m) is plain, and then (only then) its figures. A value is
// plain when addValue records it as the block's figures say, whatever the values before it in
// the block:
// - bit-equal and finite, with an allowance of at least 0 (addValue's fast path), or
// - finite on both sides, within a positive allowance, at a distance below kExactUlps that the
//   largest distances would not keep, and, unless it is at an unstable branch, with a relative
//   error that noteRelative drops (no difference, or dominated by a point of the front) or puts
//   in its small list.
// The state only grows along a block (the largest |b|, the floor of the largest distances), so a
// value plain against the block's start is plain where it stands, with one difference that no
// report shows: a dominated value that the floor grown inside the block would put in the small
// list is left out of it. Its figure there, diff / F (F the floor at finish, at least |b|), is at
// most diff / |b|, which its dominating point's figure is not below. One branch-free loop that
// GCC vectorizes, of the same IEEE operations as addValue's.
FACET_COMPARE_CLONES __attribute__((noinline)) bool plainBlock(
    size_t m, const double* a, const double* b, const double* allowed, const uint8_t* unstable,
    const BlockState& st, BlockFigures* f) {
    constexpr double kMax = std::numeric_limits<double>::max();
    // Sums, not ands and ors of bools; maxima of doubles that are at least 0 (or +Inf) as maxima
    // of their bits, which order them alike; a value left out is 0, its bits masked off. GCC 12
    // vectorizes none of the other spellings (std::max of doubles for its NaN and -0 rules, a
    // select in a reduction as a conditional reduction).
    uint64_t not_plain = 0, equal_n = 0, unstable_n = 0, bounded = 0;
    uint64_t max_ulp = 0, largest_dist = 0, max_ob = 0, largest_b = 0, small_diff = 0;
    uint64_t c0 = 0, c1 = 0, c2 = 0, c3 = 0;
    for (size_t i = 0; i < m; ++i) {
        const double x = a[i], y = b[i], al = allowed[i];
        const bool un = unstable[i] != 0;
        const bool finite = (std::fabs(x) <= kMax) & (std::fabs(y) <= kMax);
        const bool equal = (bitsOf(x) == bitsOf(y)) & finite & (al >= 0);
        // ulpDistance of the two floats (neither is NaN in a plain value).
        const float fx = static_cast<float>(x), fy = static_cast<float>(y);
        int32_t ix, iy;
        std::memcpy(&ix, &fx, sizeof ix);
        std::memcpy(&iy, &fy, sizeof iy);
        const int64_t kx = ix < 0 ? -static_cast<int64_t>(ix & 0x7fffffff) : ix;
        const int64_t ky = iy < 0 ? -static_cast<int64_t>(iy & 0x7fffffff) : iy;
        const int64_t d = kx - ky;
        const uint64_t u = static_cast<uint64_t>(d < 0 ? -d : d);
        const uint64_t dist = u & maskOf(!un);  // 0 at an unstable branch, as addValue's
        const double diff = std::fabs(x - y), abs_b = std::fabs(y);
        const bool small = abs_b <= st.small_b;
        // Dominated by a point of the front, then by the first point at or above its difference
        // too (r descends along the front): noteRelative's test.
        const double r = diff / abs_b;
        bool dominated = false;
        for (size_t k = 0; k < BlockState::kFrontPoints; ++k)
            dominated = dominated | ((st.front_diff[k] >= diff) & (st.front_r[k] >= r));
        const bool dropped = un | !(diff > 0) | small | dominated;
        const bool differs = finite & (al > 0) & (diff <= al) &
                             (dist < PairAccumulator::kExactUlps) & (dist <= st.keep_ulp) & dropped;
        not_plain += static_cast<uint64_t>(!(equal | differs));
        equal_n += static_cast<uint64_t>(equal);
        unstable_n += static_cast<uint64_t>(un);
        bounded += static_cast<uint64_t>(al > 0);
        max_ulp = std::max(max_ulp, dist);
        largest_dist = std::max(largest_dist, dist & maskOf(dist >= BlockFigures::kCounted));
        // addValue takes diff / al where al > 0. In a plain value al is 0 only where the two are
        // equal, and 0 / 0 is NaN, left out here; so is Inf / Inf (an infinite difference
        // within an infinite allowance), which std::max after the running maximum leaves out.
        const double ob = diff / al;
        max_ob = std::max(max_ob, bitsOf(ob) & maskOf(ob == ob));
        largest_b = std::max(largest_b, bitsOf(abs_b));
        small_diff = std::max(small_diff, bitsOf(diff) & maskOf(!un & small & (diff > 0)));
        c0 += static_cast<uint64_t>(dist == 0);
        c1 += static_cast<uint64_t>(dist == 1);
        c2 += static_cast<uint64_t>(dist == 2);
        c3 += static_cast<uint64_t>(dist == 3);
        f->dist[i] = dist;
    }
    f->counts[0] = c0, f->counts[1] = c1, f->counts[2] = c2, f->counts[3] = c3;
    f->largest_dist = largest_dist;
    f->all_equal = equal_n == m;
    f->unstable = unstable_n;
    f->bounded = bounded != 0;
    f->max_ulp = max_ulp;
    f->max_over_bound = doubleOf(max_ob);
    f->largest_b = doubleOf(largest_b);
    f->small_diff = doubleOf(small_diff);
    return not_plain == 0;
}

// Whether every value of the block [0, m) is bit-equal on both sides and finite, with an
// allowance of at least 0 (addValue's fast path: two float backends that agree), and then its
// figures (unstable, bounded, largest_b). The same loop as plainBlock's, with less in it.
FACET_COMPARE_CLONES __attribute__((noinline)) bool equalBlock(size_t m, const double* a,
                                                               const double* b,
                                                               const double* allowed,
                                                               const uint8_t* unstable,
                                                               BlockFigures* f) {
    constexpr double kMax = std::numeric_limits<double>::max();
    uint64_t not_equal = 0, unstable_n = 0, bounded = 0, largest_b = 0;
    for (size_t i = 0; i < m; ++i) {
        const double y = b[i], al = allowed[i];
        const bool equal = (bitsOf(a[i]) == bitsOf(y)) & (std::fabs(y) <= kMax) & (al >= 0);
        not_equal += static_cast<uint64_t>(!equal);
        unstable_n += static_cast<uint64_t>(unstable[i] != 0);
        bounded += static_cast<uint64_t>(al > 0);
        largest_b = std::max(largest_b, bitsOf(std::fabs(y)));
    }
    f->unstable = unstable_n;
    f->bounded = bounded != 0;
    f->largest_b = doubleOf(largest_b);
    return not_equal == 0;
}

// A block's allowances and flags where the caller gave none (plainBlock reads every entry).
constexpr double kNoAllowance[BlockFigures::kB] = {};
constexpr uint8_t kStable[BlockFigures::kB] = {};

}  // namespace

void PairAccumulator::addSerial(size_t first_sample, size_t n, const double* a, const double* b,
                                const double* allowed_abs, const uint8_t* unstable,
                                const float* records, uint32_t stride, const uint8_t* regions) {
    r_.values += n;
    BlockFigures f;
    // equalBlock first while the blocks are all-equal (two float backends that agree): it is
    // cheaper than plainBlock, which records equal values too, but a wasted pass where they
    // differ (against the reference), so after a block that was not it is left out until
    // plainBlock sees an all-equal block again.
    bool try_equal = true;
    for (size_t lo = 0; lo < n; lo += BlockFigures::kB) {
        const size_t m = std::min(BlockFigures::kB, n - lo);
        if (blocks_) {
            const double* al = allowed_abs ? allowed_abs + lo : kNoAllowance;
            const uint8_t* un = unstable ? unstable + lo : kStable;
            if (try_equal && equalBlock(m, a + lo, b + lo, al, un, &f)) {
                r_.unstable += f.unstable;
                r_.bounded = r_.bounded || f.bounded;
                largest_b_ = std::max(largest_b_, f.largest_b);
                exact_[0] += m;
                continue;
            }
            BlockState st{
                largest_.size() == kWorst ? largest_.back().ulp : 0, 1e-6 * largest_b_, {}, {}};
            const size_t points = rel_front_.size();
            for (size_t k = 0; k < BlockState::kFrontPoints; ++k) {
                const size_t at = (points * k) / (BlockState::kFrontPoints - 1);
                const RelPoint* p = points == 0 ? nullptr : &rel_front_[std::min(at, points - 1)];
                st.front_diff[k] = p ? p->diff : 0.0;
                st.front_r[k] = p ? p->r : -1.0;
            }
            try_equal = false;
            if (plainBlock(m, a + lo, b + lo, al, un, st, &f)) {
                try_equal = f.all_equal;
                r_.unstable += f.unstable;
                r_.bounded = r_.bounded || f.bounded;
                r_.max_ulp = std::max(r_.max_ulp, f.max_ulp);
                r_.max_over_bound = std::max(r_.max_over_bound, f.max_over_bound);
                largest_b_ = std::max(largest_b_, f.largest_b);
                small_diff_ = std::max(small_diff_, f.small_diff);
                for (uint64_t d = 0; d < BlockFigures::kCounted; ++d) exact_[d] += f.counts[d];
                if (f.largest_dist != 0) {
                    if (f.largest_dist >= exact_.size()) growExact(f.largest_dist);
                    for (size_t i = 0; i < m; ++i)
                        if (f.dist[i] >= BlockFigures::kCounted) ++exact_[f.dist[i]];
                }
                continue;
            }
        }
        for (size_t i = lo; i < lo + m; ++i)
            addValue(first_sample, i, a, b, allowed_abs, unstable, records, stride, regions);
    }
}

void PairAccumulator::addValue(size_t first_sample, size_t i, const double* a, const double* b,
                               const double* allowed_abs, const uint8_t* unstable,
                               const float* records, uint32_t stride, const uint8_t* regions) {
    const double allowed = allowed_abs ? allowed_abs[i] : 0.0;
    // The same finite value on both sides (lavapipe and the CPU agree bit for bit on every
    // model of + - * / sqrt): what the general case below records for it, without its
    // work: distance 0, no relative error, within any tolerance, nothing to keep.
    if (std::memcmp(&a[i], &b[i], sizeof(double)) == 0 && std::isfinite(a[i]) && allowed >= 0) {
        largest_b_ = std::max(largest_b_, std::fabs(b[i]));
        if (unstable && unstable[i]) ++r_.unstable;
        if (allowed > 0) r_.bounded = true;
        ++exact_[0];
        return;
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
    if (dist < kExactUlps) {
        if (dist >= exact_.size()) growExact(dist);
        ++exact_[dist];
    } else {
        ++log2_[log2Floor(dist)];
    }
    const size_t chunk_sample = i / 3;
    const size_t sample = first_sample + chunk_sample;
    const int channel = static_cast<int>(i % 3);
    if (failed)
        keep(&fails_, true, {sample, channel, a[i], b[i], allowed, u, 0, {}}, records, stride,
             chunk_sample, regions);
    if (dist != 0 && (largest_.size() < kWorst || dist > largest_.back().ulp))
        keep(&largest_, false, {sample, channel, a[i], b[i], allowed, dist, 0, {}}, records, stride,
             chunk_sample, regions);
}

void PairAccumulator::growExact(uint64_t dist) {
    size_t size = exact_.size();
    while (size <= dist) size *= 2;  // kExactUlps is a power of two, as kFirstExact is
    exact_.resize(size, 0);
}

std::vector<uint64_t> PairAccumulator::ulpHistogram() const {
    std::vector<uint64_t> h = exact_;
    h.resize(kExactUlps, 0);
    h.insert(h.end(), log2_.begin(), log2_.end());
    return h;
}

void PairAccumulator::takeFiguresOf(const PairAccumulator& other) {
    const Backend a = r_.a, b = r_.b;
    std::string words = std::move(r_.tolerance);
    const bool blocks = blocks_;
    *this = other;
    r_.a = a, r_.b = b, r_.tolerance = std::move(words);
    blocks_ = blocks;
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
        for (uint64_t d = 0; d < exact_.size() && !found; ++d) {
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
