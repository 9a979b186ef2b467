// Vulkan compute runner: picks a device (Mesa lavapipe unless told otherwise), builds compute
// pipelines from SPIR-V and runs them over buffers of float samples.
//
// Shader interface (what the generator emits; see tests/runtime for examples):
//   layout(local_size_x = 64) in;
//   layout(set = 0, binding = 0) uniform samplerBuffer in_texels;  (facet's kernels), or
//   layout(std430, set = 0, binding = 0) readonly buffer In { vec4 data[]; };  (or float[])
//   layout(std430, set = 0, binding = 1) writeonly buffer Out { vec4 data[]; };
//   layout(push_constant) uniform Params { uint count; uint in_stride; uint out_stride; };
// createKernel reads from the module which of the two binding 0 is. A uniform texel buffer
// (samplerBuffer, or a textureBuffer) is bound through an R32G32B32A32_SFLOAT view of the
// input: texel t is floats [4t, 4t + 4), the same bits as the buffer's. lavapipe reads it about
// twice as fast as a storage buffer (bench/vulkan_bench.cpp: texel_vs_storage_dispatch). Any
// other image at binding 0 is refused.
// On the device every record is padded to whole vec4s (RecordLayout::deviceFloats), after
// leaving out the kernel's gap (KernelRecord: a model's T where it does not read it): the
// pushed strides are the device's, in floats, multiples of 4. Invocation i < count reads
// floats [i * in_stride, i * in_stride + the caller's in_stride) and writes the caller's
// out_stride floats at i * out_stride; run() pads on upload and drops the padding on download.
// A large run is split into chunks, each a dispatch of its own over its own slice of the
// samples: i, count and gl_GlobalInvocationID are relative to the chunk. The two buffers are
// kept by the context and reused by every later run that fits them (mapped once, pre-touched).

// The Vulkan loader is opened at run time (dlopen of libvulkan.so.1), so a machine without
// Vulkan gets an error message, not a failure to start. A context is used from one thread at
// a time; Kernels keep their context's device alive, so destruction order does not matter.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace facet::rt {

inline constexpr uint32_t kWorkgroupSize = 64;  // local_size_x of every kernel

struct VulkanOptions {
    // "" picks lavapipe (a device whose name contains "llvmpipe"); otherwise a decimal index
    // into listDevices(), or a case-insensitive substring of the device name.
    std::string device;
    // Enables VK_LAYER_KHRONOS_validation (with synchronization validation) and a
    // VK_EXT_debug_utils messenger that keeps every warning and error it reports.
    bool validation = false;
    // Upper bound on the bytes one chunk binds per buffer; 0 = the device's limits only.
    // Lowering it forces more chunks (for tests).
    size_t max_chunk_bytes = 0;
    // The loader library to dlopen; "" = libvulkan.so.1.
    std::string loader;
};

struct DeviceInfo {
    uint32_t index = 0;       // position in vkEnumeratePhysicalDevices order
    std::string name;         // deviceName
    std::string type;         // "cpu", "integrated", "discrete", "virtual", "other"
    std::string driver;       // driverName and driverInfo, when the device reports them
    std::string api_version;  // "1.3.230"
};

// The device limits the runner uses.
struct DeviceLimits {
    uint64_t max_storage_buffer_range = 0;
    uint64_t min_storage_buffer_offset_alignment = 0;
    uint64_t max_memory_allocation_size = 0;
    uint32_t max_compute_work_group_count_x = 0;
    uint32_t max_compute_work_group_size_x = 0;
    uint64_t max_texel_buffer_elements = 0;  // texels one uniform texel buffer view may hold
    bool timestamps = false;                 // the compute queue has timestampValidBits > 0
    uint32_t timestamp_valid_bits = 0;
    double timestamp_period_ns = 0;  // nanoseconds per timestamp tick
};

struct RunStats {
    double gpu_ns = 0;       // sum over chunks of the dispatch's timestamp interval; -1 if the
                             // device has no timestamps
    double upload_ns = 0;    // wall clock: copying inputs into the mapped buffers
    double dispatch_ns = 0;  // wall clock: recording, submitting and waiting for the chunks
    double download_ns = 0;  // wall clock: copying outputs out of the mapped buffers
    size_t chunks = 0;
};

class Kernel;
struct SweepStats;  // facet/runtime/sweep.h

// How a kernel's device record differs from the host's: it leaves out host floats
// [gap_at, gap_at + gap_floats) (RecordLayout's device record leaves out T, floats 9-11, of a
// model that does not read it: deviceRecordOf(fn) in check.h). run() drops them on upload.
struct KernelRecord {
    uint32_t gap_at = 0;
    uint32_t gap_floats = 0;
};

// A sweep on the device (a kernel of emitGlslSweep): samples [first, first + count) of the sweep
// stream of `seed` (facet/sweep.h), generated in the shader; first + count <= 2^32.
struct SweepRequest {
    uint64_t seed = 1;
    size_t first = 0;
    size_t count = 0;
    // count * 3 floats (rgb per sample), the column the results are compared with; null: none
    // (only the counts and the largest value are reduced).
    const float* reference = nullptr;
    float floor = 0;  // the relative error's absolute floor
};

class VulkanContext {
  public:
    // Null with *error set when there is no loader, no driver, no matching device, or
    // creation fails. Never throws for those.
    static std::unique_ptr<VulkanContext> create(const VulkanOptions& options, std::string* error);
    // The devices the loader sees (without validation). False with *error when none can be
    // enumerated.
    static bool listDevices(std::vector<DeviceInfo>* devices, std::string* error);

    ~VulkanContext();
    VulkanContext(const VulkanContext&) = delete;
    VulkanContext& operator=(const VulkanContext&) = delete;

    const DeviceInfo& device() const;
    const DeviceLimits& limits() const;
    // Texts of the validation messages so far ("[ERROR] ..."), and their count.
    std::vector<std::string> validationMessages() const;
    size_t validationMessageCount() const;
    void clearValidationMessages();

    // A compute pipeline following the interface above (binding 0 read from the module). Null
    // with *error on failure.
    std::unique_ptr<Kernel> createKernel(const std::vector<uint32_t>& spirv, std::string* error,
                                         KernelRecord record = {});

    // Evaluates `count` samples: in has count * in_stride floats, out count * out_stride.
    // Splits the work into chunks that fit the device's buffer range and work group limits;
    // stats (may be null) receives the timings. False with *error on failure.
    bool run(const Kernel& kernel, const float* in, size_t in_stride, float* out, size_t out_stride,
             size_t count, RunStats* stats, std::string* error);

    // Runs a sweep kernel (emitGlslSweep(model)) over the request: the device generates the
    // samples, evaluates and reduces them; only the reference column (when given) is uploaded
    // and a few bytes per workgroup come back. *result gets the figures, the same as
    // reduceSweep (sweep.h) over the CPU's stream and the same results. False with *error.
    bool sweep(const Kernel& kernel, const SweepRequest& request, SweepStats* result,
               RunStats* stats, std::string* error);
    // Runs a records kernel (emitGlslSweep(model, true)): the generated records, `stride`
    // floats each (the host's record, unpadded), count * stride floats into `records`.
    bool sweepRecords(const Kernel& kernel, const SweepRequest& request, size_t stride,
                      float* records, RunStats* stats, std::string* error);

    struct Impl;

  private:
    explicit VulkanContext(std::shared_ptr<Impl> impl);
    std::shared_ptr<Impl> impl_;
};

class Kernel {
  public:
    ~Kernel();
    Kernel(const Kernel&) = delete;
    Kernel& operator=(const Kernel&) = delete;

    struct Impl;
    explicit Kernel(std::unique_ptr<Impl> impl);
    const Impl& impl() const { return *impl_; }

  private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace facet::rt
