// Kernels: the objects every kernel shares (layouts, pools) and the compute pipelines.
#include <algorithm>

#include "context_impl.h"
#include "errors.h"

namespace facet::rt {
namespace {

// count, in_stride, out_stride for a run; a sweep's eight words (templates/glsl/sweep.glsl).
constexpr uint32_t kPushConstantBytes = 8 * sizeof(uint32_t);

// One set layout and pipeline layout per InputBinding: binding 0 the input (a storage buffer
// or a uniform texel buffer), binding 1 the output (a storage buffer).
bool createLayouts(VulkanContext::Impl* c, std::string* error) {
    VkPushConstantRange push{};
    push.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    push.size = kPushConstantBytes;
    for (size_t k = 0; k < kInputBindings; ++k) {
        VkDescriptorSetLayoutBinding bindings[2]{};
        for (uint32_t i = 0; i < 2; ++i) {
            bindings[i].binding = i;
            bindings[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            bindings[i].descriptorCount = 1;
            bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
        }
        if (static_cast<InputBinding>(k) == InputBinding::TexelBuffer)
            bindings[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        VkDescriptorSetLayoutCreateInfo set{};
        set.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
        set.bindingCount = 2;
        set.pBindings = bindings;
        if (!check(c->fn.vkCreateDescriptorSetLayout(c->device, &set, nullptr, &c->set_layout[k]),
                   "vkCreateDescriptorSetLayout", error))
            return false;
        VkPipelineLayoutCreateInfo layout{};
        layout.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
        layout.setLayoutCount = 1;
        layout.pSetLayouts = &c->set_layout[k];
        layout.pushConstantRangeCount = 1;
        layout.pPushConstantRanges = &push;
        if (!check(
                c->fn.vkCreatePipelineLayout(c->device, &layout, nullptr, &c->pipeline_layout[k]),
                "vkCreatePipelineLayout", error))
            return false;
    }
    return true;
}

bool createDescriptorSets(VulkanContext::Impl* c, std::string* error) {
    const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 3},
                                           {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1}};
    VkDescriptorPoolCreateInfo pool{};
    pool.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    pool.maxSets = kInputBindings;
    pool.poolSizeCount = 2;
    pool.pPoolSizes = sizes;
    if (!check(c->fn.vkCreateDescriptorPool(c->device, &pool, nullptr, &c->descriptor_pool),
               "vkCreateDescriptorPool", error))
        return false;
    VkDescriptorSetAllocateInfo allocate{};
    allocate.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    allocate.descriptorPool = c->descriptor_pool;
    allocate.descriptorSetCount = kInputBindings;
    allocate.pSetLayouts = c->set_layout;
    return check(c->fn.vkAllocateDescriptorSets(c->device, &allocate, c->descriptor_set),
                 "vkAllocateDescriptorSets", error);
}

// SPIR-V's words for what inputBindingOf reads (the SPIR-V specification, section 3).
constexpr uint32_t kSpvMagic = 0x07230203;
constexpr uint32_t kOpTypeImage = 25, kOpTypeSampledImage = 27, kOpTypePointer = 32,
                   kOpVariable = 59, kOpDecorate = 71;
constexpr uint32_t kDecorationBinding = 33, kDecorationDescriptorSet = 34, kDimBuffer = 5;

// How the module declares set 0, binding 0: a uniform texel buffer (an OpVariable of a sampled
// image, or an image with Sampled 1, of Dim Buffer), or else a storage buffer. False with *error
// for anything else the runner cannot bind there (a storage image, a sampled image that is not a
// buffer).
bool inputBindingOf(const std::vector<uint32_t>& spirv, InputBinding* out, std::string* error) {
    *out = InputBinding::StorageBuffer;
    if (spirv.size() < 5 || spirv[0] != kSpvMagic) return true;  // the driver says what is wrong
    std::vector<uint32_t> binding0, set_of;  // ids decorated Binding 0; ids in a set other than 0
    struct Type {
        uint32_t op = 0, a = 0, b = 0;
    };
    std::vector<std::pair<uint32_t, Type>> types;          // pointers, images, sampled images
    std::vector<std::pair<uint32_t, uint32_t>> variables;  // (id, pointer type)
    for (size_t at = 5; at < spirv.size();) {
        const uint32_t words = spirv[at] >> 16, op = spirv[at] & 0xffff;
        if (words == 0 || at + words > spirv.size()) break;
        const uint32_t* w = &spirv[at];
        if (op == kOpDecorate && words >= 4 && w[2] == kDecorationBinding && w[3] == 0)
            binding0.push_back(w[1]);
        if (op == kOpDecorate && words >= 4 && w[2] == kDecorationDescriptorSet && w[3] != 0)
            set_of.push_back(w[1]);  // in a set other than 0
        if (op == kOpTypePointer && words >= 4) types.push_back({w[1], {op, w[3], 0}});
        if (op == kOpTypeSampledImage && words >= 3) types.push_back({w[1], {op, w[2], 0}});
        if (op == kOpTypeImage && words >= 9) types.push_back({w[1], {op, w[3], w[7]}});
        if (op == kOpVariable && words >= 4) variables.push_back({w[2], w[1]});
        at += words;
    }
    auto type = [&](uint32_t id) {
        for (const auto& t : types)
            if (t.first == id) return t.second;
        return Type{};
    };
    for (const auto& [id, pointer] : variables) {
        const bool bound = std::find(binding0.begin(), binding0.end(), id) != binding0.end() &&
                           std::find(set_of.begin(), set_of.end(), id) == set_of.end();
        if (!bound) continue;
        const Type pointee = type(type(pointer).a);
        // `uniform samplerBuffer` (a sampled image) or `textureBuffer` (an image, Sampled 1).
        const Type image = pointee.op == kOpTypeSampledImage ? type(pointee.a) : pointee;
        const bool texels = image.op == kOpTypeImage && image.a == kDimBuffer &&
                            (pointee.op == kOpTypeSampledImage || image.b == 1);
        if (texels) {
            *out = InputBinding::TexelBuffer;
        } else if (pointee.op == kOpTypeSampledImage || pointee.op == kOpTypeImage) {
            setError(error,
                     "createKernel: binding 0 must be a storage buffer or a uniform "
                     "samplerBuffer");
            return false;
        }
    }
    return true;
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
    return createLayouts(context, error) && createDescriptorSets(context, error) &&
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
    if (!inputBindingOf(spirv, &kernel->input, error)) return nullptr;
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
    pipeline.layout = impl_->pipeline_layout[static_cast<size_t>(kernel->input)];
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
