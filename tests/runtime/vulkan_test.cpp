// The Vulkan compute runner on lavapipe, with the validation layer on.
#include "facet/runtime/vulkan.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <random>

#include "facet/runtime/spirv.h"
#include "test_shaders.h"

namespace facet::rt {
namespace {

// The validation layer (1.3.239) leaks a few KiB per instance. The loader unloads it at
// vkDestroyInstance, which leaves LeakSanitizer with unnamed frames; pinned here, its leaks
// are named and lsan.supp suppresses them (and only them).
VulkanOptions withValidation() {
    static void* const pinned =
        dlopen("libVkLayer_khronos_validation.so", RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    (void)pinned;
    VulkanOptions options;
    options.validation = true;
    return options;
}

constexpr size_t kInStride = 3;
constexpr size_t kOutStride = 2;

std::vector<uint32_t> sqrtKernelSpirv(const std::string& source = test::kSqrtKernel) {
    SpirvModule module;
    std::string error;
    EXPECT_TRUE(compileGlsl(source, "kernel.comp", true, &module, &error)) << error;
    return module.words;
}

std::vector<float> randomInputs(size_t count) {
    std::mt19937 random(1234);
    std::uniform_real_distribution<float> positive(0.01f, 4.0f);
    std::vector<float> in(count * kInStride);
    for (float& value : in) value = positive(random);
    return in;
}

uint32_t bits(float value) {
    uint32_t word;
    std::memcpy(&word, &value, sizeof word);
    return word;
}

// Runs kernel `source` (kSqrtKernel or one of its texel forms) over `count` samples and checks
// every output bit for bit. The kernel also writes its invocation index, which is relative to
// the chunk of `chunk` samples.
void runAndCompare(const VulkanOptions& options, size_t count, size_t chunk, size_t min_chunks,
                   const std::string& source = test::kSqrtKernel) {
    std::string error;
    auto context = VulkanContext::create(options, &error);
    ASSERT_TRUE(context) << error;
    auto kernel = context->createKernel(sqrtKernelSpirv(source), &error);
    ASSERT_TRUE(kernel) << error;
    const std::vector<float> in = randomInputs(count);
    std::vector<float> out(count * kOutStride, -1.0f);
    RunStats stats;
    ASSERT_TRUE(
        context->run(*kernel, in.data(), kInStride, out.data(), kOutStride, count, &stats, &error))
        << error;
    EXPECT_GE(stats.chunks, min_chunks);
    size_t mismatches = 0;
    for (size_t i = 0; i < count; ++i) {
        const float* s = &in[i * kInStride];
        const float expected = test::sqrtKernelCpu(s[0], s[1], s[2]);
        if (bits(out[i * kOutStride]) != bits(expected) ||
            out[i * kOutStride + 1] != static_cast<float>(i % chunk)) {
            if (++mismatches <= 5) {
                ADD_FAILURE() << "sample " << i << ": gpu " << out[i * kOutStride] << " cpu "
                              << expected << " index " << out[i * kOutStride + 1];
            }
        }
    }
    EXPECT_EQ(mismatches, 0u);
    std::printf(
        "%zu samples, %zu chunks: gpu %.3f ms, upload %.3f ms, dispatch %.3f ms, "
        "download %.3f ms\n",
        count, stats.chunks, stats.gpu_ns * 1e-6, stats.upload_ns * 1e-6, stats.dispatch_ns * 1e-6,
        stats.download_ns * 1e-6);
    const std::vector<std::string> messages = context->validationMessages();
    for (const std::string& message : messages) ADD_FAILURE() << message;
    EXPECT_EQ(context->validationMessageCount(), 0u);
}

TEST(Vulkan, PicksLavapipeByDefault) {
    std::string error;
    auto context = VulkanContext::create({}, &error);
    ASSERT_TRUE(context) << error;
    EXPECT_NE(context->device().name.find("llvmpipe"), std::string::npos);
    EXPECT_EQ(context->device().type, "cpu");
    EXPECT_GE(context->limits().max_storage_buffer_range, 1u << 20);
    EXPECT_GE(context->limits().max_compute_work_group_count_x, 65535u);
    std::printf("device %s, driver %s, Vulkan %s, maxStorageBufferRange %llu, timestamps %d\n",
                context->device().name.c_str(), context->device().driver.c_str(),
                context->device().api_version.c_str(),
                static_cast<unsigned long long>(context->limits().max_storage_buffer_range),
                context->limits().timestamps);
}

TEST(Vulkan, ListsDevicesAndSelectsByIndexAndName) {
    std::vector<DeviceInfo> devices;
    std::string error;
    ASSERT_TRUE(VulkanContext::listDevices(&devices, &error)) << error;
    ASSERT_FALSE(devices.empty());
    VulkanOptions options;
    options.device = std::to_string(devices.back().index);
    auto by_index = VulkanContext::create(options, &error);
    ASSERT_TRUE(by_index) << error;
    EXPECT_EQ(by_index->device().name, devices.back().name);
    options.device = "LLVMPIPE";  // case-insensitive substring
    EXPECT_TRUE(VulkanContext::create(options, &error)) << error;
}

TEST(Vulkan, NoMatchingDeviceListsTheDevices) {
    VulkanOptions options;
    options.device = "no such gpu";
    std::string error;
    EXPECT_FALSE(VulkanContext::create(options, &error));
    EXPECT_NE(error.find("no Vulkan device matches \"no such gpu\""), std::string::npos) << error;
    EXPECT_NE(error.find("llvmpipe"), std::string::npos) << error;
    options.device = "999";
    EXPECT_FALSE(VulkanContext::create(options, &error));
    EXPECT_NE(error.find("index 999"), std::string::npos) << error;
}

TEST(Vulkan, RunMatchesCpuBitForBitWithoutValidationMessages) {
    VulkanOptions options = withValidation();
    runAndCompare(options, 1000, 1000, 1);
}

TEST(Vulkan, SplitsIntoChunks) {
    VulkanOptions options = withValidation();
    // 4096 samples per chunk: on the device each 12-byte record is padded to one vec4 (16
    // bytes, RecordLayout::deviceFloats), and the chunk is 64 KiB of those.
    options.max_chunk_bytes = 64 * 1024;
    runAndCompare(options, 20000, 64 * 1024 / 16, 5);
}

// A uniform texel buffer at binding 0 (what facet's kernels read): createKernel reads the
// binding from the module and the run binds the records' vec4 view; the same bits.
TEST(Vulkan, TexelBufferInputMatchesCpuBitForBit) {
    VulkanOptions options = withValidation();
    runAndCompare(options, 1000, 1000, 1, test::kSqrtTexelKernel);
    runAndCompare(options, 1000, 1000, 1, test::kSqrtTextureBufferKernel);
    options.max_chunk_bytes = 64 * 1024;
    runAndCompare(options, 20000, 64 * 1024 / 16, 5, test::kSqrtTexelKernel);
}

// Kernels of both bindings, in turns, on one context and its one pair of buffers.
TEST(Vulkan, StorageAndTexelKernelsShareAContext) {
    std::string error;
    auto context = VulkanContext::create(withValidation(), &error);
    ASSERT_TRUE(context) << error;
    auto storage = context->createKernel(sqrtKernelSpirv(), &error);
    auto texels = context->createKernel(sqrtKernelSpirv(test::kSqrtTexelKernel), &error);
    ASSERT_TRUE(storage && texels) << error;
    for (size_t count : {300, 5000, 700}) {  // the buffers grow on the second
        const std::vector<float> in = randomInputs(count);
        std::vector<float> a(count * kOutStride, -1.0f), b(count * kOutStride, -2.0f);
        ASSERT_TRUE(context->run(*storage, in.data(), kInStride, a.data(), kOutStride, count,
                                 nullptr, &error))
            << error;
        ASSERT_TRUE(context->run(*texels, in.data(), kInStride, b.data(), kOutStride, count,
                                 nullptr, &error))
            << error;
        for (size_t i = 0; i < count; ++i) {
            const float* s = &in[i * kInStride];
            ASSERT_EQ(bits(a[i * kOutStride]), bits(test::sqrtKernelCpu(s[0], s[1], s[2])))
                << "storage, sample " << i << " of " << count;
            ASSERT_EQ(bits(b[i * kOutStride]), bits(a[i * kOutStride]))
                << "texels, sample " << i << " of " << count;
        }
    }
    for (const std::string& message : context->validationMessages()) ADD_FAILURE() << message;
}

// An image the runner cannot bind at binding 0 (a storage image) is refused with what it
// accepts, before any pipeline is made.
TEST(Vulkan, AnImageAtBindingZeroIsRefused) {
    const char* source = R"(#version 450
layout(local_size_x = 64) in;
layout(set = 0, binding = 0, rgba32f) readonly uniform imageBuffer inputs;
layout(std430, set = 0, binding = 1) writeonly buffer Out { vec4 data[]; } outputs;
void main() { outputs.data[gl_GlobalInvocationID.x] = imageLoad(inputs, 0); }
)";
    std::string error;
    auto context = VulkanContext::create({}, &error);
    ASSERT_TRUE(context) << error;
    EXPECT_FALSE(context->createKernel(sqrtKernelSpirv(source), &error));
    EXPECT_NE(error.find("binding 0 must be a storage buffer or a uniform samplerBuffer"),
              std::string::npos)
        << error;
}

TEST(Vulkan, LargeRunOnDeviceLimits) {
    // 3 M samples: 36 MB of inputs; on lavapipe a single chunk (128 MiB range, 65535 groups
    // of 64 = 4.2 M samples).
    runAndCompare({}, 3u << 20, 3u << 20, 1);
}

TEST(Vulkan, ValidationMessagesAreCaught) {
    // Binding 2 is not in the runner's pipeline layout: the layer must say so.
    const char* source = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 2) writeonly buffer Stray { float data[]; } stray;
void main() { stray.data[gl_GlobalInvocationID.x] = 1.0; }
)";
    SpirvModule module;
    std::string error;
    ASSERT_TRUE(compileGlsl(source, "stray.comp", true, &module, &error)) << error;
    VulkanOptions options = withValidation();
    auto context = VulkanContext::create(options, &error);
    ASSERT_TRUE(context) << error;
    context->createKernel(module.words, &error);  // may or may not fail; the layer reports
    ASSERT_GE(context->validationMessageCount(), 1u);
    EXPECT_NE(context->validationMessages()[0].find("[ERROR]"), std::string::npos)
        << context->validationMessages()[0];
    context->clearValidationMessages();
    EXPECT_EQ(context->validationMessageCount(), 0u);
}

TEST(Vulkan, RejectsBadArguments) {
    std::string error;
    auto context = VulkanContext::create({}, &error);
    ASSERT_TRUE(context) << error;
    auto kernel = context->createKernel(sqrtKernelSpirv(), &error);
    ASSERT_TRUE(kernel) << error;
    float in[3] = {1, 2, 3}, out[2] = {0, 0};
    EXPECT_FALSE(context->run(*kernel, in, 3, out, 0, 1, nullptr, &error));
    EXPECT_NE(error.find("out_stride"), std::string::npos) << error;
    EXPECT_TRUE(context->run(*kernel, in, 3, out, 2, 0, nullptr, &error)) << error;
    EXPECT_FALSE(context->createKernel({}, &error));
    auto other = VulkanContext::create({}, &error);
    ASSERT_TRUE(other) << error;
    EXPECT_FALSE(other->run(*kernel, in, 3, out, 2, 1, nullptr, &error));
    // The kernel keeps its device alive after its context is gone.
    context.reset();
    kernel.reset();
}

TEST(Vulkan, MissingLoaderIsAClearError) {
    VulkanOptions options;
    options.loader = "/nonexistent/libvulkan.so.1";
    std::string error;
    EXPECT_FALSE(VulkanContext::create(options, &error));
    EXPECT_NE(error.find("Vulkan loader not found: cannot open /nonexistent/libvulkan.so.1"),
              std::string::npos)
        << error;
}

TEST(Vulkan, MissingDriverIsAClearError) {
    const char* saved = std::getenv("VK_ICD_FILENAMES");
    const std::string previous = saved ? saved : "";
    setenv("VK_ICD_FILENAMES", "/nonexistent", 1);
    std::string error;
    auto context = VulkanContext::create({}, &error);
    std::vector<DeviceInfo> devices;
    std::string list_error;
    const bool listed = VulkanContext::listDevices(&devices, &list_error);
    if (saved) {
        setenv("VK_ICD_FILENAMES", previous.c_str(), 1);
    } else {
        unsetenv("VK_ICD_FILENAMES");
    }
    EXPECT_FALSE(context);
    EXPECT_NE(error.find("no Vulkan driver"), std::string::npos) << error;
    EXPECT_FALSE(listed);
    EXPECT_FALSE(list_error.empty());
    std::printf("error: %s\n", error.c_str());
}

}  // namespace
}  // namespace facet::rt
