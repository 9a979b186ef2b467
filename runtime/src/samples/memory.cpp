// How much memory a check of N generated samples needs, and how much there is.
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "facet/runtime/samples.h"

namespace facet::rt {

size_t estimateCheckMemory(size_t count, uint32_t stride, size_t chunk) {
    // facet check streams (check.cpp): one chunk of samples is in memory at a time, whatever
    // the count, and the records of up to kKeptStreamSamples (every chunk's, kept for the next
    // model). Per kept record: 4 x stride and a region byte. Per sample of a chunk: each
    // backend's results (3 x 8, three backends), each pair's tolerances and instability flags
    // (3 x 8 + 3, three pairs), Vulkan's input and output buffers (4 x stride + 3 x 4), the
    // error bounds (values 3 x 8, and per float backend's table 3 x 8 bounds and a flag).
    // Fixed: each pair's ulp histogram (2^16 exact counts and 64 buckets of 8 bytes) and its
    // worst samples.
    if (chunk == 0) chunk = 1;
    const size_t n = count < chunk ? count : chunk;
    const size_t kept = count <= kKeptStreamSamples ? count : n;
    const size_t per_record = 4 * size_t(stride) + 1;
    const size_t per_sample = 3 * 24 + 3 * 27 + 4 * size_t(stride) + 12 + 24 + 2 * 25;
    const size_t fixed = 3 * ((size_t(1) << 16) + 64) * 8 + 3 * 10 * (64 + 4 * size_t(stride));
    if (n > (SIZE_MAX / 2 - fixed) / per_sample || kept > SIZE_MAX / 2 / per_record)
        return SIZE_MAX;
    return n * per_sample + kept * per_record + fixed;
}

size_t availableMemory() {
    size_t avail = 0;
    if (FILE* f = std::fopen("/proc/meminfo", "r")) {
        char line[256];
        unsigned long long kb = 0;
        while (std::fgets(line, sizeof line, f))
            if (std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1) {
                avail = static_cast<size_t>(kb) * 1024;
                break;
            }
        std::fclose(f);
    }
    if (avail == 0) {
        const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
        if (pages > 0 && page > 0) avail = size_t(pages) * size_t(page);
    }
    struct rlimit rl {};
    if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY && rl.rlim_cur < avail)
        avail = static_cast<size_t>(rl.rlim_cur);
    return avail == 0 ? SIZE_MAX : avail;
}

}  // namespace facet::rt
