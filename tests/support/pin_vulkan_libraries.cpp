// Keeps the Vulkan validation layer and the lavapipe driver loaded for the whole test process.
// Both leak a little per instance (Debian's validation layer 1.3.239: a few KiB; lavapipe:
// 48 bytes), and the loader unloads them at vkDestroyInstance, which leaves LeakSanitizer with
// unnamed frames. Pinned, their leaks are named and tests/runtime/lsan.supp suppresses them,
// and only them: leaks in facet's own code are still reported.
#include <dlfcn.h>

#include <initializer_list>

namespace {
struct Pin {
    Pin() {
        for (const char* lib : {"libVkLayer_khronos_validation.so", "libvulkan_lvp.so"})
            dlopen(lib, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    }
} pin;
}  // namespace
