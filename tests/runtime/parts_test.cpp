// The work splitters of parts.h: every item once, whatever the thread count, and an item's
// exception reaching the caller.
#include "facet/runtime/parts.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace {

TEST(Parts, ForEachIndexVisitsEveryItemOnce) {
    for (size_t n : {0u, 1u, 7u, 1000u})
        for (unsigned threads : {1u, 2u, 8u}) {
            std::vector<std::atomic<int>> seen(n);
            facet::rt::forEachIndex(
                n, [&](size_t i) { ++seen[i]; }, threads);
            for (size_t i = 0; i < n; ++i)
                EXPECT_EQ(seen[i].load(), 1)
                    << "n " << n << " threads " << threads << " item " << i;
        }
}

TEST(Parts, ForEachIndexRethrowsAnItemsExceptionAfterEveryThreadStopped) {
    std::atomic<int> running{0}, most{0};
    auto item = [&](size_t i) {
        const int now = ++running;
        most = std::max(most.load(), now);
        --running;
        if (i == 3) throw std::runtime_error("item 3");
    };
    try {
        facet::rt::forEachIndex(100, item, 2);
        ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "item 3");
    }
    EXPECT_EQ(running.load(), 0);  // every thread joined before the rethrow
    EXPECT_LE(most.load(), 2);
}

TEST(Parts, ForEachPartCoversTheRangeInContiguousParts) {
    for (size_t n : {0u, 5u, 1001u})
        for (size_t parts : {1u, 2u, 3u}) {
            std::vector<int> seen(n, 0);
            std::vector<std::pair<size_t, size_t>> ranges(parts);
            facet::rt::forEachPart(n, parts, [&](size_t p, size_t lo, size_t hi) {
                ranges[p] = {lo, hi};
                for (size_t i = lo; i < hi; ++i) ++seen[i];
            });
            for (size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << n << " " << parts;
            for (size_t p = 0; p + 1 < parts; ++p) EXPECT_EQ(ranges[p].second, ranges[p + 1].first);
            EXPECT_EQ(ranges.front().first, 0u);
            EXPECT_EQ(ranges.back().second, n);
        }
}

}  // namespace
