// What a VulkanContext and a Kernel hold. Internal to facet_vulkan.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "facet/runtime/vulkan.h"
#include "loader.h"

namespace facet::rt {

struct RunBuffers;  // run.cpp: the runs' mapped buffers, reused

// How a kernel's binding 0 is declared (createKernel reads it from the module): a storage
// buffer, or a uniform texel buffer (`uniform samplerBuffer`), read through the runner's
// R32G32B32A32_SFLOAT view of the input buffer. lavapipe reads the texels about twice as fast:
// it loads a storage buffer lane by lane, a branch per lane, and a texel buffer by a gather
// (facet's own kernels read texels; bench/vulkan_bench.cpp measures both). Binding 1, the
// output, is a storage buffer either way.
enum class InputBinding { StorageBuffer, TexelBuffer };
inline constexpr size_t kInputBindings = 2;

struct VulkanContext::Impl {
    Impl() = default;
    ~Impl();  // destroys whatever was created, in reverse order; safe on a partial context
    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;

    void addMessage(std::string text);

    vk::Functions fn;
    VulkanOptions options;
    DeviceInfo info;
    DeviceLimits limits;
    VkPhysicalDeviceMemoryProperties memory{};

    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;

    // Shared by every kernel and every run (a context runs one thing at a time).
    VkDescriptorSetLayout set_layout[kInputBindings] = {};  // by InputBinding
    VkPipelineLayout pipeline_layout[kInputBindings] = {};
    VkDescriptorPool descriptor_pool = VK_NULL_HANDLE;
    VkDescriptorSet descriptor_set[kInputBindings] =
        {};  // by InputBinding, written with the buffers
    VkCommandPool command_pool = VK_NULL_HANDLE;
    VkCommandBuffer command_buffer = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkQueryPool query_pool = VK_NULL_HANDLE;  // two timestamps; null without timestamps
    std::shared_ptr<RunBuffers> buffers;      // created by the first run, grown when needed

    mutable std::mutex messages_mutex;
    std::vector<std::string> messages;  // validation messages, kept until cleared
};

struct Kernel::Impl {
    ~Impl();
    std::shared_ptr<VulkanContext::Impl> context;
    VkShaderModule module = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    KernelRecord record;  // the host floats its device record leaves out
    InputBinding input = InputBinding::StorageBuffer;
};

// Creates the objects shared by kernels and runs (layouts, pools, fence, query pool).
bool createSharedObjects(VulkanContext::Impl* context, std::string* error);

// "what: VK_ERROR_..." for a failed call.
std::string vkFailure(const char* what, VkResult result);

// True on VK_SUCCESS; otherwise sets *error (if not null) to vkFailure(what, result).
inline bool check(VkResult result, const char* what, std::string* error) {
    if (result == VK_SUCCESS) return true;
    if (error) *error = vkFailure(what, result);
    return false;
}

}  // namespace facet::rt
