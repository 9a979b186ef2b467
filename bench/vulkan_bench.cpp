// lavapipe: facet's generated `standard` shader through facet's runner, against a hand-written
// GLSL compute shader of the same model (bench/hand/standard.comp) run the way an application
// runs it: persistent mapped, coherent buffers written in place, one command buffer recorded
// once. Both run on the same inputs in the same iteration, and each figure is printed as a
// ratio against the hand shader's:
//   dispatch      the timestamp interval of the dispatches (the shader and its loads/stores)
//   total         wall clock including the upload into and the download out of the mapped
//                 buffers (facet: VulkanContext::run from the sample records, 17 floats in, 3
//                 out; hand: memcpy of its own 64-byte records in, 16-byte results out)
// BM_VulkanSweep measures a sweep of `standard` (4M samples of the sweep stream, facet/sweep.h)
// both ways, same run, same samples and results: the buffer path (the stream generated on the
// CPU's cores, VulkanContext::run, the results reduced on the CPU by reduceSweep) against the
// device sweep (VulkanContext::sweep: samples generated and results reduced in the shader),
// with a reference column to compare against and without one (counts and maxima only).
// A second hand shader (standard_columns.comp) reads one binding per column, to compare the
// record layouts (vec4 records vs columns). Counters are medians over the iterations, M/s.
#include <benchmark/benchmark.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_util.h"
#include "facet/emit.h"
#include "facet/runtime/check.h"
#include "facet/runtime/spirv.h"
#include "facet/runtime/sweep.h"
#include "facet/runtime/vulkan.h"

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string readHandShader(const char* file) {
    std::ifstream in(std::string(FACET_BENCH_HAND_DIR) + "/" + file);
    if (!in) throw std::runtime_error(std::string("cannot read bench/hand/") + file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<uint32_t> compileHand(const char* file) {
    facet::rt::SpirvModule m;
    std::string error;
    if (!facet::rt::compileGlsl(readHandShader(file), file, true, &m, &error))
        throw std::runtime_error(error);
    return m.words;
}

// A Vulkan info structure, zeroed, with its sType.
template <class T>
T make(VkStructureType type) {
    T x{};
    x.sType = type;
    return x;
}

void vkCheck(VkResult r, const char* what) {
    if (r != VK_SUCCESS) throw std::runtime_error(std::string(what) + " failed");
}

// The hand baseline's host side: lavapipe, one buffer per binding (host-visible, coherent,
// mapped once and pre-touched), the dispatches of every chunk recorded once into one command
// buffer between two timestamps. `bytes[k]` is binding k's size per sample; the last binding
// is the output.
class HandRunner {
  public:
    HandRunner(const std::vector<uint32_t>& spirv, std::vector<size_t> bytes, size_t count)
        : bytes_(std::move(bytes)), count_(count) {
        auto app = make<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
        app.apiVersion = VK_API_VERSION_1_1;
        auto ii = make<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
        ii.pApplicationInfo = &app;
        vkCheck(vkCreateInstance(&ii, nullptr, &instance_), "vkCreateInstance");
        uint32_t n = 0;
        vkEnumeratePhysicalDevices(instance_, &n, nullptr);
        std::vector<VkPhysicalDevice> devices(n);
        vkEnumeratePhysicalDevices(instance_, &n, devices.data());
        VkPhysicalDeviceProperties props{};
        for (VkPhysicalDevice d : devices) {
            vkGetPhysicalDeviceProperties(d, &props);
            if (std::strstr(props.deviceName, "llvmpipe")) {
                physical_ = d;
                break;
            }
        }
        if (!physical_) throw std::runtime_error("no lavapipe device");
        period_ns_ = props.limits.timestampPeriod;
        const size_t range = props.limits.maxStorageBufferRange;
        const size_t widest = *std::max_element(bytes_.begin(), bytes_.end());
        chunk_ = std::min<size_t>({range / widest / 64 * 64,
                                   size_t{props.limits.maxComputeWorkGroupCount[0]} * 64, count});
        uint32_t families = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(physical_, &families, nullptr);
        std::vector<VkQueueFamilyProperties> fam(families);
        vkGetPhysicalDeviceQueueFamilyProperties(physical_, &families, fam.data());
        uint32_t qf = 0;
        while (qf < families && !(fam[qf].queueFlags & VK_QUEUE_COMPUTE_BIT)) ++qf;
        const float priority = 1.0f;
        auto qi = make<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
        qi.queueFamilyIndex = qf;
        qi.queueCount = 1;
        qi.pQueuePriorities = &priority;
        auto di = make<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
        di.queueCreateInfoCount = 1;
        di.pQueueCreateInfos = &qi;
        vkCheck(vkCreateDevice(physical_, &di, nullptr, &device_), "vkCreateDevice");
        vkGetDeviceQueue(device_, qf, 0, &queue_);

        VkPhysicalDeviceMemoryProperties mem{};
        vkGetPhysicalDeviceMemoryProperties(physical_, &mem);
        for (size_t b : bytes_) {
            Buffer buf;
            auto bi = make<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
            bi.size = b * count_;
            bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
            vkCheck(vkCreateBuffer(device_, &bi, nullptr, &buf.buffer), "vkCreateBuffer");
            VkMemoryRequirements req{};
            vkGetBufferMemoryRequirements(device_, buf.buffer, &req);
            const VkMemoryPropertyFlags want =
                VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
            uint32_t type = 0;
            while (!((req.memoryTypeBits >> type) & 1) ||
                   (mem.memoryTypes[type].propertyFlags & want) != want)
                ++type;
            auto ai = make<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
            ai.allocationSize = req.size;
            ai.memoryTypeIndex = type;
            vkCheck(vkAllocateMemory(device_, &ai, nullptr, &buf.memory), "vkAllocateMemory");
            vkCheck(vkBindBufferMemory(device_, buf.buffer, buf.memory, 0), "vkBindBufferMemory");
            vkCheck(vkMapMemory(device_, buf.memory, 0, VK_WHOLE_SIZE, 0, &buf.mapped),
                    "vkMapMemory");
            std::memset(buf.mapped, 0, bi.size);  // pre-touched: no page faults when timed
            buffers_.push_back(buf);
        }

        std::vector<VkDescriptorSetLayoutBinding> bindings(bytes_.size());
        for (uint32_t k = 0; k < bindings.size(); ++k)
            bindings[k] = {k, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT,
                           nullptr};
        auto li = make<VkDescriptorSetLayoutCreateInfo>(
            VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
        li.bindingCount = static_cast<uint32_t>(bindings.size());
        li.pBindings = bindings.data();
        vkCheck(vkCreateDescriptorSetLayout(device_, &li, nullptr, &set_layout_), "set layout");
        VkPushConstantRange pc{VK_SHADER_STAGE_COMPUTE_BIT, 0, 4};
        auto pli = make<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
        pli.setLayoutCount = 1;
        pli.pSetLayouts = &set_layout_;
        pli.pushConstantRangeCount = 1;
        pli.pPushConstantRanges = &pc;
        vkCheck(vkCreatePipelineLayout(device_, &pli, nullptr, &pipeline_layout_), "layout");
        auto mi = make<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
        mi.codeSize = spirv.size() * 4;
        mi.pCode = spirv.data();
        vkCheck(vkCreateShaderModule(device_, &mi, nullptr, &module_), "shader module");
        auto ci = make<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
        ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        ci.stage.module = module_;
        ci.stage.pName = "main";
        ci.layout = pipeline_layout_;
        vkCheck(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &pipeline_),
                "pipeline");

        const uint32_t chunks = static_cast<uint32_t>((count_ + chunk_ - 1) / chunk_);
        VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                chunks * static_cast<uint32_t>(bytes_.size())};
        auto dpi = make<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
        dpi.maxSets = chunks;
        dpi.poolSizeCount = 1;
        dpi.pPoolSizes = &ps;
        vkCheck(vkCreateDescriptorPool(device_, &dpi, nullptr, &pool_), "descriptor pool");
        std::vector<VkDescriptorSetLayout> layouts(chunks, set_layout_);
        sets_.resize(chunks);
        auto dai =
            make<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
        dai.descriptorPool = pool_;
        dai.descriptorSetCount = chunks;
        dai.pSetLayouts = layouts.data();
        vkCheck(vkAllocateDescriptorSets(device_, &dai, sets_.data()), "descriptor sets");
        for (uint32_t c = 0; c < chunks; ++c) {
            const size_t first = c * chunk_, n = std::min(chunk_, count_ - first);
            std::vector<VkDescriptorBufferInfo> infos;
            for (size_t k = 0; k < bytes_.size(); ++k)
                infos.push_back({buffers_[k].buffer, first * bytes_[k], n * bytes_[k]});
            auto w = make<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
            w.dstSet = sets_[c];
            w.descriptorCount = static_cast<uint32_t>(infos.size());
            w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w.pBufferInfo = infos.data();
            vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
        }

        auto qpi = make<VkQueryPoolCreateInfo>(VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO);
        qpi.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qpi.queryCount = 2;
        vkCheck(vkCreateQueryPool(device_, &qpi, nullptr, &queries_), "query pool");
        auto cpi = make<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
        cpi.queueFamilyIndex = qf;
        vkCheck(vkCreateCommandPool(device_, &cpi, nullptr, &cmd_pool_), "command pool");
        auto cai =
            make<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
        cai.commandPool = cmd_pool_;
        cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        cai.commandBufferCount = 1;
        vkCheck(vkAllocateCommandBuffers(device_, &cai, &cmd_), "command buffer");
        auto bi = make<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
        vkCheck(vkBeginCommandBuffer(cmd_, &bi), "begin");
        vkCmdResetQueryPool(cmd_, queries_, 0, 2);
        vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
        vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 0);
        for (uint32_t c = 0; c < chunks; ++c) {
            const uint32_t n = static_cast<uint32_t>(std::min(chunk_, count_ - c * chunk_));
            vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_, 0, 1,
                                    &sets_[c], 0, nullptr);
            vkCmdPushConstants(cmd_, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, 4, &n);
            vkCmdDispatch(cmd_, (n + 63) / 64, 1, 1);
        }
        vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, 1);
        auto mb = make<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
        mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                             0, 1, &mb, 0, nullptr, 0, nullptr);
        vkCheck(vkEndCommandBuffer(cmd_), "end");
        auto fi = make<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
        vkCheck(vkCreateFence(device_, &fi, nullptr, &fence_), "fence");
    }
    ~HandRunner() {
        vkDeviceWaitIdle(device_);
        vkDestroyFence(device_, fence_, nullptr);
        vkDestroyCommandPool(device_, cmd_pool_, nullptr);
        vkDestroyQueryPool(device_, queries_, nullptr);
        vkDestroyDescriptorPool(device_, pool_, nullptr);
        vkDestroyPipeline(device_, pipeline_, nullptr);
        vkDestroyShaderModule(device_, module_, nullptr);
        vkDestroyPipelineLayout(device_, pipeline_layout_, nullptr);
        vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
        for (Buffer& b : buffers_) {
            vkFreeMemory(device_, b.memory, nullptr);
            vkDestroyBuffer(device_, b.buffer, nullptr);
        }
        vkDestroyDevice(device_, nullptr);
        vkDestroyInstance(instance_, nullptr);
    }
    HandRunner(const HandRunner&) = delete;
    HandRunner& operator=(const HandRunner&) = delete;

    void* mapped(size_t binding) const { return buffers_[binding].mapped; }
    // Submits the recorded command buffer, waits; returns the timestamp interval in seconds.
    double dispatch() {
        auto si = make<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cmd_;
        vkCheck(vkQueueSubmit(queue_, 1, &si, fence_), "submit");
        vkCheck(vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX), "wait");
        vkCheck(vkResetFences(device_, 1, &fence_), "reset fence");
        uint64_t t[2] = {0, 0};
        vkCheck(vkGetQueryPoolResults(device_, queries_, 0, 2, sizeof t, t, 8,
                                      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
                "query results");
        return static_cast<double>(t[1] - t[0]) * period_ns_ * 1e-9;
    }

  private:
    struct Buffer {
        VkBuffer buffer = VK_NULL_HANDLE;
        VkDeviceMemory memory = VK_NULL_HANDLE;
        void* mapped = nullptr;
    };
    std::vector<size_t> bytes_;
    size_t count_, chunk_ = 0;
    double period_ns_ = 1;
    VkInstance instance_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    std::vector<Buffer> buffers_;
    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout pipeline_layout_ = VK_NULL_HANDLE;
    VkShaderModule module_ = VK_NULL_HANDLE;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    std::vector<VkDescriptorSet> sets_;
    VkQueryPool queries_ = VK_NULL_HANDLE;
    VkCommandPool cmd_pool_ = VK_NULL_HANDLE;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
};

// `standard` from the standard library, lowered, and `count` of its generated samples.
struct StandardSetup {
    std::unique_ptr<facet::Program> prog;
    facet::rt::UnitCode code;
    const facet::Function* fn = nullptr;
    facet::rt::SampleSet samples;
    explicit StandardSetup(size_t count) {
        prog = facet::loadProgram({});
        std::string error;
        if (!facet::rt::prepareUnits(facet::unitsOf(*prog, true), true, "", &code, &error, false,
                                     "standard"))
            throw std::runtime_error(error);
        fn = &code.f32.at(0);
        samples = facet::rt::generateSamples(facet::rt::paramSpecs(*fn), count, 1);
    }
};

// facet's emitted shader with its input read from a storage buffer, as it was before the
// uniform texel buffer (templates/glsl/compute.glsl, sweep.glsl): the same operations, only
// the loads differ, so the two runs of the same runner measure what the binding costs. Throws
// where the shader declares neither input as the harnesses do (a stale rewrite).
std::string withStorageInput(std::string glsl) {
    bool replaced = false;
    const std::pair<const char*, const char*> decls[] = {
        {"layout(set = 0, binding = 0) uniform samplerBuffer facet_in;",
         "layout(std430, set = 0, binding = 0) readonly buffer FacetIn { vec4 facet_in[]; };"},
        {"layout(set = 0, binding = 0) uniform samplerBuffer facet_ref;",
         "layout(std430, set = 0, binding = 0) readonly buffer FacetRef { vec4 facet_ref[]; };"}};
    for (const auto& [from, to] : decls) {
        const size_t at = glsl.find(from);
        if (at == std::string::npos) continue;
        glsl.replace(at, std::strlen(from), to);
        replaced = true;
    }
    if (!replaced) throw std::runtime_error("withStorageInput: no texel buffer input to rewrite");
    return std::regex_replace(
        glsl, std::regex(R"(texelFetch\((facet_in|facet_ref), int\(([^()]*)\)\))"), "$1[$2]");
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

// Per iteration: the hand shader over vec4 records (dispatch; copy in + dispatch + copy out),
// the hand shader over columns (dispatch), facet's generated shader through its runner
// (timestamps; the whole VulkanContext::run).
void BM_VulkanStandard(benchmark::State& state) {
    const size_t n = facet::bench::sized(size_t{1} << 22);
    StandardSetup setup(n);
    const facet::rt::SampleSet& s = setup.samples;
    const facet::RecordLayout layout = facet::RecordLayout::of(*setup.fn);
    const uint32_t base = layout.offset[0], metal = layout.offset[1], rough = layout.offset[2];

    // The hand application's own data, already in its layouts (not timed).
    std::vector<float> records(n * 16), columns(n * 14), hand_out(n * 4);
    for (size_t i = 0; i < n; ++i) {
        const float* r = s.record(i);
        float* o = &records[i * 16];
        o[0] = r[0], o[1] = r[1], o[2] = r[2], o[3] = r[rough];
        o[4] = r[3], o[5] = r[4], o[6] = r[5], o[7] = r[metal];
        o[8] = r[6], o[9] = r[7], o[10] = r[8], o[11] = 0;
        o[12] = r[base], o[13] = r[base + 1], o[14] = r[base + 2], o[15] = 0;
        const float col[14] = {r[0], r[1], r[2],    r[3],        r[4],        r[5],     r[6],
                               r[7], r[8], r[base], r[base + 1], r[base + 2], r[metal], r[rough]};
        for (size_t k = 0; k < 14; ++k) columns[k * n + i] = col[k];
    }
    HandRunner hand(compileHand("standard.comp"), {64, 16}, n);
    std::vector<size_t> col_bytes(14, 4);
    col_bytes.push_back(16);
    HandRunner hand_cols(compileHand("standard_columns.comp"), col_bytes, n);
    for (size_t k = 0; k < 14; ++k) std::memcpy(hand_cols.mapped(k), &columns[k * n], n * 4);

    std::string error;
    auto vk = facet::rt::VulkanContext::create({}, &error);
    if (!vk) return state.SkipWithError(error.c_str());
    facet::rt::SpirvModule mod;
    if (!facet::rt::compileGlsl(facet::emitGlslCompute(*setup.fn), "standard.comp", true, &mod,
                                &error))
        return state.SkipWithError(error.c_str());
    auto kernel = vk->createKernel(mod.words, &error, facet::rt::deviceRecordOf(*setup.fn));
    if (!kernel) return state.SkipWithError(error.c_str());
    facet::rt::SpirvModule storage_mod;
    if (!facet::rt::compileGlsl(withStorageInput(facet::emitGlslCompute(*setup.fn)),
                                "standard_storage.comp", true, &storage_mod, &error))
        return state.SkipWithError(error.c_str());
    auto storage =
        vk->createKernel(storage_mod.words, &error, facet::rt::deviceRecordOf(*setup.fn));
    if (!storage) return state.SkipWithError(error.c_str());
    std::vector<float> out(n * 3), storage_out(n * 3);

    std::vector<double> hd, ht, hc, fd, ft, fu, fl, sd;
    for (auto _ : state) {
        Clock::time_point t = Clock::now();
        std::memcpy(hand.mapped(0), records.data(), n * 64);
        double d = hand.dispatch();
        std::memcpy(hand_out.data(), hand.mapped(1), n * 16);
        ht.push_back(secondsSince(t));
        hd.push_back(d);
        hc.push_back(hand_cols.dispatch());

        facet::rt::RunStats stats;
        t = Clock::now();
        if (!vk->run(*kernel, s.data.data(), s.stride, out.data(), 3, n, &stats, &error))
            return state.SkipWithError(error.c_str());
        ft.push_back(secondsSince(t));
        fd.push_back(stats.gpu_ns * 1e-9);
        fu.push_back(stats.upload_ns * 1e-9);
        fl.push_back(stats.download_ns * 1e-9);
        if (!vk->run(*storage, s.data.data(), s.stride, storage_out.data(), 3, n, &stats, &error))
            return state.SkipWithError(error.c_str());
        sd.push_back(stats.gpu_ns * 1e-9);
        if (storage_out != out)
            return state.SkipWithError("the texel and storage inputs give different results");
        benchmark::DoNotOptimize(out.data());
        benchmark::DoNotOptimize(hand_out.data());
    }
    auto rate = [&](const std::vector<double>& v) { return n / median(v) * 1e-6; };
    state.counters["hand_dispatch_Msps"] = rate(hd);
    state.counters["hand_columns_dispatch_Msps"] = rate(hc);
    state.counters["hand_total_Msps"] = rate(ht);
    state.counters["facet_dispatch_Msps"] = rate(fd);
    state.counters["facet_total_Msps"] = rate(ft);
    state.counters["columns_vs_vec4_dispatch"] = rate(hc) / rate(hd);
    state.counters["facet_vs_hand_dispatch"] = rate(fd) / rate(hd);
    state.counters["facet_vs_hand_total"] = rate(ft) / rate(ht);
    state.counters["facet_storage_dispatch_Msps"] = rate(sd);
    state.counters["texel_vs_storage_dispatch"] = rate(fd) / rate(sd);
    state.counters["facet_upload_ms"] = median(fu) * 1e3;
    state.counters["facet_download_ms"] = median(fl) * 1e3;
}
BENCHMARK(BM_VulkanStandard)->Iterations(7)->UseRealTime()->Unit(benchmark::kMillisecond);

// Per iteration, on the same 4M sweep samples: the buffer path and the device sweep, with the
// reference column (facet's own float results, computed once beforehand) and without; and the
// sweep with its reference read from a storage buffer (withStorageInput), dispatch only.
void BM_VulkanSweep(benchmark::State& state) {
    const size_t n = facet::bench::sized(size_t{1} << 22);
    StandardSetup setup(16);
    const std::vector<facet::rt::ParamSpec> params = facet::rt::paramSpecs(*setup.fn);
    std::string error;
    auto vk = facet::rt::VulkanContext::create({}, &error);
    if (!vk) return state.SkipWithError(error.c_str());
    auto kernelOf = [&](const std::string& glsl) -> std::unique_ptr<facet::rt::Kernel> {
        facet::rt::SpirvModule mod;
        if (!facet::rt::compileGlsl(glsl, "standard.comp", true, &mod, &error)) return nullptr;
        return vk->createKernel(mod.words, &error, facet::rt::deviceRecordOf(*setup.fn));
    };
    auto plain = kernelOf(facet::emitGlslCompute(*setup.fn));
    auto sweep = plain ? kernelOf(facet::emitGlslSweep(*setup.fn)) : nullptr;
    auto storage_sweep =
        sweep ? kernelOf(withStorageInput(facet::emitGlslSweep(*setup.fn))) : nullptr;
    if (!storage_sweep) return state.SkipWithError(error.c_str());
    const uint64_t seed = 11;
    facet::rt::SampleSet s;
    std::vector<float> ref(n * 3), out(n * 3);
    facet::rt::generateSweepRange(params, seed, 0, n, &s);
    if (!vk->run(*plain, s.data.data(), s.stride, ref.data(), 3, n, nullptr, &error))
        return state.SkipWithError(error.c_str());

    std::vector<double> buf_ref, dev_ref, buf_alone, dev_alone, dev_gpu, plain_gpu, dev_up,
        dev_gpu_alone, storage_gpu, storage_gpu_alone;
    for (auto _ : state) {
        for (const bool with_ref : {true, false}) {
            const float* r = with_ref ? ref.data() : nullptr;
            facet::rt::RunStats stats;
            Clock::time_point t = Clock::now();
            facet::rt::generateSweepRange(params, seed, 0, n, &s);
            if (!vk->run(*plain, s.data.data(), s.stride, out.data(), 3, n, &stats, &error))
                return state.SkipWithError(error.c_str());
            const facet::rt::SweepStats host = facet::rt::reduceSweep(out.data(), r, 0, n, 1e-6f);
            (with_ref ? buf_ref : buf_alone).push_back(secondsSince(t));
            if (with_ref) plain_gpu.push_back(stats.gpu_ns * 1e-9);

            facet::rt::SweepRequest req;
            req.seed = seed;
            req.count = n;
            req.reference = r;
            req.floor = 1e-6f;
            facet::rt::SweepStats dev;
            t = Clock::now();
            if (!vk->sweep(*sweep, req, &dev, &stats, &error))
                return state.SkipWithError(error.c_str());
            (with_ref ? dev_ref : dev_alone).push_back(secondsSince(t));
            if (with_ref) dev_gpu.push_back(stats.gpu_ns * 1e-9);
            if (with_ref)
                dev_up.push_back(stats.upload_ns * 1e-9);
            else
                dev_gpu_alone.push_back(stats.gpu_ns * 1e-9);
            facet::rt::SweepStats dev_storage;
            if (!vk->sweep(*storage_sweep, req, &dev_storage, &stats, &error))
                return state.SkipWithError(error.c_str());
            (with_ref ? storage_gpu : storage_gpu_alone).push_back(stats.gpu_ns * 1e-9);
            for (const facet::rt::SweepStats& d : {dev, dev_storage})
                if (d.count != host.count || d.worst_index != host.worst_index ||
                    d.max_error != host.max_error || d.nan != host.nan)
                    return state.SkipWithError("the device sweep and the buffer path disagree");
        }
    }
    auto rate = [&](const std::vector<double>& v) { return n / median(v) * 1e-6; };
    state.counters["buffer_path_Msps"] = rate(buf_ref);
    state.counters["sweep_Msps"] = rate(dev_ref);
    state.counters["buffer_path_alone_Msps"] = rate(buf_alone);
    state.counters["sweep_alone_Msps"] = rate(dev_alone);
    state.counters["sweep_vs_buffer_path"] = rate(dev_ref) / rate(buf_ref);
    state.counters["sweep_vs_buffer_path_alone"] = rate(dev_alone) / rate(buf_alone);
    // The shader's own cost of generating and reducing: its dispatch against the plain one's.
    state.counters["sweep_vs_plain_dispatch"] = rate(dev_gpu) / rate(plain_gpu);
    state.counters["sweep_upload_ms"] = median(dev_up) * 1e3;
    state.counters["sweep_dispatch_ms"] = median(dev_gpu) * 1e3;
    state.counters["sweep_alone_dispatch_ms"] = median(dev_gpu_alone) * 1e3;
    // The same sweep reading its reference column from a storage buffer (withStorageInput).
    state.counters["sweep_storage_dispatch_ms"] = median(storage_gpu) * 1e3;
    state.counters["sweep_storage_alone_dispatch_ms"] = median(storage_gpu_alone) * 1e3;
}
BENCHMARK(BM_VulkanSweep)->Iterations(5)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
