// Kernels: the objects every kernel shares (layouts, pools) and the compute pipelines.
#include "context_impl.h"
#include "errors.h"

namespace facet::rt {
namespace {

// count, in_stride, out_stride for a run; a sweep's eight words (templates/glsl/sweep.glsl).
constexpr uint32_t kPushConstantBytes = 8 * sizeof(uint32_t);

bool createLayouts(VulkanContext::Impl* c, std::string* error) {
    VkDescriptorSetLayoutBinding bindings[2]{};
    for (uint32_t i = 0; i < 2; ++i) {
        bindings[i].binding = i;
        bindings[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        bindings[i].descriptorCount = 1;
        bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo set{};
    set.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    set.bindingCount = 2;
    set.pBindings = bindings;
    if (!check(c->fn.vkCreateDescriptorSetLayout(c->device, &set, nullptr, &c->set_layout),
               "vkCreateDescriptorSetLayout", error))
        return false;

    VkPushConstantRange push{};
    push.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    push.size = kPushConstantBytes;
    VkPipelineLayoutCreateInfo layout{};
    layout.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    layout.setLayoutCount = 1;
    layout.pSetLayouts = &c->set_layout;
    layout.pushConstantRangeCount = 1;
    layout.pPushConstantRanges = &push;
    return check(c->fn.vkCreatePipelineLayout(c->device, &layout, nullptr, &c->pipeline_layout),
                 "vkCreatePipelineLayout", error);
}

bool createDescriptorSet(VulkanContext::Impl* c, std::string* error) {
    VkDescriptorPoolSize size{};
    size.type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    size.descriptorCount = 2;
    VkDescriptorPoolCreateInfo pool{};
    pool.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    pool.maxSets = 1;
    pool.poolSizeCount = 1;
    pool.pPoolSizes = &size;
    if (!check(c->fn.vkCreateDescriptorPool(c->device, &pool, nullptr, &c->descriptor_pool),
               "vkCreateDescriptorPool", error))
        return false;
    VkDescriptorSetAllocateInfo allocate{};
    allocate.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    allocate.descriptorPool = c->descriptor_pool;
    allocate.descriptorSetCount = 1;
    allocate.pSetLayouts = &c->set_layout;
    return check(c->fn.vkAllocateDescriptorSets(c->device, &allocate, &c->descriptor_set),
                 "vkAllocateDescriptorSets", error);
}

bool createCommandObjects(VulkanContext::Impl* c, std::string* error) {
    VkCommandPoolCreateInfo pool{};
    pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = c->queue_family;
    if (!check(c->fn.vkCreateCommandPool(c->device, &pool, nullptr, &c->command_pool),
               "vkCreateCommandPool", error))
        return false;
    VkCommandBufferAllocateInfo allocate{};
    allocate.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    allocate.commandPool = c->command_pool;
    allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocate.commandBufferCount = 1;
    if (!check(c->fn.vkAllocateCommandBuffers(c->device, &allocate, &c->command_buffer),
               "vkAllocateCommandBuffers", error))
        return false;
    VkFenceCreateInfo fence{};
    fence.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    if (!check(c->fn.vkCreateFence(c->device, &fence, nullptr, &c->fence), "vkCreateFence", error))
        return false;
    if (!c->limits.timestamps) return true;
    VkQueryPoolCreateInfo query{};
    query.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
    query.queryType = VK_QUERY_TYPE_TIMESTAMP;
    query.queryCount = 2;
    return check(c->fn.vkCreateQueryPool(c->device, &query, nullptr, &c->query_pool),
                 "vkCreateQueryPool", error);
}

}  // namespace

bool createSharedObjects(VulkanContext::Impl* context, std::string* error) {
    return createLayouts(context, error) && createDescriptorSet(context, error) &&
           createCommandObjects(context, error);
}

std::unique_ptr<Kernel> VulkanContext::createKernel(const std::vector<uint32_t>& spirv,
                                                    std::string* error, KernelRecord record) {
    auto kernel = std::make_unique<Kernel::Impl>();
    kernel->context = impl_;
    kernel->record = record;
    const vk::Functions& fn = impl_->fn;
    if (spirv.empty()) {
        setError(error, "createKernel: empty SPIR-V module");
        return nullptr;
    }
    VkShaderModuleCreateInfo module{};
    module.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    module.codeSize = spirv.size() * sizeof(uint32_t);
    module.pCode = spirv.data();
    if (!check(fn.vkCreateShaderModule(impl_->device, &module, nullptr, &kernel->module),
               "vkCreateShaderModule", error)) {
        kernel->module = VK_NULL_HANDLE;
        return nullptr;
    }
    VkComputePipelineCreateInfo pipeline{};
    pipeline.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    pipeline.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    pipeline.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    pipeline.stage.module = kernel->module;
    pipeline.stage.pName = "main";
    pipeline.layout = impl_->pipeline_layout;
    if (!check(fn.vkCreateComputePipelines(impl_->device, VK_NULL_HANDLE, 1, &pipeline, nullptr,
                                           &kernel->pipeline),
               "vkCreateComputePipelines", error)) {
        kernel->pipeline = VK_NULL_HANDLE;
        return nullptr;
    }
    return std::make_unique<Kernel>(std::move(kernel));
}

Kernel::Kernel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Kernel::~Kernel() = default;

Kernel::Impl::~Impl() {
    const vk::Functions& fn = context->fn;
    if (pipeline) fn.vkDestroyPipeline(context->device, pipeline, nullptr);
    if (module) fn.vkDestroyShaderModule(context->device, module, nullptr);
}

}  // namespace facet::rt
