// The Vulkan loader, opened with dlopen so that a missing libvulkan is an error message, and
// the entry points this runtime uses, resolved through vkGetInstanceProcAddr.
#pragma once

#ifndef VK_NO_PROTOTYPES
#define VK_NO_PROTOTYPES
#endif
#include <vulkan/vulkan.h>

#include <string>

namespace facet::rt::vk {

#define FACET_VK_GLOBAL_FUNCTIONS(X)          \
    X(vkCreateInstance)                       \
    X(vkEnumerateInstanceExtensionProperties) \
    X(vkEnumerateInstanceLayerProperties)     \
    X(vkEnumerateInstanceVersion)

#define FACET_VK_INSTANCE_FUNCTIONS(X)          \
    X(vkDestroyInstance)                        \
    X(vkEnumeratePhysicalDevices)               \
    X(vkGetPhysicalDeviceProperties)            \
    X(vkGetPhysicalDeviceProperties2)           \
    X(vkGetPhysicalDeviceQueueFamilyProperties) \
    X(vkGetPhysicalDeviceMemoryProperties)      \
    X(vkCreateDevice)                           \
    X(vkGetDeviceProcAddr)

#define FACET_VK_DEBUG_FUNCTIONS(X)   \
    X(vkCreateDebugUtilsMessengerEXT) \
    X(vkDestroyDebugUtilsMessengerEXT)

#define FACET_VK_DEVICE_FUNCTIONS(X)  \
    X(vkDestroyDevice)                \
    X(vkGetDeviceQueue)               \
    X(vkDeviceWaitIdle)               \
    X(vkCreateBuffer)                 \
    X(vkDestroyBuffer)                \
    X(vkCreateBufferView)             \
    X(vkDestroyBufferView)            \
    X(vkGetBufferMemoryRequirements)  \
    X(vkAllocateMemory)               \
    X(vkFreeMemory)                   \
    X(vkBindBufferMemory)             \
    X(vkMapMemory)                    \
    X(vkUnmapMemory)                  \
    X(vkFlushMappedMemoryRanges)      \
    X(vkInvalidateMappedMemoryRanges) \
    X(vkCreateShaderModule)           \
    X(vkDestroyShaderModule)          \
    X(vkCreateDescriptorSetLayout)    \
    X(vkDestroyDescriptorSetLayout)   \
    X(vkCreatePipelineLayout)         \
    X(vkDestroyPipelineLayout)        \
    X(vkCreateComputePipelines)       \
    X(vkDestroyPipeline)              \
    X(vkCreateDescriptorPool)         \
    X(vkDestroyDescriptorPool)        \
    X(vkAllocateDescriptorSets)       \
    X(vkUpdateDescriptorSets)         \
    X(vkCreateCommandPool)            \
    X(vkDestroyCommandPool)           \
    X(vkAllocateCommandBuffers)       \
    X(vkResetCommandBuffer)           \
    X(vkBeginCommandBuffer)           \
    X(vkEndCommandBuffer)             \
    X(vkCmdBindPipeline)              \
    X(vkCmdBindDescriptorSets)        \
    X(vkCmdPushConstants)             \
    X(vkCmdDispatch)                  \
    X(vkCmdPipelineBarrier)           \
    X(vkCmdResetQueryPool)            \
    X(vkCmdWriteTimestamp)            \
    X(vkCreateQueryPool)              \
    X(vkDestroyQueryPool)             \
    X(vkGetQueryPoolResults)          \
    X(vkCreateFence)                  \
    X(vkDestroyFence)                 \
    X(vkResetFences)                  \
    X(vkWaitForFences)                \
    X(vkQueueSubmit)

#define FACET_VK_DECLARE(name) PFN_##name name = nullptr;

// Entry points. Global ones are filled by loadGlobal, the rest by the load* calls below.
struct Functions {
    PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr = nullptr;
    FACET_VK_GLOBAL_FUNCTIONS(FACET_VK_DECLARE)
    FACET_VK_INSTANCE_FUNCTIONS(FACET_VK_DECLARE)
    FACET_VK_DEBUG_FUNCTIONS(FACET_VK_DECLARE)
    FACET_VK_DEVICE_FUNCTIONS(FACET_VK_DECLARE)
};

#undef FACET_VK_DECLARE

// Opens the loader (`library`, "" = libvulkan.so.1; kept loaded for the life of the process)
// and resolves the global entry points. False with a message when there is no loader or it
// lacks Vulkan 1.1.
bool loadGlobal(const std::string& library, Functions* fn, std::string* error);
// Instance-level entry points; the debug-utils ones only when `debug` (may stay null).
bool loadInstance(Functions* fn, VkInstance instance, bool debug, std::string* error);
bool loadDevice(Functions* fn, VkDevice device, std::string* error);

// "VK_ERROR_INCOMPATIBLE_DRIVER" and so on.
std::string resultName(VkResult result);

}  // namespace facet::rt::vk
