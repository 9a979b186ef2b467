// How much memory a check of N generated samples needs, and how much there is.
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "facet/runtime/samples.h"

namespace facet::rt {

size_t estimateCheckMemory(size_t count, uint32_t stride, size_t models) {
    // Per sample and model (check.cpp, judge/compare.cpp): the float and double results (3 x 4,
    // 3 x 8), three tolerance arrays (3 x 3 x 8), three instability flags (3 x 3), the float
    // results widened (3 x 8), the comparison's ulps, their sorted copy and index (3 x 3 x 8)
    // and worst list (at most 3 x 48), Vulkan's results (3 x 4, widened 3 x 8) and its input
    // and output buffers (4 x stride + 3 x 4).
    const size_t per_check = 12 + 24 + 72 + 9 + 24 + 72 + 144 + 12 + 24 + 12 + 4 * size_t(stride);
    // Each model's sample set (stride floats and a region byte per sample) is kept for the
    // report until the end.
    const size_t kept = 4 * size_t(stride) + 1;
    if (models > (SIZE_MAX - per_check) / kept) return SIZE_MAX;
    const size_t per_sample = per_check + models * kept;
    if (count > SIZE_MAX / per_sample) return SIZE_MAX;
    return count * per_sample;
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
