// FNV-1a, 64 bits (Fowler, Noll and Vo): the content digest of the CPU runner's cache keys and
// manifests, and of the files a lab read (lab.json). Not cryptographic: it tells apart texts
// that differ, it does not resist a forger.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace facet {

inline constexpr uint64_t kFnv1aOffset = 1469598103934665603ull;
inline constexpr uint64_t kFnv1aPrime = 1099511628211ull;

/// `h` (the offset basis to start) with every byte of `bytes` mixed in.
inline uint64_t fnv1a(const std::string& bytes, uint64_t h = kFnv1aOffset) {
    for (unsigned char c : bytes) h = (h ^ c) * kFnv1aPrime;
    return h;
}

/// `v` as 16 lower-case hex digits.
inline std::string hex64(uint64_t v) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
    return buf;
}

}  // namespace facet
