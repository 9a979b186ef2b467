// `facet check` and `facet eval` as a library: one model run on Vulkan, on the CPU (float)
// and as the double reference, compared value by value.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "facet/driver.h"
#include "facet/ir.h"
#include "facet/runtime/cpu.h"
#include "facet/runtime/judge.h"
#include "facet/runtime/samples.h"
#include "facet/runtime/vulkan.h"

namespace facet::rt {

struct CheckOptions {
    size_t count = 1 << 20;  // generated samples per model
    uint64_t seed = 1;
    std::string samples_csv;  // instead of generated samples
    CsvOptions csv;           // how strictly samples_csv is checked
    VulkanOptions vulkan;
    bool use_vulkan = true;
    std::string cache_dir;  // for compiled user files ("" = defaultCacheDir())
    /// Test hook (tests/check/trust_test.cpp), unset everywhere else: called in check() with
    /// each backend's values ("vulkan", "cpu", "reference"; count * 3) before they are
    /// compared, so a test can inject an error of a chosen size and see the pair reject it.
    std::function<void(const std::string& backend, std::vector<double>* values)> test_perturb;
};

/// Timings of one model's check, in seconds.
struct CheckTimes {
    double glslang = 0, pipeline = 0, samples = 0, vulkan_run = 0, vulkan_gpu = 0, cpu_run = 0,
           reference_run = 0, bounds = 0;
};

struct ModelCheck {
    std::string name;
    std::string kind;  // model / material
    size_t samples = 0;
    bool transcendental = false;
    size_t spirv_unoptimized = 0, spirv_optimized = 0;
    PairReport vulkan_cpu, cpu_reference, vulkan_reference;
    bool has_vulkan = false;
    CheckTimes times;
    SampleSet sample_set;  // kept to name the worst samples' inputs
    bool pass() const {
        return cpu_reference.pass() &&
               (!has_vulkan || (vulkan_cpu.pass() && vulkan_reference.pass()));
    }
};

/// What the float and double variants of every function of a unit are, and where the CPU
/// code of the unit lives.
struct UnitCode {
    Unit unit;
    std::vector<Function> f32, f64;  // models and materials (and terms, if asked for)
    const CpuLibrary* cpu = nullptr;
    std::unique_ptr<CpuLibrary> owned;  // a compiled user file
    CpuCompileInfo compile;
};

/// Lowers a unit and finds or builds its CPU code: the built-in library for the standard
/// library, a compiled (cached) shared object otherwise.
bool prepareUnit(const Unit& u, bool builtin, const std::string& cache_dir, UnitCode* out,
                 std::string* error, bool with_terms = false);

/// A function's parameters (its IrParams), for the sample generator and CSV reader.
std::vector<ParamSpec> paramSpecs(const Function& fn);
/// True if the function reads T (an anisotropic model).
bool needsTangent(const Function& fn);

class Checker {
  public:
    /// Opens Vulkan unless options.use_vulkan is false. Null with *error when it cannot.
    static std::unique_ptr<Checker> create(const CheckOptions& options, std::string* error);
    ~Checker();

    /// Checks one function (index into code.f32) of a prepared unit.
    bool check(const UnitCode& code, size_t index, ModelCheck* out, std::string* error);

    /// Evaluates one function on `samples` with one backend ("vulkan", "cpu", "reference").
    bool eval(const UnitCode& code, size_t index, const SampleSet& samples,
              const std::string& backend, std::vector<double>* out, std::string* error);

    const VulkanContext* vulkan() const { return vk_.get(); }
    double vulkanStartSeconds() const { return vk_start_s_; }

  private:
    Checker() = default;
    bool runVulkan(const Function& fn, const SampleSet& s, std::vector<float>* out,
                   ModelCheck* info, std::string* error);
    CheckOptions opts_;
    std::unique_ptr<VulkanContext> vk_;
    double vk_start_s_ = 0;
};

/// The per-model table `facet check` prints.
std::string formatCheckTable(const std::vector<ModelCheck>& checks);
/// The worst samples of failing comparisons, with their inputs (a reproducible CSV row).
std::string formatWorstSamples(const ModelCheck& c);
/// An SVG chart: per model, the float backends' error against the reference, and the
/// lavapipe–CPU distance.
std::string checkChartSvg(const std::vector<ModelCheck>& checks);
/// The JSON report.
std::string checkReportJson(const std::vector<ModelCheck>& checks, const Checker& checker,
                            const std::string& cpu_command);

}  // namespace facet::rt
