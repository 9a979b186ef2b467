// VulkanContext: device selection, logical device, accessors, teardown.
#include <algorithm>
#include <cctype>

#include "context_impl.h"
#include "errors.h"
#include "instance.h"

namespace facet::rt {
namespace {

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

std::string deviceList(const std::vector<DeviceInfo>& infos) {
    std::string text;
    for (const DeviceInfo& info : infos) {
        text += "\n  " + std::to_string(info.index) + ": " + info.name + " (" + info.type +
                ", Vulkan " + info.api_version + ")";
    }
    return text;
}

// Index into infos for options.device; -1 with a message listing the devices otherwise.
int selectDevice(const std::string& wanted, const std::vector<DeviceInfo>& infos,
                 std::string* error) {
    const bool is_index = !wanted.empty() && wanted.size() < 6 &&
                          std::all_of(wanted.begin(), wanted.end(),
                                      [](unsigned char c) { return std::isdigit(c) != 0; });
    if (is_index) {
        const size_t index = std::stoul(wanted);
        if (index < infos.size()) return static_cast<int>(index);
        setError(error, "no Vulkan device with index " + wanted + "; devices:" + deviceList(infos));
        return -1;
    }
    const std::string needle = wanted.empty() ? "llvmpipe" : lower(wanted);
    for (const DeviceInfo& info : infos) {
        if (lower(info.name).find(needle) != std::string::npos) return static_cast<int>(info.index);
    }
    setError(error, (wanted.empty() ? std::string("lavapipe (llvmpipe) not found")
                                    : "no Vulkan device matches \"" + wanted + "\"") +
                        "; devices:" + deviceList(infos));
    return -1;
}

bool findComputeQueue(VulkanContext::Impl* context, std::string* error) {
    uint32_t count = 0;
    context->fn.vkGetPhysicalDeviceQueueFamilyProperties(context->physical, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    context->fn.vkGetPhysicalDeviceQueueFamilyProperties(context->physical, &count,
                                                         families.data());
    for (uint32_t i = 0; i < count; ++i) {
        if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) {
            context->queue_family = i;
            context->limits.timestamp_valid_bits = families[i].timestampValidBits;
            return true;
        }
    }
    setError(error, "Vulkan device " + context->info.name + " has no compute queue");
    return false;
}

void readLimits(VulkanContext::Impl* context) {
    VkPhysicalDeviceMaintenance3Properties maintenance3{};
    maintenance3.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES;
    VkPhysicalDeviceProperties2 properties{};
    properties.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
    properties.pNext = &maintenance3;
    context->fn.vkGetPhysicalDeviceProperties2(context->physical, &properties);
    const VkPhysicalDeviceLimits& limits = properties.properties.limits;
    DeviceLimits& out = context->limits;
    out.max_storage_buffer_range = limits.maxStorageBufferRange;
    out.min_storage_buffer_offset_alignment = limits.minStorageBufferOffsetAlignment;
    out.max_memory_allocation_size = maintenance3.maxMemoryAllocationSize;
    out.max_compute_work_group_count_x = limits.maxComputeWorkGroupCount[0];
    out.max_compute_work_group_size_x = limits.maxComputeWorkGroupSize[0];
    out.max_texel_buffer_elements = limits.maxTexelBufferElements;
    out.timestamp_period_ns = limits.timestampPeriod;
    out.timestamps = out.timestamp_valid_bits > 0 && limits.timestampPeriod > 0;
    context->fn.vkGetPhysicalDeviceMemoryProperties(context->physical, &context->memory);
}

bool createDevice(VulkanContext::Impl* context, std::string* error) {
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{};
    queue.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    queue.queueFamilyIndex = context->queue_family;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;
    VkDeviceCreateInfo create{};
    create.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    create.queueCreateInfoCount = 1;
    create.pQueueCreateInfos = &queue;
    const VkResult result =
        context->fn.vkCreateDevice(context->physical, &create, nullptr, &context->device);
    if (result != VK_SUCCESS) {
        context->device = VK_NULL_HANDLE;
        setError(error, vkFailure("vkCreateDevice", result));
        return false;
    }
    if (!vk::loadDevice(&context->fn, context->device, error)) return false;
    context->fn.vkGetDeviceQueue(context->device, context->queue_family, 0, &context->queue);
    return true;
}

}  // namespace

std::unique_ptr<VulkanContext> VulkanContext::create(const VulkanOptions& options,
                                                     std::string* error) {
    auto context = std::make_shared<Impl>();
    context->options = options;
    if (!createInstance(context.get(), error)) return nullptr;
    std::vector<VkPhysicalDevice> handles;
    std::vector<DeviceInfo> infos;
    if (!enumerateDevices(*context, &handles, &infos, error)) return nullptr;
    const int chosen = selectDevice(options.device, infos, error);
    if (chosen < 0) return nullptr;
    context->physical = handles[chosen];
    context->info = infos[chosen];
    VkPhysicalDeviceProperties properties{};
    context->fn.vkGetPhysicalDeviceProperties(context->physical, &properties);
    if (properties.apiVersion < VK_API_VERSION_1_1) {
        setError(error, "Vulkan device " + context->info.name + " supports only Vulkan " +
                            context->info.api_version + "; facet needs 1.1 (SPIR-V 1.3)");
        return nullptr;
    }
    if (!findComputeQueue(context.get(), error)) return nullptr;
    readLimits(context.get());
    if (!createDevice(context.get(), error)) return nullptr;
    if (!createSharedObjects(context.get(), error)) return nullptr;
    return std::unique_ptr<VulkanContext>(new VulkanContext(std::move(context)));
}

VulkanContext::VulkanContext(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
VulkanContext::~VulkanContext() = default;

const DeviceInfo& VulkanContext::device() const {
    return impl_->info;
}
const DeviceLimits& VulkanContext::limits() const {
    return impl_->limits;
}

std::vector<std::string> VulkanContext::validationMessages() const {
    std::lock_guard<std::mutex> lock(impl_->messages_mutex);
    return impl_->messages;
}

size_t VulkanContext::validationMessageCount() const {
    std::lock_guard<std::mutex> lock(impl_->messages_mutex);
    return impl_->messages.size();
}

void VulkanContext::clearValidationMessages() {
    std::lock_guard<std::mutex> lock(impl_->messages_mutex);
    impl_->messages.clear();
}

VulkanContext::Impl::~Impl() {
    if (device && fn.vkDeviceWaitIdle && fn.vkDestroyDevice) {
        fn.vkDeviceWaitIdle(device);
        buffers.reset();  // before the device goes
        if (query_pool) fn.vkDestroyQueryPool(device, query_pool, nullptr);
        if (fence) fn.vkDestroyFence(device, fence, nullptr);
        if (command_pool) fn.vkDestroyCommandPool(device, command_pool, nullptr);
        if (descriptor_pool) fn.vkDestroyDescriptorPool(device, descriptor_pool, nullptr);
        for (size_t k = 0; k < kInputBindings; ++k) {
            if (pipeline_layout[k]) fn.vkDestroyPipelineLayout(device, pipeline_layout[k], nullptr);
            if (set_layout[k]) fn.vkDestroyDescriptorSetLayout(device, set_layout[k], nullptr);
        }
        fn.vkDestroyDevice(device, nullptr);
    }
    if (messenger) fn.vkDestroyDebugUtilsMessengerEXT(instance, messenger, nullptr);
    if (instance && fn.vkDestroyInstance) fn.vkDestroyInstance(instance, nullptr);
}

}  // namespace facet::rt
