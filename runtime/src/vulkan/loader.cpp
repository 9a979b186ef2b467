// Opening the Vulkan loader and resolving entry points.
#include "loader.h"

#include <dlfcn.h>

#include "errors.h"

namespace facet::rt::vk {
namespace {

constexpr const char* kDefaultLoader = "libvulkan.so.1";

}  // namespace

bool loadGlobal(const std::string& library_name, Functions* fn, std::string* error) {
    const std::string path = library_name.empty() ? kDefaultLoader : library_name;
    // RTLD_NODELETE: never unmapped, so drivers' allocations stay attributable (LeakSanitizer)
    // and a second context finds the loader already in place.
    void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (!library) {
        const char* why = dlerror();
        setError(error, std::string("Vulkan loader not found: cannot open ") + path +
                            (why ? std::string(" (") + why + ")" : std::string()) +
                            "; install the Vulkan loader (Debian: libvulkan1)");
        return false;
    }
    fn->vkGetInstanceProcAddr =
        reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(library, "vkGetInstanceProcAddr"));
    dlclose(library);  // drops our reference only; RTLD_NODELETE keeps it mapped
    if (!fn->vkGetInstanceProcAddr) {
        setError(error, path + " has no vkGetInstanceProcAddr");
        return false;
    }
#define FACET_VK_LOAD(name) \
    fn->name = reinterpret_cast<PFN_##name>(fn->vkGetInstanceProcAddr(VK_NULL_HANDLE, #name));
    FACET_VK_GLOBAL_FUNCTIONS(FACET_VK_LOAD)
#undef FACET_VK_LOAD
    if (!fn->vkCreateInstance || !fn->vkEnumerateInstanceLayerProperties ||
        !fn->vkEnumerateInstanceExtensionProperties) {
        setError(error, path + " lacks the Vulkan 1.0 global functions");
        return false;
    }
    if (!fn->vkEnumerateInstanceVersion) {
        setError(error, "the Vulkan loader supports only Vulkan 1.0; facet needs 1.1");
        return false;
    }
    return true;
}

bool loadInstance(Functions* fn, VkInstance instance, bool debug, std::string* error) {
    const char* missing = nullptr;
#define FACET_VK_LOAD(name)                                                              \
    fn->name = reinterpret_cast<PFN_##name>(fn->vkGetInstanceProcAddr(instance, #name)); \
    if (!fn->name && !missing) missing = #name;
    FACET_VK_INSTANCE_FUNCTIONS(FACET_VK_LOAD)
    if (debug) {
        FACET_VK_DEBUG_FUNCTIONS(FACET_VK_LOAD)
    }
#undef FACET_VK_LOAD
    if (missing) {
        setError(error, std::string("Vulkan instance lacks ") + missing);
        return false;
    }
    return true;
}

bool loadDevice(Functions* fn, VkDevice device, std::string* error) {
    const char* missing = nullptr;
#define FACET_VK_LOAD(name)                                                          \
    fn->name = reinterpret_cast<PFN_##name>(fn->vkGetDeviceProcAddr(device, #name)); \
    if (!fn->name && !missing) missing = #name;
    FACET_VK_DEVICE_FUNCTIONS(FACET_VK_LOAD)
#undef FACET_VK_LOAD
    if (missing) {
        setError(error, std::string("Vulkan device lacks ") + missing);
        return false;
    }
    return true;
}

std::string resultName(VkResult result) {
    switch (result) {
#define FACET_VK_CASE(name) \
    case name:              \
        return #name;
        FACET_VK_CASE(VK_SUCCESS)
        FACET_VK_CASE(VK_NOT_READY)
        FACET_VK_CASE(VK_TIMEOUT)
        FACET_VK_CASE(VK_INCOMPLETE)
        FACET_VK_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        FACET_VK_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        FACET_VK_CASE(VK_ERROR_INITIALIZATION_FAILED)
        FACET_VK_CASE(VK_ERROR_DEVICE_LOST)
        FACET_VK_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        FACET_VK_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        FACET_VK_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        FACET_VK_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        FACET_VK_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        FACET_VK_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        FACET_VK_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        FACET_VK_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        FACET_VK_CASE(VK_ERROR_INVALID_SHADER_NV)
#undef FACET_VK_CASE
        default:
            return "VkResult " + std::to_string(static_cast<int>(result));
    }
}

}  // namespace facet::rt::vk
