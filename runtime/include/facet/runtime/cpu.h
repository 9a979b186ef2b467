// The CPU runner: models compiled from emitted C++ (linked in for the standard library, or
// compiled into a cached shared object and loaded for a user's file), run over sample sets.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "facet/runtime/samples.h"
#include "facet_abi.h"

namespace facet::rt {

struct CpuModel {
    std::string name;
    std::string kind;  // "model" or "material"
    uint32_t record_floats = 0;
    FacetBatchF32 f32 = nullptr;
    FacetBatchF64 f64 = nullptr;
    FacetRecordsF32 f32_records = nullptr;
    FacetRecordsF64 f64_records = nullptr;
};

/// The vector ISA the CPU backend compiles for: the host's (-march=native) or the compiler's
/// default target (portable: x86-64 baseline on x86).
enum class CpuArch { Native, Portable };
/// "native" or "portable".
const char* cpuArchName(CpuArch a);
/// Parses "native" or "portable".
bool parseCpuArch(const std::string& name, CpuArch* out);
/// $FACET_CPU_ARCH when it names one ("native", "portable"), else builtinCpuArch().
CpuArch defaultCpuArch();
/// The ISA the built-in standard library was compiled for (CMake's FACET_CPU_ARCH), and its
/// compile flags.
CpuArch builtinCpuArch();
std::string builtinCpuFlags();

/// A set of compiled models: one unit's ABI table.
class CpuLibrary {
  public:
    /// The standard library, compiled at build time and linked in.
    static const CpuLibrary& builtin();
    /// Loads a shared object and its unit's table (the function `symbol`, facet::abiSymbol).
    /// Null with *error on failure.
    static std::unique_ptr<CpuLibrary> load(const std::string& so_path, const std::string& symbol,
                                            std::string* error);
    ~CpuLibrary();
    CpuLibrary(const CpuLibrary&) = delete;
    CpuLibrary& operator=(const CpuLibrary&) = delete;

    const CpuModel* find(const std::string& name) const;
    const std::vector<CpuModel>& models() const { return models_; }
    /// Another symbol of the loaded shared object (null for the built-in library, or if absent).
    void* symbol(const std::string& name) const;

  private:
    CpuLibrary() = default;
    void* handle_ = nullptr;
    std::vector<CpuModel> models_;
};

/// What to compile: the files of one unit as `facet emit` writes them (cpp/<unit>.h,
/// cpp-double/<unit>_double.h, cpp/<unit>_abi.cpp), by relative path.
struct CpuSources {
    std::string unit;
    std::string symbol;  // of the ABI table (facet::abiSymbol(unit))
    std::vector<std::pair<std::string, std::string>> files;
};

struct CpuCompileInfo {
    bool cache_hit = false;
    double seconds = 0;  // compile time (0 on a cache hit)
    std::string so_path;
    std::string command;  // the compiler command line
};

/// The compiler command the CPU runner uses, without file names. The flags are part of the
/// agreement contract: -ffp-contract=off (GCC contracts a*b+c into FMA by default, lavapipe never
/// fuses), -fno-math-errno (lets loops with sqrt vectorize; results unchanged), no -ffast-math.
/// -O3 so that GCC vectorizes the kernels, -march=native for the host's vector ISA unless `arch`
/// is portable, and -fno-trapping-math (no value changes: it lets GCC compute a value before the
/// horizon rule's select, so the loop vectorizes without masked operations). Vector sqrt and
/// division are correctly rounded: vectorizing changes no bit.
std::string cpuCompileCommand(CpuArch arch = defaultCpuArch());
/// What distinguishes this host's -march=native: a hash of /proc/cpuinfo's model name and flags
/// (part of a native library's cache key, so a cache shared between machines never maps code
/// for another CPU). Empty where unknown.
std::string hostCpuFingerprint();

/// The cache folder: $FACET_CACHE, else $XDG_CACHE_HOME/facet, else ~/.cache/facet.
std::string defaultCacheDir();

/// Compiles `src` into a shared object under `cache_dir`, named by a hash of the sources and
/// the command (so a hit needs no compiler), and loads it. Null with *error on failure.
/// The entry <cache_dir>/<hash>/ is built in a temporary folder and renamed into place, under an
/// flock on <cache_dir>/<hash>.lock (a concurrent process waits, then uses the entry); a hit is
/// verified against the manifest written with it (size and content hash of the shared object)
/// before dlopen, and a damaged entry is reported on stderr ("facet: warning: ...") and rebuilt.
/// The compiler runs in its own process group, killed when this process dies; temporaries of a
/// killed run are removed by the next compile into the same cache.
/// The key is the sources, the command and, for native code, hostCpuFingerprint().
std::unique_ptr<CpuLibrary> compileCpuLibrary(const CpuSources& src, const std::string& cache_dir,
                                              CpuCompileInfo* info, std::string* error,
                                              CpuArch arch = defaultCpuArch());

/// Threads the runners use for `threads` requested: 0 means every core
/// (std::thread::hardware_concurrency).
unsigned cpuThreads(unsigned threads);

/// Runs the float variant over every sample; `out` gets count * 3 values (r, g, b). The records
/// are read in place (each block of FACET_ABI_BLOCK transposed in cache by the compiled code)
/// on `threads` threads (0: every core), split by sample index at block boundaries: the result
/// is the same bits for every thread count.
void runCpuF32(const CpuModel& m, const SampleSet& s, std::vector<float>* out,
               unsigned threads = 0);
/// Runs the double reference on the same (float) inputs; `out` gets count * 3 values.
void runCpuF64(const CpuModel& m, const SampleSet& s, std::vector<double>* out,
               unsigned threads = 0);
/// The float variant over columns (structure of arrays: m.record_floats input columns, three
/// output columns of `count`), split over threads likewise.
void runCpuColumnsF32(const CpuModel& m, size_t count, const float* const* in, float* const* out,
                      unsigned threads = 0);

}  // namespace facet::rt
