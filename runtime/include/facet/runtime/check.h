// `facet check` and `facet eval` as a library: one model run on Vulkan, on the CPU (float)
// and as the double reference, compared value by value.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "facet/driver.h"
#include "facet/ir.h"
#include "facet/runtime/accuracy.h"
#include "facet/runtime/backend.h"
#include "facet/runtime/cpu.h"
#include "facet/runtime/judge.h"
#include "facet/runtime/samples.h"
#include "facet/runtime/vulkan.h"

namespace facet::rt {

struct CheckOptions {
    size_t count = 1 << 20;  // generated samples per model
    uint64_t seed = 1;
    SampleStream sample_stream = kDefaultSampleStream;  // of the generated samples (samples.h)
    std::string samples_csv;                            // instead of generated samples
    CsvOptions csv;                                     // how strictly samples_csv is checked
    VulkanOptions vulkan;
    bool use_vulkan = true;
    std::string cache_dir;  // for compiled user files ("" = defaultCacheDir())
    /// Test hook (tests/check/trust_test.cpp), unset everywhere else: called in check() with
    /// each backend's values ("vulkan", "cpu", "reference"; count * 3) before they are
    /// compared, so a test can inject an error of a chosen size and see the pair reject it.
    std::function<void(const std::string& backend, std::vector<double>* values)> test_perturb;
    // Samples generated, run, bounded and compared per chunk: memory is independent of count
    // (above kKeptStreamSamples, samples.h). 2^18: on this project's machines a process's
    // first touch of fresh memory costs about 3 ns a byte (a million-sample chunk's 500 MB was
    // a second of a check's 6), and 2^18's 260 MB took 11 % off `facet check --count 1000000`.
    size_t chunk = 1 << 18;
    // Up to this many generated samples every chunk's records are kept for the next model
    // with the same parameters, above it only the last chunk's.
    size_t kept_samples = kKeptStreamSamples;
    /// Threads of the CPU float and reference runs (0: every core). The values do not depend
    /// on it.
    unsigned cpu_threads = 0;
    // The bounds by the IR interpreter (the oracle, record by record) instead of their compiled
    // form: the same values, far slower (`facet check --interpreted-bounds`).
    bool interpreted_bounds = false;
    /// A float-vs-reference pair whose float backend gave, in every chunk so far, the same
    /// doubles with the same bounds as the first such pair's takes that pair's figures instead
    /// of comparing them again (ModelCheck::shared_pairs); false compares every pair (the
    /// oracle). The report is the same either way.
    bool share_equal_pairs = true;
    /// Each float backend against the exact reference on a bounded subset (accuracy.h); a
    /// model fails on an avoidable error above accuracy.fail_above.
    AccuracyOptions accuracy;
};

/// Timings of one model's check, in seconds.
struct CheckTimes {
    double glslang = 0, pipeline = 0, samples = 0, vulkan_gpu = 0, bounds = 0, compare = 0;
    double accuracy = 0;  // the exact reference's subset: its samples, runs and judgement
    double run[kBackendCount] = {};  // per Backend: running it (Vulkan: upload and download too)
};

struct ModelCheck {
    std::string name;
    std::string kind;  // model / material
    size_t samples = 0;
    bool transcendental = false;
    size_t spirv_unoptimized = 0, spirv_optimized = 0;
    std::vector<Backend> backends;     // those that ran, in Backend order
    std::vector<PairReport> pairs;     // every pair of them compared, in checkPairs order
    std::vector<std::string> columns;  // the sample record's column names (worst samples' inputs)
    AccuracyReport accuracy;           // against the exact reference (ran: false if disabled)
    CheckTimes times;
    /// The reference's values were the error analysis's (Checker::crossCheckReference agreed on
    /// every chunk); false where its own code ran over every sample.
    bool reference_from_analysis = false;
    /// The pairs whose figures were another pair's over the whole stream
    /// (CheckOptions::share_equal_pairs): lavapipe's and the CPU's doubles and bounds were the
    /// same bits, so cpu-reference holds vulkan-reference's figures under its own names.
    size_t shared_pairs = 0;
    bool ran(Backend b) const;
    /// The comparison of a with b; null if it did not run.
    const PairReport* pair(Backend a, Backend b) const;
    bool pass() const;  // every pair within tolerance, and no avoidable error above the limit
};

/// A pair of backends `facet check` compares: each two float backends (their results differ by
/// their transcendentals only), then each float backend against the reference; in Backend order.
struct CheckPair {
    Backend a, b;
};
std::vector<CheckPair> checkPairs(const std::vector<Backend>& ran);

/// What the float and double variants of every function of a unit are, and where the CPU
/// code of the unit lives.
struct UnitCode {
    Unit unit;
    std::vector<Function> f32, f64;  // models and materials (and terms, if asked for)
    const CpuLibrary* cpu = nullptr;
    std::unique_ptr<CpuLibrary> owned;  // a compiled user file
    CompiledBounds bounds;              // the running error analysis, compiled (cpp-bounds)
    CpuCompileInfo compile;
};

/// Lowers units and finds or builds their CPU code: the built-in library for the standard
/// library, else one compiled (cached) shared object for all of `units` (a user's file and its
/// imports: one generated C++ source, one cache entry). With `only`, just the model or material
/// of that name is lowered and compiled (its terms are inlined in it); with `with_terms`, the
/// terms too (just the term `only`, if given). The functions keep the units' order. The CPU
/// code is compiled for `arch`; the standard library is compiled like a user's file when `arch`
/// is not the built-in library's (builtinCpuArch). out->compile.command is the compile command
/// or, for the built-in library, its flags.
bool prepareUnits(const std::vector<Unit>& units, bool builtin, const std::string& cache_dir,
                  UnitCode* out, std::string* error, bool with_terms = false,
                  const std::string& only = "", CpuArch arch = defaultCpuArch());
/// Compiles the CPU code (and the running error analysis) of functions lowered elsewhere:
/// out->unit names the unit, out->f32 and out->f64 hold its optimized functions (a scene's
/// variants, runtime/scene.h); the same cached shared object prepareUnits builds for a file.
/// Without `with_bounds` the running error analysis is left out (Checker::eval alone needs
/// none; Checker::check does).
bool compileUnitCode(UnitCode* out, const std::string& cache_dir, std::string* error,
                     CpuArch arch = defaultCpuArch(), bool with_bounds = true);
/// prepareUnits of one unit.
bool prepareUnit(const Unit& u, bool builtin, const std::string& cache_dir, UnitCode* out,
                 std::string* error, bool with_terms = false);

/// A function's parameters (its IrParams), for the sample generator and CSV reader.
std::vector<ParamSpec> paramSpecs(const Function& fn);
/// The record of fn's compute harness (emitGlslCompute) on the device, for createKernel: it
/// leaves out T where fn does not read it (RecordLayout::deviceGapFloats).
KernelRecord deviceRecordOf(const Function& fn);
/// fn's sweep kernel (emitGlslSweep, for VulkanContext::sweep; with `records`, the kernel that
/// writes the stream's records instead), compiled and created on `vk`. Null with *error.
std::unique_ptr<Kernel> createSweepKernel(VulkanContext& vk, const Function& fn, std::string* error,
                                          bool records = false);
/// True if the function reads T (an anisotropic model).
bool needsTangent(const Function& fn);

/// The per-value tolerances of one pair over records [0, n) of a bounds batch (BoundsBatch of
/// the float backends' tables): `ta` is the pair's float backend's table, `tb` the other float
/// backend's (-1 when the pair's b is the reference). Against the reference: twice a's bound;
/// two float backends: twice the sum of both bounds if `transcendental`, else 0 (identical
/// floats required). `allowed` and `unstable` take n * 3 values. What `facet check` compares
/// with (and `facet render`'s difference images).
void pairTolerances(const BoundsBatch& bounds, size_t n, size_t ta, int tb, bool transcendental,
                    double* allowed, uint8_t* unstable);
/// The transcendental error table of a float backend (throws for the reference).
const UlpTable& backendUlps(Backend b);

class Checker {
  public:
    /// check() runs the reference backend's own code on one sample in this many
    /// (crossCheckReference); its values are the error analysis's.
    static constexpr size_t kReferenceCrossCheckStride = 16;
    /// Opens Vulkan unless options.use_vulkan is false. Null with *error when it cannot.
    static std::unique_ptr<Checker> create(const CheckOptions& options, std::string* error);
    ~Checker();

    /// Checks one function (index into code.f32) of a prepared unit on every backend that is
    /// available, chunk by chunk.
    bool check(const UnitCode& code, size_t index, ModelCheck* out, std::string* error);

    /// Compiles the compute shader of every function of `code` to SPIR-V (validated and
    /// optimized) on every core at once (spirvCompileThreads), for check() to take instead of
    /// compiling its function's alone: what `facet check` does before it checks a unit's
    /// functions one by one. check() compiles what is not there or whose GLSL differs, and
    /// reports a failure to compile as it does without this; the modules are the same.
    void compileShaders(const UnitCode& code);

    /// The samples check() generates from here on: `count`, in chunks of `chunk` (0: 1), as
    /// CheckOptions::count and ::chunk say at create(). For a second study with other counts on
    /// the same Vulkan device (`facet lab`'s accuracy stage) without opening it again.
    void setCount(size_t count, size_t chunk);

    /// Evaluates one function on `samples` with one backend.
    bool eval(const UnitCode& code, size_t index, const SampleSet& samples, Backend backend,
              std::vector<double>* out, std::string* error);
    /// The same by the backend's name (backendName); an error for an unknown name.
    bool eval(const UnitCode& code, size_t index, const SampleSet& samples,
              const std::string& backend, std::vector<double>* out, std::string* error);

    /// True if the backend can run here (Vulkan: only when it was opened).
    bool available(Backend b) const;
    const VulkanContext* vulkan() const { return vk_.get(); }
    const CheckOptions& options() const { return opts_; }
    VulkanContext* vulkan() { return vk_.get(); }
    double vulkanStartSeconds() const { return vk_start_s_; }

  private:
    struct Prepared;
    struct Scratch;  // a chunk's buffers, kept from chunk to chunk and model to model
    Checker();
    bool prepare(Backend b, const UnitCode& code, size_t index, Prepared* p, ModelCheck* info,
                 std::string* error);
    bool run(Backend b, const Prepared& p, const SampleSet& s, std::vector<double>* out,
             ModelCheck* info, std::string* error);
    /// check() takes the reference backend's values from the running error analysis, which
    /// evaluates the same double IR with the same operations in the same order (its value
    /// column, `analysis`); the emitted reference code runs on every
    /// kReferenceCrossCheckStride-th sample of the chunk `s`, and *agrees says whether it gave
    /// the same doubles bit for bit (any NaN as any NaN). Where not, check() runs it over the
    /// whole chunk and compares its own values, as without this shortcut.
    bool crossCheckReference(const Prepared& p, const SampleSet& s,
                             const std::vector<double>& analysis, bool* agrees, ModelCheck* info,
                             std::string* error);
    CheckOptions opts_;
    std::unique_ptr<VulkanContext> vk_;
    double vk_start_s_ = 0;
    std::unique_ptr<Scratch> scratch_;
};

/// The per-model table `facet check` prints.
std::string formatCheckTable(const std::vector<ModelCheck>& checks);
/// The accuracy table `facet check` prints after formatCheckTable (accuracyMarkdown's rows).
std::string formatAccuracyTable(const std::vector<ModelCheck>& checks);
/// The worst samples of failing comparisons, with their inputs (a reproducible CSV row).
std::string formatWorstSamples(const ModelCheck& c);
/// An SVG chart: per model, the float backends' error against the reference, and the
/// lavapipe–CPU distance.
std::string checkChartSvg(const std::vector<ModelCheck>& checks);
/// Where the samples came from: "generated, stream v2, seed 1" or "from FILE".
std::string sampleSourceText(const CheckOptions& options);
/// The JSON report.
std::string checkReportJson(const std::vector<ModelCheck>& checks, const Checker& checker,
                            const std::string& cpu_command);

}  // namespace facet::rt
