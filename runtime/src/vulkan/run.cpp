// VulkanContext::run: chunking, host-visible buffers, dispatch, timestamps.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <utility>

#include "context_impl.h"
#include "errors.h"
#include "facet/layout.h"
#include "facet/runtime/parts.h"
#include "facet/runtime/sweep.h"

namespace facet::rt {
namespace {

using Clock = std::chrono::steady_clock;

double nanosSince(Clock::time_point start) {
    return std::chrono::duration<double, std::nano>(Clock::now() - start).count();
}

// A host-visible buffer, mapped for its whole life.
class MappedBuffer {
  public:
    explicit MappedBuffer(const VulkanContext::Impl& context) : c_(context) {}
    ~MappedBuffer() {
        if (memory_) c_.fn.vkFreeMemory(c_.device, memory_, nullptr);  // unmaps implicitly
        if (buffer_) c_.fn.vkDestroyBuffer(c_.device, buffer_, nullptr);
    }
    MappedBuffer(const MappedBuffer&) = delete;
    MappedBuffer& operator=(const MappedBuffer&) = delete;

    // `cached`: prefer memory that is fast for the host to read.
    bool create(VkDeviceSize size, bool cached, std::string* error) {
        size_ = size;
        VkBufferCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
        info.size = size;
        info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
        info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        if (!check(c_.fn.vkCreateBuffer(c_.device, &info, nullptr, &buffer_), "vkCreateBuffer",
                   error)) {
            buffer_ = VK_NULL_HANDLE;
            return false;
        }
        VkMemoryRequirements needs{};
        c_.fn.vkGetBufferMemoryRequirements(c_.device, buffer_, &needs);
        const uint32_t type = memoryType(needs.memoryTypeBits, cached);
        if (type == kNone) {
            setError(error, "no host-visible memory type for a storage buffer");
            return false;
        }
        coherent_ =
            (c_.memory.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) != 0;
        VkMemoryAllocateInfo allocate{};
        allocate.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        allocate.allocationSize = needs.size;
        allocate.memoryTypeIndex = type;
        if (!check(c_.fn.vkAllocateMemory(c_.device, &allocate, nullptr, &memory_),
                   "vkAllocateMemory", error)) {
            memory_ = VK_NULL_HANDLE;
            return false;
        }
        return check(c_.fn.vkBindBufferMemory(c_.device, buffer_, memory_, 0), "vkBindBufferMemory",
                     error) &&
               check(c_.fn.vkMapMemory(c_.device, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_),
                     "vkMapMemory", error) &&
               pretouch();
    }

    // Writes every page once, so that no run pays the first-touch page faults (lavapipe's
    // host-visible memory is ordinary, lazily mapped memory).
    bool pretouch() {
        std::memset(mapped_, 0, size_);
        flush();
        return true;
    }

    void* data() const { return mapped_; }
    VkBuffer buffer() const { return buffer_; }
    VkDeviceSize size() const { return size_; }

    // Host writes -> device (non-coherent memory only).
    void flush() const {
        if (!coherent_) c_.fn.vkFlushMappedMemoryRanges(c_.device, 1, &whole());
    }
    // Device writes -> host (non-coherent memory only).
    void invalidate() const {
        if (!coherent_) c_.fn.vkInvalidateMappedMemoryRanges(c_.device, 1, &whole());
    }

  private:
    static constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

    const VkMappedMemoryRange& whole() const {
        range_ = VkMappedMemoryRange{};
        range_.sType = VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE;
        range_.memory = memory_;
        range_.size = VK_WHOLE_SIZE;
        return range_;
    }

    uint32_t memoryType(uint32_t allowed, bool cached) const {
        const VkMemoryPropertyFlags visible = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
        const VkMemoryPropertyFlags coherent = visible | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        const VkMemoryPropertyFlags best =
            cached ? coherent | VK_MEMORY_PROPERTY_HOST_CACHED_BIT : coherent;
        for (VkMemoryPropertyFlags wanted : {best, coherent, visible}) {
            for (uint32_t i = 0; i < c_.memory.memoryTypeCount; ++i) {
                const bool ok = (allowed & (1u << i)) &&
                                (c_.memory.memoryTypes[i].propertyFlags & wanted) == wanted;
                if (ok) return i;
            }
        }
        return kNone;
    }

    const VulkanContext::Impl& c_;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    void* mapped_ = nullptr;
    VkDeviceSize size_ = 0;
    bool coherent_ = true;
    mutable VkMappedMemoryRange range_{};
};

// Samples per chunk so that each bound range and the dispatch fit the device; 0 if even one
// sample does not fit.
// The most bytes one chunk binds per buffer.
uint64_t bufferRange(const VulkanContext::Impl& c) {
    uint64_t range =
        std::min(c.limits.max_storage_buffer_range, c.limits.max_memory_allocation_size
                                                        ? c.limits.max_memory_allocation_size
                                                        : c.limits.max_storage_buffer_range);
    if (c.options.max_chunk_bytes) range = std::min<uint64_t>(range, c.options.max_chunk_bytes);
    return range;
}

// The bytes of one texel of the runner's view of the input (R32G32B32A32_SFLOAT).
constexpr size_t kTexelBytes = 4 * sizeof(float);

// The most input bytes one chunk may bind for `kernel`: the buffer range, and for a texel
// buffer the texels a view may hold.
uint64_t inputRange(const VulkanContext::Impl& c, const Kernel& kernel) {
    const uint64_t range = bufferRange(c);
    if (kernel.impl().input == InputBinding::StorageBuffer) return range;
    return std::min<uint64_t>(range, c.limits.max_texel_buffer_elements * kTexelBytes);
}

size_t chunkSamples(const VulkanContext::Impl& c, uint64_t in_range, size_t in_bytes,
                    size_t out_bytes, size_t count) {
    const uint64_t range = bufferRange(c);
    uint64_t samples = uint64_t{c.limits.max_compute_work_group_count_x} * kWorkgroupSize;
    samples = std::min<uint64_t>(samples, std::numeric_limits<uint32_t>::max() / 2);
    if (in_bytes) samples = std::min<uint64_t>(samples, in_range / in_bytes);
    samples = std::min<uint64_t>(samples, range / out_bytes);
    return static_cast<size_t>(std::min<uint64_t>(samples, count));
}

// Records one dispatch of `groups` workgroups with `words` push constant words.
bool record(const VulkanContext::Impl& c, const Kernel& kernel, const uint32_t* push,
            uint32_t words, uint32_t groups) {
    const size_t input = static_cast<size_t>(kernel.impl().input);
    const VkPipelineLayout layout = c.pipeline_layout[input];
    const vk::Functions& fn = c.fn;
    VkCommandBuffer cmd = c.command_buffer;
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    if (fn.vkResetCommandBuffer(cmd, 0) != VK_SUCCESS) return false;
    if (fn.vkBeginCommandBuffer(cmd, &begin) != VK_SUCCESS) return false;
    if (c.query_pool) fn.vkCmdResetQueryPool(cmd, c.query_pool, 0, 2);
    fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.impl().pipeline);
    fn.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1,
                               &c.descriptor_set[input], 0, nullptr);
    fn.vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, words * sizeof(uint32_t),
                          push);
    if (c.query_pool)
        fn.vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, c.query_pool, 0);
    fn.vkCmdDispatch(cmd, groups, 1, 1);
    if (c.query_pool)
        fn.vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, c.query_pool, 1);
    VkMemoryBarrier barrier{};
    barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    fn.vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                            0, 1, &barrier, 0, nullptr, 0, nullptr);
    return fn.vkEndCommandBuffer(cmd) == VK_SUCCESS;
}

// Submits the recorded chunk and waits; adds its timestamp interval to *gpu_ns.
bool submitAndWait(const VulkanContext::Impl& c, double* gpu_ns, std::string* error) {
    const vk::Functions& fn = c.fn;
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &c.command_buffer;
    if (!check(fn.vkQueueSubmit(c.queue, 1, &submit, c.fence), "vkQueueSubmit", error) ||
        !check(fn.vkWaitForFences(c.device, 1, &c.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences",
               error) ||
        !check(fn.vkResetFences(c.device, 1, &c.fence), "vkResetFences", error))
        return false;
    if (!c.query_pool) return true;
    uint64_t ticks[2] = {0, 0};
    if (!check(fn.vkGetQueryPoolResults(c.device, c.query_pool, 0, 2, sizeof ticks, ticks,
                                        sizeof(uint64_t),
                                        VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
               "vkGetQueryPoolResults", error))
        return false;
    const uint32_t bits = c.limits.timestamp_valid_bits;
    const uint64_t mask = bits >= 64 ? ~uint64_t{0} : (uint64_t{1} << bits) - 1;
    const uint64_t elapsed = ((ticks[1] & mask) - (ticks[0] & mask)) & mask;
    *gpu_ns += static_cast<double>(elapsed) * c.limits.timestamp_period_ns;
    return true;
}

}  // namespace

// The input and output buffers of the runs, kept by the context and reused by every run and
// every chunk that fits them (created once, pre-touched): no allocation, mapping or page fault
// per run.
struct RunBuffers {
    explicit RunBuffers(const VulkanContext::Impl& c) : c(c), in(c), out(c) {}
    ~RunBuffers() {
        if (view) c.fn.vkDestroyBufferView(c.device, view, nullptr);
    }
    RunBuffers(const RunBuffers&) = delete;
    RunBuffers& operator=(const RunBuffers&) = delete;

    // The texel view of `in` (R32G32B32A32_SFLOAT, over as much of it as a view may hold, from
    // offset 0, where every chunk's input starts), then both descriptor sets.
    bool createView(std::string* error) {
        VkBufferViewCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
        info.buffer = in.buffer();
        info.format = VK_FORMAT_R32G32B32A32_SFLOAT;
        info.range =
            std::min<uint64_t>(in.size(), c.limits.max_texel_buffer_elements * kTexelBytes) /
            kTexelBytes * kTexelBytes;
        if (!check(c.fn.vkCreateBufferView(c.device, &info, nullptr, &view), "vkCreateBufferView",
                   error)) {
            view = VK_NULL_HANDLE;
            return false;
        }
        writeDescriptors();
        return true;
    }

    const VulkanContext::Impl& c;
    MappedBuffer in, out;
    VkBufferView view = VK_NULL_HANDLE;

  private:
    // Each InputBinding's set: binding 0 the input (the buffer, or its texel view), binding 1
    // the output.
    void writeDescriptors() const {
        const VkDescriptorBufferInfo input{in.buffer(), 0, in.size()};
        const VkDescriptorBufferInfo output{out.buffer(), 0, out.size()};
        VkWriteDescriptorSet writes[2 * kInputBindings]{};
        for (size_t k = 0; k < kInputBindings; ++k) {
            VkWriteDescriptorSet* w = &writes[2 * k];
            for (uint32_t b = 0; b < 2; ++b) {
                w[b].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
                w[b].dstSet = c.descriptor_set[k];
                w[b].dstBinding = b;
                w[b].descriptorCount = 1;
                w[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            }
            w[0].pBufferInfo = &input;
            w[1].pBufferInfo = &output;
            if (static_cast<InputBinding>(k) == InputBinding::TexelBuffer) {
                w[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
                w[0].pBufferInfo = nullptr;
                w[0].pTexelBufferView = &view;
            }
        }
        c.fn.vkUpdateDescriptorSets(c.device, 2 * kInputBindings, writes, 0, nullptr);
    }
};

namespace {

// Makes the context's buffers at least `in` and `out` bytes (and 16), keeping larger ones.
bool ensureBuffers(VulkanContext::Impl& c, VkDeviceSize in, VkDeviceSize out, std::string* error) {
    const VkDeviceSize min_size = 16;
    const VkDeviceSize want_in = std::max(in, min_size), want_out = std::max(out, min_size);
    if (c.buffers && c.buffers->in.size() >= want_in && c.buffers->out.size() >= want_out)
        return true;
    const VkDeviceSize have_in = c.buffers ? c.buffers->in.size() : 0;
    const VkDeviceSize have_out = c.buffers ? c.buffers->out.size() : 0;
    c.buffers.reset();  // the old pair goes first: the two never coexist
    auto fresh = std::make_shared<RunBuffers>(c);
    if (!fresh->in.create(std::max(want_in, have_in), false, error) ||
        !fresh->out.create(std::max(want_out, have_out), true, error) || !fresh->createView(error))
        return false;
    c.buffers = std::move(fresh);
    return true;
}

// Floats per record on the device: the host's record rounded up to whole vec4s
// (RecordLayout::deviceFloats), so that a kernel may read and write it as vec4s.
size_t deviceStride(size_t stride) {
    return RecordLayout::deviceFloats(static_cast<uint32_t>(stride));
}

template <size_t From>
void copyFixed(float* dst, size_t to, const float* src, size_t n) {
    for (size_t i = 0; i < n; ++i) std::memcpy(dst + i * to, src + i * From, From * sizeof(float));
}

template <size_t... Sizes>
bool copyDispatch(float* dst, size_t to, const float* src, size_t from, size_t n,
                  std::index_sequence<Sizes...>) {
    // The record size as a constant: each record's copy is a few vector moves, not a call.
    return ((from == Sizes + 1 && (copyFixed<Sizes + 1>(dst, to, src, n), true)) || ...);
}

// The same for records that leave out T (floats 9-11: RecordLayout's device record of a model
// that does not read it), the record size a constant.
constexpr size_t kGapAt = 9, kGap = 3;
template <size_t From>
void copyGapFixed(float* dst, size_t to, const float* src, size_t n) {
    for (size_t i = 0; i < n; ++i) {
        std::memcpy(dst + i * to, src + i * From, kGapAt * sizeof(float));
        std::memcpy(dst + i * to + kGapAt, src + i * From + kGapAt + kGap,
                    (From - kGapAt - kGap) * sizeof(float));
    }
}

template <size_t... Sizes>
bool copyGapDispatch(float* dst, size_t to, const float* src, size_t from, size_t n,
                     std::index_sequence<Sizes...>) {
    return ((from == Sizes + 12 && (copyGapFixed<Sizes + 12>(dst, to, src, n), true)) || ...);
}

// Copies n records of `from` floats each to records of `to` floats, leaving out the floats
// `gap` says (to >= from - gap_floats; the padding is left as it is).
void copyRecords(float* dst, size_t to, const float* src, size_t from, size_t n,
                 const KernelRecord& gap) {
    if (gap.gap_floats == 0) {
        if (to == from) {
            std::memcpy(dst, src, n * from * sizeof(float));
            return;
        }
        if (copyDispatch(dst, to, src, from, n, std::make_index_sequence<48>{})) return;
        for (size_t i = 0; i < n; ++i)
            std::memcpy(dst + i * to, src + i * from, from * sizeof(float));
        return;
    }
    if (gap.gap_at == kGapAt && gap.gap_floats == kGap &&
        copyGapDispatch(dst, to, src, from, n, std::make_index_sequence<36>{}))
        return;
    const size_t at = gap.gap_at, rest = from - at - gap.gap_floats;
    for (size_t i = 0; i < n; ++i) {
        std::memcpy(dst + i * to, src + i * from, at * sizeof(float));
        std::memcpy(dst + i * to + at, src + i * from + at + gap.gap_floats, rest * sizeof(float));
    }
}

// copyRecords on every core: a single thread's copy took 35 ms of a 4M-sample run whose
// dispatch took 46 (bench/vulkan_bench.cpp, facet_upload_ms).
void copyRecordsOnEveryCore(float* dst, size_t to, const float* src, size_t from, size_t n,
                            const KernelRecord& gap) {
    forEachPart(n, partsFor(n, 16384), [&](size_t, size_t lo, size_t hi) {
        copyRecords(dst + lo * to, to, src + lo * from, from, hi - lo, gap);
    });
}

// Copies n device records of `from` floats to records of `to` floats (to <= from: the padding
// is dropped).
void copyFromDevice(float* dst, size_t to, const float* src, size_t from, size_t n) {
    if (to == from) {
        std::memcpy(dst, src, n * from * sizeof(float));
    } else if (to == 3 && from == 4) {  // the models' rgb: the common case
        for (size_t i = 0; i < n; ++i) std::memcpy(dst + i * 3, src + i * 4, 3 * sizeof(float));
    } else {
        for (size_t i = 0; i < n; ++i)
            std::memcpy(dst + i * to, src + i * from, to * sizeof(float));
    }
}

// Workgroups for n samples, per_group to a workgroup (the last one partial).
uint32_t groupsFor(size_t n, size_t per_group) {
    return static_cast<uint32_t>((n + per_group - 1) / per_group);
}

// The stats of a run that has not begun (gpu_ns -1 without timestamps), also into *stats.
RunStats beginStats(const VulkanContext::Impl& c, RunStats* stats) {
    RunStats local;
    local.gpu_ns = c.query_pool ? 0.0 : -1.0;
    if (stats) *stats = local;
    return local;
}

// Records one dispatch of `groups` workgroups, submits it and waits; its wall time goes to
// local->dispatch_ns and its timestamps to local->gpu_ns. `what` names the caller in errors.
bool dispatchOnce(const VulkanContext::Impl& c, const Kernel& kernel, const uint32_t* push,
                  uint32_t words, uint32_t groups, const char* what, RunStats* local,
                  std::string* error) {
    const Clock::time_point start = Clock::now();
    if (!record(c, kernel, push, words, groups)) {
        setError(error, std::string(what) + ": recording the command buffer failed");
        return false;
    }
    if (!submitAndWait(c, &local->gpu_ns, error)) return false;
    local->dispatch_ns += nanosSince(start);
    return true;
}

}  // namespace

bool VulkanContext::run(const Kernel& kernel, const float* in, size_t in_stride, float* out,
                        size_t out_stride, size_t count, RunStats* stats, std::string* error) {
    Impl& c = *impl_;
    RunStats local = beginStats(c, stats);
    if (kernel.impl().context.get() != impl_.get()) {
        setError(error, "run: the kernel belongs to another VulkanContext");
        return false;
    }
    if (out_stride == 0 || out_stride > UINT32_MAX / 2 || in_stride > UINT32_MAX / 2) {
        setError(error, "run: out_stride must be positive and both strides below 2^31");
        return false;
    }
    if (count == 0) return true;
    if ((in_stride && !in) || !out) {
        setError(error, "run: null sample buffer");
        return false;
    }
    const KernelRecord& gap = kernel.impl().record;
    if (gap.gap_floats && (in_stride < gap.gap_at || in_stride - gap.gap_at < gap.gap_floats)) {
        setError(error, "run: the kernel's record gap lies outside in_stride");
        return false;
    }
    const size_t dev_in = deviceStride(in_stride - gap.gap_floats);
    const size_t dev_out = deviceStride(out_stride);
    const size_t in_bytes = dev_in * sizeof(float);
    const size_t out_bytes = dev_out * sizeof(float);
    const size_t per_chunk = chunkSamples(c, inputRange(c, kernel), in_bytes, out_bytes, count);
    if (per_chunk == 0) {
        setError(error, "run: one sample (" + std::to_string(std::max(in_bytes, out_bytes)) +
                            " bytes) exceeds the device's buffer range");
        return false;
    }

    // Every chunk's data is copied in and out of the same two buffers, so every bound range is
    // at offset 0 and within the limits; the buffers outlive the run (RunBuffers).
    if (!ensureBuffers(c, per_chunk * in_bytes, per_chunk * out_bytes, error)) return false;
    const MappedBuffer& in_buffer = c.buffers->in;
    const MappedBuffer& out_buffer = c.buffers->out;

    for (size_t first = 0; first < count; first += per_chunk) {
        const size_t n = std::min(per_chunk, count - first);
        Clock::time_point start = Clock::now();
        const float* src = in + first * in_stride;
        if (in_stride)
            copyRecordsOnEveryCore(static_cast<float*>(in_buffer.data()), dev_in, src, in_stride, n,
                                   gap);
        in_buffer.flush();
        local.upload_ns += nanosSince(start);

        const uint32_t push[3] = {static_cast<uint32_t>(n), static_cast<uint32_t>(dev_in),
                                  static_cast<uint32_t>(dev_out)};
        const uint32_t groups = groupsFor(n, kWorkgroupSize);
        if (!dispatchOnce(c, kernel, push, 3, groups, "run", &local, error)) return false;

        start = Clock::now();
        out_buffer.invalidate();
        copyFromDevice(out + first * out_stride, out_stride,
                       static_cast<const float*>(out_buffer.data()), dev_out, n);
        local.download_ns += nanosSince(start);
        ++local.chunks;
    }
    if (stats) *stats = local;
    return true;
}

namespace {

// Samples per invocation of a sweep kernel: a workgroup covers 64 times as many and writes 32
// bytes. lavapipe pays per workgroup (its reduction, its start): `standard` at 4M samples with
// a reference column ran at 1, 16, 64, 256 and 1024 per invocation 13, 64, 78, 85 and 79 M/s
// (bench/vulkan_bench.cpp, BM_VulkanSweep).
constexpr uint32_t kSweepPerInvocation = 256;
constexpr size_t kSweepGroupBytes = 32;  // two uvec4 per workgroup (templates/glsl/sweep.glsl)
// A sample of the reference column on the device: its rgb as one vec4 texel. As texels, a vec4
// per sample read in 28 ms of `standard`'s 4M-sample sweep, three packed floats (three texels
// of a float view) in 71 ms, and from a storage buffer a vec4 in 76 (BM_VulkanSweep).
constexpr size_t kSweepRefBytes = 4 * sizeof(float);

// The push constants of a sweep kernel (FacetPush of templates/glsl/sweep.glsl).
struct SweepPush {
    uint32_t words[8];
    SweepPush(const SweepRequest& r, size_t first, size_t n, bool reference, uint32_t out_stride) {
        uint32_t floor_bits;
        std::memcpy(&floor_bits, &r.floor, sizeof floor_bits);
        const uint32_t w[8] = {static_cast<uint32_t>(n),
                               static_cast<uint32_t>(first),
                               static_cast<uint32_t>(r.seed),
                               static_cast<uint32_t>(r.seed >> 32),
                               kSweepPerInvocation,
                               reference ? 1u : 0u,
                               floor_bits,
                               out_stride};
        std::memcpy(words, w, sizeof words);
    }
};

bool checkSweep(const VulkanContext::Impl& c, const Kernel& kernel, const SweepRequest& r,
                std::string* error) {
    if (kernel.impl().context.get() != &c) {
        setError(error, "sweep: the kernel belongs to another VulkanContext");
        return false;
    }
    if (r.first > (size_t{1} << 32) || r.count > (size_t{1} << 32) - r.first) {
        setError(error, "sweep: the stream has 2^32 samples (first + count > 2^32)");
        return false;
    }
    return true;
}

}  // namespace

bool VulkanContext::sweep(const Kernel& kernel, const SweepRequest& request, SweepStats* result,
                          RunStats* stats, std::string* error) {
    Impl& c = *impl_;
    RunStats local = beginStats(c, stats);
    *result = SweepStats{};
    if (!checkSweep(c, kernel, request, error)) return false;
    if (request.count == 0) return true;
    const bool has_ref = request.reference != nullptr;
    const size_t per_group = size_t{kWorkgroupSize} * kSweepPerInvocation;
    const uint64_t range = bufferRange(c);
    uint64_t per_chunk = uint64_t{c.limits.max_compute_work_group_count_x} * per_group;
    per_chunk = std::min<uint64_t>(per_chunk, range / kSweepGroupBytes * per_group);
    if (has_ref) per_chunk = std::min<uint64_t>(per_chunk, inputRange(c, kernel) / kSweepRefBytes);
    per_chunk = std::min<uint64_t>(per_chunk, request.count);
    if (per_chunk == 0) {
        setError(error, "sweep: one sample exceeds the device's buffer range");
        return false;
    }
    const size_t groups_max = groupsFor(per_chunk, per_group);
    if (!ensureBuffers(c, has_ref ? per_chunk * kSweepRefBytes : 0, groups_max * kSweepGroupBytes,
                       error))
        return false;
    const MappedBuffer& in_buffer = c.buffers->in;
    const MappedBuffer& out_buffer = c.buffers->out;
    for (size_t done = 0; done < request.count; done += per_chunk) {
        const size_t n = std::min<size_t>(per_chunk, request.count - done);
        const uint32_t groups = groupsFor(n, per_group);
        Clock::time_point start = Clock::now();
        if (has_ref) {
            copyRecordsOnEveryCore(static_cast<float*>(in_buffer.data()), kSweepRefBytes / 4,
                                   request.reference + done * 3, 3, n, KernelRecord{});
            in_buffer.flush();
        }
        local.upload_ns += nanosSince(start);

        const SweepPush push(request, request.first + done, n, has_ref, 0);
        if (!dispatchOnce(c, kernel, push.words, 8, groups, "sweep", &local, error)) return false;

        start = Clock::now();
        out_buffer.invalidate();
        const uint32_t* w = static_cast<const uint32_t*>(out_buffer.data());
        for (uint32_t g = 0; g < groups; ++g, w += 8) {
            SweepStats part;
            std::memcpy(&part.max_error, &w[0], sizeof(float));
            part.worst_index = w[1] == 0xffffffffu ? UINT64_MAX : w[1];
            part.nan = w[2], part.inf = w[3], part.negative = w[4];
            std::memcpy(&part.max_value, &w[5], sizeof(float));
            part.count = w[6];
            mergeSweep(result, part);
        }
        local.download_ns += nanosSince(start);
        ++local.chunks;
    }
    if (stats) *stats = local;
    return true;
}

bool VulkanContext::sweepRecords(const Kernel& kernel, const SweepRequest& request, size_t stride,
                                 float* records, RunStats* stats, std::string* error) {
    Impl& c = *impl_;
    RunStats local = beginStats(c, stats);
    if (!checkSweep(c, kernel, request, error)) return false;
    if (request.count == 0) return true;
    if (stride == 0 || stride > UINT32_MAX / 2 || !records) {
        setError(error, "sweepRecords: a positive stride below 2^31 and a buffer are needed");
        return false;
    }
    const size_t dev = deviceStride(stride);
    const size_t per_chunk = chunkSamples(c, 0, 0, dev * sizeof(float), request.count);
    if (per_chunk == 0 || !ensureBuffers(c, 0, per_chunk * dev * sizeof(float), error)) {
        if (per_chunk == 0) setError(error, "sweepRecords: one record exceeds the buffer range");
        return false;
    }
    const MappedBuffer& out_buffer = c.buffers->out;
    for (size_t done = 0; done < request.count; done += per_chunk) {
        const size_t n = std::min(per_chunk, request.count - done);
        const SweepPush push(request, request.first + done, n, false, static_cast<uint32_t>(dev));
        const uint32_t groups = groupsFor(n, kWorkgroupSize);
        if (!dispatchOnce(c, kernel, push.words, 8, groups, "sweepRecords", &local, error))
            return false;
        const Clock::time_point start = Clock::now();
        out_buffer.invalidate();
        copyFromDevice(records + done * stride, stride,
                       static_cast<const float*>(out_buffer.data()), dev, n);
        local.download_ns += nanosSince(start);
        ++local.chunks;
    }
    if (stats) *stats = local;
    return true;
}

}  // namespace facet::rt
