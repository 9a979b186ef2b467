#include "facet/runtime/check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "facet/emit.h"
#include "facet/runtime/parts.h"
#include "facet/runtime/spirv.h"
#include "facet/target.h"

namespace facet::rt {

namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

// The backends' registration: each float backend's transcendental error table and what its
// tolerance against the reference is, in words. (Its runner is its case in Checker::prepare and
// Checker::run; its name is in backend.h.)
struct Registration {
    Backend id;
    const UlpTable& (*ulps)();  // null for the reference
    const char* reference_words;
};
const Registration kRegistry[] = {
    {Backend::Vulkan, lavapipeUlps,
     "2 x first-order running error bound with lavapipe's transcendental ulps"},
    {Backend::Cpu, glibcUlps,
     "2 x first-order running error bound of the float evaluation (half an ulp per + - * / "
     "sqrt, table ulps per transcendental, constants' float representation error)"},
    {Backend::Reference, nullptr, nullptr},
};
static_assert(sizeof kRegistry / sizeof kRegistry[0] == kBackendCount,
              "every Backend needs a registration");

const Registration& registration(Backend b) {
    return kRegistry[static_cast<size_t>(b)];
}

}  // namespace

bool ModelCheck::ran(Backend b) const {
    return std::find(backends.begin(), backends.end(), b) != backends.end();
}

const PairReport* ModelCheck::pair(Backend a, Backend b) const {
    for (const PairReport& p : pairs)
        if (p.a == a && p.b == b) return &p;
    return nullptr;
}

bool ModelCheck::pass() const {
    for (const PairReport& p : pairs)
        if (!p.pass()) return false;
    return !accuracy.fails();
}

std::vector<CheckPair> checkPairs(const std::vector<Backend>& ran) {
    std::vector<CheckPair> out;
    for (size_t i = 0; i < ran.size(); ++i)
        for (size_t j = i + 1; j < ran.size(); ++j)
            if (backendInfo(ran[i]).is_float && backendInfo(ran[j]).is_float)
                out.push_back({ran[i], ran[j]});
    for (Backend f : ran)
        for (Backend r : ran)
            if (backendInfo(f).is_float && !backendInfo(r).is_float) out.push_back({f, r});
    return out;
}

KernelRecord deviceRecordOf(const Function& fn) {
    return {RecordLayout::kT, RecordLayout::of(fn).deviceGapFloats()};
}

std::unique_ptr<Kernel> createSweepKernel(VulkanContext& vk, const Function& fn, std::string* error,
                                          bool records) {
    SpirvModule mod;
    if (!compileJob(sweepShaderJob(fn, records), &mod, error)) return nullptr;
    return vk.createKernel(mod.words, error);
}

std::vector<ParamSpec> paramSpecs(const Function& fn) {
    return fn.params;
}

bool needsTangent(const Function& fn) {
    return RecordLayout::of(fn).reads_tangent;
}

bool prepareUnits(const std::vector<Unit>& units, bool builtin, const std::string& cache_dir,
                  UnitCode* out, std::string* error, bool with_terms, const std::string& only,
                  CpuArch arch) {
    out->unit = Unit{units.empty() ? std::string("facet_unit") : units[0].name, {}, {}, {}};
    auto wanted = [&](const std::string& name) { return only.empty() || name == only; };
    std::vector<Unit> kept;  // each unit with only what is wanted
    for (const Unit& u : units) {
        Unit k{u.name, {}, {}, {}};
        for (const TermDecl* t : u.terms)
            if (with_terms && wanted(t->name)) k.terms.push_back(t);
        for (const ModelDecl* m : u.models)
            if (wanted(m->name)) k.models.push_back(m);
        for (const MaterialDecl* m : u.materials)
            if (wanted(m->name)) k.materials.push_back(m);
        out->unit.terms.insert(out->unit.terms.end(), k.terms.begin(), k.terms.end());
        out->unit.models.insert(out->unit.models.end(), k.models.begin(), k.models.end());
        out->unit.materials.insert(out->unit.materials.end(), k.materials.begin(),
                                   k.materials.end());
        kept.push_back(std::move(k));
    }
    // Unit by unit, in each terms (and G terms' visibility forms), models, materials.
    for (Precision prec : {Precision::F32, Precision::F64}) {
        std::vector<Function>& fns = prec == Precision::F32 ? out->f32 : out->f64;
        for (const Unit& u : kept)
            for (Function& fn : functionsOf(u, prec)) fns.push_back(std::move(fn));
    }
    if (builtin && arch == builtinCpuArch()) {
        out->cpu = &CpuLibrary::builtin();
        out->compile.cache_hit = true;
        out->compile.command = "built in: " + builtinCpuFlags();
        out->bounds = CompiledBounds::builtin();
        return true;
    }
    if (out->f32.empty()) return true;  // nothing to compile (no such model)
    return compileUnitCode(out, cache_dir, error, arch);
}

bool compileUnitCode(UnitCode* out, const std::string& cache_dir, std::string* error, CpuArch arch,
                     bool with_bounds) {
    // One C++ source for everything lowered: only the functions checked (each is self-contained,
    // its terms inlined), whatever file they came from.
    const std::string& name = out->unit.name;
    CpuSources src;
    src.unit = name;
    src.symbol = abiSymbol(name);
    const std::string bounds_file = "cpp-bounds/" + name + "_bounds.cpp";
    UnitFunctions lowered(out->unit, out->f32, out->f64);
    EmitOptions targets{{"cpp", "cpp-double"}};
    if (with_bounds) targets.targets.push_back("cpp-bounds");
    for (OutputFile& f : emitFunctions(lowered, targets)) {
        // The CPU runner compiles the ABI source alone: the bounds go into the same object.
        if (with_bounds && f.path == "cpp/" + name + "_abi.cpp")
            f.contents +=
                "\n// The unit's running error analysis (cpp-bounds), in the same library.\n"
                "#include \"../" +
                bounds_file + "\"\n";
        src.files.push_back({f.path, f.contents});
    }
    out->owned = compileCpuLibrary(src, cache_dir.empty() ? defaultCacheDir() : cache_dir,
                                   &out->compile, error, arch);
    out->cpu = out->owned.get();
    if (!out->cpu) return false;
    using TableFn = const FacetBoundsEntry* (*)(std::size_t*);
    if (auto fn = reinterpret_cast<TableFn>(out->cpu->symbol(boundsSymbol(name)))) {
        size_t n = 0;
        const FacetBoundsEntry* t = fn(&n);
        out->bounds = CompiledBounds(t, n);
    }
    return true;
}

bool prepareUnit(const Unit& u, bool builtin, const std::string& cache_dir, UnitCode* out,
                 std::string* error, bool with_terms) {
    return prepareUnits({u}, builtin, cache_dir, out, error, with_terms);
}

void Checker::setCount(size_t count, size_t chunk) {
    opts_.count = count;
    opts_.chunk = chunk == 0 ? 1 : chunk;
}

std::unique_ptr<Checker> Checker::create(const CheckOptions& options, std::string* error) {
    std::unique_ptr<Checker> c(new Checker());
    c->opts_ = options;
    c->setCount(options.count, options.chunk);
    if (options.use_vulkan) {
        double t0 = now();
        c->vk_ = VulkanContext::create(options.vulkan, error);
        c->vk_start_s_ = now() - t0;
        if (!c->vk_) return nullptr;
    }
    return c;
}

// Whether two parameter lists give the same generated stream: generateSampleRange reads a
// parameter's type, range and default, never its name, doc or role.
bool sameStream(const std::vector<ParamSpec>& a, const std::vector<ParamSpec>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        const ParamSpec &x = a[i], &y = b[i];
        if (x.type != y.type || x.has_range != y.has_range ||
            std::memcmp(&x.lo, &y.lo, sizeof x.lo) != 0 ||
            std::memcmp(&x.hi, &y.hi, sizeof x.hi) != 0 ||
            std::memcmp(x.default_value, y.default_value, sizeof x.default_value) != 0)
            return false;
    }
    return true;
}

/// The buffers of one chunk, reused by the next chunk and the next model: a fresh buffer of
/// a million samples costs more in page faults than the stage that fills it.
struct Checker::Scratch {
    SampleSet samples;  // a user's file's chunk
    // The generated stream's chunks and what they hold (none before the first model), so that
    // the next model with the same parameters reuses them: the library's 32 models and materials
    // have 13 distinct parameter lists (the materials none at all). Up to
    // CheckOptions::kept_samples samples every chunk is kept (a slot each), beyond it one slot
    // holds the last; the other buffers are a chunk's.
    struct {
        std::vector<ParamSpec> specs;
        size_t total = 0, chunk = 0;
        uint64_t seed = 0;
        std::vector<SampleSet> slots;
        std::vector<size_t> holds;  // per slot, the chunk it holds (SIZE_MAX: none)
    } stream;
    std::vector<double> values[kBackendCount];
    std::vector<float> floats;
    BoundsBatch bounds;
    SampleSet reference_subset;  // the reference backend's cross-check (crossCheckReference)
    std::vector<double> reference_values;
    std::vector<std::vector<double>> allowed;
    std::vector<std::vector<uint8_t>> unstable;
    std::vector<GlslJob> shaders;  // compileShaders's, by function index
};

Checker::Checker() : scratch_(new Scratch()) {}

Checker::~Checker() = default;

bool Checker::available(Backend b) const {
    return b != Backend::Vulkan || vk_ != nullptr;
}

/// One function made ready to run on one backend.
struct Checker::Prepared {
    const CpuModel* cpu = nullptr;
    std::unique_ptr<Kernel> kernel;
};

bool Checker::prepare(Backend b, const UnitCode& code, size_t index, Prepared* p, ModelCheck* info,
                      std::string* error) {
    const Function& fn = code.f32[index];
    switch (b) {
        case Backend::Vulkan: {
            if (!vk_) return *error = "Vulkan is not open", false;
            double t0 = now();
            SpirvModule mod;
            const GlslJob want = computeShaderJob(fn);
            const std::vector<GlslJob>& pre = scratch_->shaders;
            double compiled_s = 0;
            if (index < pre.size() && pre[index].error.empty() && pre[index].name == want.name &&
                pre[index].source == want.source) {
                mod = pre[index].module;  // compiled by compileShaders, with its share of time
                compiled_s = pre[index].seconds;
            } else if (!compileGlsl(want.source, want.name, true, &mod, error)) {
                return false;
            }
            double tk = now();
            t0 -= compiled_s;
            p->kernel = vk_->createKernel(mod.words, error, deviceRecordOf(fn));
            if (!p->kernel) return false;
            if (info) {
                info->spirv_unoptimized = mod.instructions_unoptimized;
                info->spirv_optimized = mod.instructions;
                info->times.glslang += tk - t0;
                info->times.pipeline += now() - tk;
            }
            return true;
        }
        case Backend::Cpu:
        case Backend::Reference:
            p->cpu = code.cpu->find(fn.name);
            if (!p->cpu) *error = "no compiled CPU code for '" + fn.name + "'";
            return p->cpu != nullptr;
    }
    return *error = "unknown backend", false;
}

void Checker::compileShaders(const UnitCode& code) {
    std::vector<GlslJob>& jobs = scratch_->shaders;
    jobs.clear();
    if (!vk_) return;
    for (const Function& fn : code.f32) jobs.push_back(computeShaderJob(fn));
    const double t0 = now();
    compileGlslAll(&jobs, spirvCompileThreads());
    // Each function's share of the wall time, by its own compile time.
    const double wall = now() - t0;
    double own = 0;
    for (const GlslJob& j : jobs) own += j.seconds;
    for (GlslJob& j : jobs) j.seconds = own > 0 ? wall * j.seconds / own : 0;
}

bool Checker::run(Backend b, const Prepared& p, const SampleSet& s, std::vector<double>* out,
                  ModelCheck* info, std::string* error) {
    double t0 = now();
    switch (b) {
        case Backend::Vulkan: {
            std::vector<float>& f = scratch_->floats;
            f.resize(s.count() * 3);
            RunStats stats;
            if (!vk_->run(*p.kernel, s.data.data(), s.stride, f.data(), 3, s.count(), &stats,
                          error))
                return false;
            out->assign(f.begin(), f.end());
            if (info) info->times.vulkan_gpu += stats.gpu_ns * 1e-9;
            break;
        }
        case Backend::Cpu: {
            std::vector<float>& f = scratch_->floats;
            runCpuF32(*p.cpu, s, &f, opts_.cpu_threads);
            out->assign(f.begin(), f.end());
            break;
        }
        case Backend::Reference:
            runCpuF64(*p.cpu, s, out, opts_.cpu_threads);
            break;
    }
    if (info) info->times.run[static_cast<size_t>(b)] += now() - t0;
    return true;
}

bool Checker::crossCheckReference(const Prepared& p, const SampleSet& s,
                                  const std::vector<double>& analysis, bool* agrees,
                                  ModelCheck* info, std::string* error) {
    // Every kReferenceCrossCheckStride-th sample of the chunk (of every region alike: a region
    // is a run of many samples).
    SampleSet& sub = scratch_->reference_subset;
    sub.stride = s.stride;
    sub.data.clear();
    for (size_t i = 0; i < s.count(); i += kReferenceCrossCheckStride)
        sub.data.insert(sub.data.end(), s.record(i), s.record(i) + s.stride);
    std::vector<double>& got = scratch_->reference_values;
    if (!run(Backend::Reference, p, sub, &got, info, error)) return false;
    *agrees = true;
    for (size_t j = 0; j < sub.count() && *agrees; ++j)
        for (size_t c = 0; c < 3; ++c) {
            const double x = got[j * 3 + c], y = analysis[j * kReferenceCrossCheckStride * 3 + c];
            if (std::memcmp(&x, &y, sizeof x) != 0 && !(x != x && y != y)) *agrees = false;
        }
    return true;
}

bool Checker::eval(const UnitCode& code, size_t index, const SampleSet& samples, Backend backend,
                   std::vector<double>* out, std::string* error) {
    Prepared p;
    return prepare(backend, code, index, &p, nullptr, error) &&
           run(backend, p, samples, out, nullptr, error);
}

bool Checker::eval(const UnitCode& code, size_t index, const SampleSet& samples,
                   const std::string& backend, std::vector<double>* out, std::string* error) {
    Backend b;
    if (!parseBackend(backend, &b))
        return *error = "unknown backend '" + backend + "' (" + backendNameList() + ")", false;
    return eval(code, index, samples, b, out, error);
}

namespace {

/// Samples [first, first + n) of a user's set.
SampleSet slice(const SampleSet& s, size_t first, size_t n) {
    SampleSet out;
    out.stride = s.stride;
    out.columns = s.columns;
    out.data.assign(s.data.begin() + first * s.stride, s.data.begin() + (first + n) * s.stride);
    if (!s.region.empty())
        out.region.assign(s.region.begin() + first, s.region.begin() + first + n);
    return out;
}

}  // namespace

void pairTolerances(const BoundsBatch& bb, size_t n, size_t ta, int tb, bool transcendental,
                    double* al, uint8_t* un) {
    const double* ba = bb.bound[ta].data();
    const uint8_t* ua = bb.unstable[ta].data();
    const double* bb2 = tb < 0 ? nullptr : bb.bound[static_cast<size_t>(tb)].data();
    const uint8_t* ub = tb < 0 ? nullptr : bb.unstable[static_cast<size_t>(tb)].data();
    // Over every core, in parts: each value's allowance is its own.
    forEachPart(n, partsFor(n, 16384), [&](size_t, size_t lo, size_t hi) {
        if (tb < 0) {
            // Doubled: the bound is first order; the neglected terms are O(n² u²), n < 300 ops.
            for (size_t i = lo; i < hi; ++i)
                for (int c = 0; c < 3; ++c) {
                    al[i * 3 + c] = std::max(2 * ba[i * 3 + c], 1e-300);
                    un[i * 3 + c] = ua[i];
                }
        } else if (transcendental) {
            // Two float evaluations that differ only in their transcendentals: each is within
            // its own bound of the exact value.
            for (size_t i = lo; i < hi; ++i)
                for (int c = 0; c < 3; ++c) {
                    al[i * 3 + c] = std::max(2 * (ba[i * 3 + c] + bb2[i * 3 + c]), 1e-300);
                    un[i * 3 + c] = ua[i] || ub[i];
                }
        } else {
            // No transcendentals: the two floats must be identical (allowed 0), and no branch
            // is unstable between them.
            std::fill(al + lo * 3, al + hi * 3, 0.0);
            std::fill(un + lo * 3, un + hi * 3, uint8_t{0});
        }
    });
}

const UlpTable& backendUlps(Backend b) {
    if (!backendInfo(b).is_float) throw std::invalid_argument("the reference has no ulp table");
    return registration(b).ulps();
}

bool Checker::check(const UnitCode& code, size_t index, ModelCheck* out, std::string* error) {
    const Function& fn = code.f32[index];
    const Function& ref = code.f64[index];
    const RecordLayout ref_layout = RecordLayout::of(ref);  // for every record's bounds
    out->name = fn.name;
    out->kind = fn.kind == Function::Kind::Model ? "model" : "material";
    out->transcendental = usesTranscendentals(fn);
    const std::vector<ParamSpec> specs = paramSpecs(fn);

    // The samples: a user's file (read whole) or the generated stream, chunk by chunk.
    SampleSet user;
    double t0 = now();
    const bool from_csv = !opts_.samples_csv.empty();
    if (from_csv &&
        !readSamplesCsv(opts_.samples_csv, specs, needsTangent(fn), &user, error, opts_.csv))
        return false;
    const size_t total = from_csv ? user.count() : opts_.count;
    out->samples = total;
    out->columns = from_csv ? user.columns : sampleColumns(specs);
    out->times.samples += now() - t0;
    const size_t chunk = opts_.chunk;
    // The chunk from `first` on: the user's, or the stream's (made, or kept from a model before).
    auto chunkAt = [&](size_t first) {
        double ts = now();
        const size_t n = std::min(chunk, total - first);
        auto& held = scratch_->stream;
        SampleSet* s = &scratch_->samples;
        if (from_csv) {
            *s = first == 0 && n == total ? std::move(user) : slice(user, first, n);
        } else {
            const bool this_stream = !held.slots.empty() && held.total == total &&
                                     held.seed == opts_.seed && held.chunk == chunk &&
                                     sameStream(held.specs, specs);
            if (!this_stream) {
                held.specs = specs;
                held.total = total, held.chunk = chunk, held.seed = opts_.seed;
                const size_t chunks = total == 0 ? 1 : (total + chunk - 1) / chunk;
                held.slots.resize(total <= opts_.kept_samples ? chunks : 1);
                held.holds.assign(held.slots.size(), SIZE_MAX);
            }
            const size_t k = first / chunk, slot = k % held.slots.size();
            s = &held.slots[slot];
            if (held.holds[slot] != k)
                generateSampleRange(specs, total, opts_.seed, first, n, s, opts_.sample_stream);
            held.holds[slot] = k;
            s->columns = sampleColumns(specs);  // the same records; this model's names
        }
        out->times.samples += now() - ts;
        return s;
    };
    // A single chunk can take the user's set itself (moved).
    const bool one_chunk = total <= chunk;

    // The backends that run here, each made ready once.
    Prepared prepared[kBackendCount];
    std::vector<const UlpTable*> tables;  // the float backends' tables, in Backend order
    size_t table_of[kBackendCount] = {};  // Backend -> index into tables
    for (const BackendInfo& b : kBackends) {
        if (!available(b.id)) continue;
        if (!prepare(b.id, code, index, &prepared[static_cast<size_t>(b.id)], out, error))
            return false;
        out->backends.push_back(b.id);
        if (b.is_float) {
            table_of[static_cast<size_t>(b.id)] = tables.size();
            tables.push_back(&registration(b.id).ulps());
        }
    }
    const std::vector<CheckPair> pairs = checkPairs(out->backends);
    auto needed = [&](Backend b) {
        for (const CheckPair& p : pairs)
            if (p.a == b || p.b == b) return true;
        return false;
    };

    std::vector<double>* values = scratch_->values;
    for (size_t b = 0; b < kBackendCount; ++b) values[b].clear();  // none from the last model
    const SampleSet* chunk_set = &scratch_->samples;               // chunkAt's, the last
    std::vector<PairAccumulator> acc;
    std::vector<std::vector<double>>& allowed = scratch_->allowed;
    std::vector<std::vector<uint8_t>>& unstable = scratch_->unstable;
    allowed.resize(std::max(allowed.size(), pairs.size()));
    unstable.resize(std::max(unstable.size(), pairs.size()));
    BoundsBatch& bb = scratch_->bounds;
    // The compiled analysis where there is one for this lowering (else the interpreter).
    const FacetBoundsFn compiled = opts_.interpreted_bounds ? nullptr : code.bounds.find(ref);
    // A float-vs-reference pair follows the first pair against the same reference while its
    // float backend's doubles and bounds are that pair's, bit for bit (lavapipe's and the CPU's,
    // on a model without transcendentals): its figures are that pair's, so it is not compared.
    // In the first chunk where they differ it takes the figures so far and is compared from
    // there on.
    std::vector<int> follows(pairs.size(), -1);
    // Two float backends on a model without transcendentals: identical floats, no unstable
    // branch between them (pairTolerances' third case), so no allowances are written.
    auto exactPair = [&](const CheckPair& p) {
        return backendInfo(p.b).is_float && !out->transcendental;
    };
    for (size_t k = 0; k < pairs.size() && opts_.share_equal_pairs; ++k)
        for (size_t q = 0; q < k && !backendInfo(pairs[k].b).is_float; ++q)
            if (pairs[q].b == pairs[k].b && follows[q] < 0) {
                follows[k] = static_cast<int>(q);
                break;
            }
    auto sameAs = [&](size_t k, size_t q, size_t n) {
        const size_t ta = table_of[static_cast<size_t>(pairs[k].a)];
        const size_t tq = table_of[static_cast<size_t>(pairs[q].a)];
        auto same = [](const auto& x, const auto& y, size_t count) {
            return std::memcmp(x.data(), y.data(), count * sizeof x[0]) == 0;
        };
        return same(values[static_cast<size_t>(pairs[k].a)],
                    values[static_cast<size_t>(pairs[q].a)], n * 3) &&
               same(bb.bound[ta], bb.bound[tq], n * 3) && same(bb.unstable[ta], bb.unstable[tq], n);
    };
    for (size_t first = 0; first < total || (first == 0 && total == 0); first += chunk) {
        chunk_set = chunkAt(first);
        const SampleSet& s = *chunk_set;
        const size_t n = s.count();
        for (Backend b : out->backends) {
            if (b == Backend::Reference) continue;  // from the error analysis, below
            if (needed(b) && !run(b, prepared[static_cast<size_t>(b)], s,
                                  &values[static_cast<size_t>(b)], out, error))
                return false;
            if (opts_.test_perturb)
                opts_.test_perturb(backendName(b), &values[static_cast<size_t>(b)]);
        }
        if (acc.empty()) {
            for (const CheckPair& p : pairs) {
                const bool to_ref = !backendInfo(p.b).is_float;
                std::string words =
                    to_ref ? registration(p.a).reference_words
                    : out->transcendental
                        ? "sum of both targets' doubled running error bounds (transcendentals "
                          "differ)"
                        : "0 ulp: only + - * / sqrt, select, min, max, all exactly rounded on both";
                acc.emplace_back(p.a, p.b, words);
            }
        }
        // Per-value tolerances from first-order error bounds (judge.h).
        double tb = now();
        for (size_t k = 0; k < pairs.size(); ++k) {  // every entry is written below
            if (exactPair(pairs[k])) continue;
            allowed[k].resize(n * 3);
            unstable[k].resize(n * 3);
        }
        if (compiled)
            evaluateBoundsBatch(compiled, s.data.data(), s.stride, n, tables, &bb, 0,
                                out->transcendental);
        else
            interpretBoundsBatch(ref, s.data.data(), s.stride, n, tables, &bb, &ref_layout);
        for (size_t k = 0; k < pairs.size(); ++k) {
            const CheckPair& p = pairs[k];
            if (follows[k] >= 0 && !sameAs(k, static_cast<size_t>(follows[k]), n)) {
                acc[k].takeFiguresOf(acc[static_cast<size_t>(follows[k])]);  // before this chunk
                follows[k] = -1;
            }
            if (follows[k] >= 0) continue;  // not compared: no tolerances
            if (exactPair(p)) continue;     // every allowance 0: none stored
            pairTolerances(bb, n, table_of[static_cast<size_t>(p.a)],
                           backendInfo(p.b).is_float
                               ? static_cast<int>(table_of[static_cast<size_t>(p.b)])
                               : -1,
                           out->transcendental, allowed[k].data(), unstable[k].data());
        }
        out->times.bounds += now() - tb;
        // The reference's values are the analysis's: the same double operations on the same
        // IR (code.f64) in the same order, so the emitted reference C++ need not run over the
        // whole chunk again; it runs over a subset and must give the same doubles.
        const size_t ref = static_cast<size_t>(Backend::Reference);
        if (needed(Backend::Reference)) {  // a pair with it: it ran, so it was prepared
            values[ref].swap(bb.value);
            bool agrees = false;
            if (!crossCheckReference(prepared[ref], s, values[ref], &agrees, out, error))
                return false;
            // Code that does not agree (a user's stale or hand-edited library): its own values,
            // and the pairs judge them.
            if (!agrees && !run(Backend::Reference, prepared[ref], s, &values[ref], out, error))
                return false;
            out->reference_from_analysis = agrees && (first == 0 || out->reference_from_analysis);
            if (opts_.test_perturb)
                opts_.test_perturb(backendName(Backend::Reference), &values[ref]);
        }
        double tc = now();
        for (size_t k = 0; k < pairs.size(); ++k) {
            if (follows[k] >= 0) continue;
            const CheckPair& p = pairs[k];
            const bool exact_pair = exactPair(p);
            acc[k].add(first, n * 3, values[static_cast<size_t>(p.a)].data(),
                       values[static_cast<size_t>(p.b)].data(),
                       exact_pair ? nullptr : allowed[k].data(),
                       exact_pair ? nullptr : unstable[k].data(), s.data.data(), s.stride,
                       s.region.empty() ? nullptr : s.region.data());
        }
        out->times.compare += now() - tc;
        if (total == 0) break;
    }
    for (size_t k = 0; k < acc.size(); ++k) {
        if (follows[k] >= 0) {
            acc[k].takeFiguresOf(acc[static_cast<size_t>(follows[k])]);
            ++out->shared_pairs;
        }
        out->pairs.push_back(acc[k].finish());
    }
    if (!opts_.accuracy.enabled) return true;

    // Accuracy against the exact reference, on a bounded subset (accuracy.h): the stream's first
    // samples, the float-vs-reference pairs' worst samples, and the near-mirror samples.
    const double ta = now();
    // A user's set: moved into the chunk if one chunk.
    const SampleSet& whole = one_chunk ? *chunk_set : user;
    SampleSet sub =
        from_csv ? slice(whole, 0, std::min(opts_.accuracy.subset, whole.count()))
                 : generateSampleRange(specs, total, opts_.seed, 0,
                                       std::min(opts_.accuracy.subset, total), opts_.sample_stream);
    std::vector<std::string> regions;
    for (size_t i = 0; i < sub.count(); ++i)
        regions.push_back(sub.region.empty() ? "user"
                                             : regionName(static_cast<Region>(sub.region[i])));
    for (const PairReport& p : out->pairs)
        for (const PairReport::Worst& w : p.worst)
            if (w.inputs.size() == sub.stride) {
                sub.data.insert(sub.data.end(), w.inputs.begin(), w.inputs.end());
                regions.push_back("worst");
            }
    if (!from_csv) {
        const SampleSet mirror = nearMirrorSamples(specs, opts_.accuracy.near_mirror, opts_.seed);
        for (size_t i = 0; i < mirror.count(); ++i) {
            const float* r = mirror.record(i);
            sub.data.insert(sub.data.end(), r, r + sub.stride);  // T is in every record
            regions.push_back("near_mirror");
        }
    }
    sub.region.assign(sub.count(), static_cast<uint8_t>(Region::User));
    std::vector<std::pair<Backend, std::vector<double>>> got;
    for (Backend b : out->backends) {
        if (!backendInfo(b).is_float) continue;
        got.push_back({b, {}});
        if (!run(b, prepared[static_cast<size_t>(b)], sub, &got.back().second, out, error))
            return false;
    }
    // kappa's perturbed values by the reference's compiled double code where it is the
    // analysis's function (its cross-check agreed bit for bit), else by the interpreter.
    const CpuModel* ref_code = prepared[static_cast<size_t>(Backend::Reference)].cpu;
    const bool same = out->reference_from_analysis && ref_code && ref_code->f64 &&
                      ref_code->record_floats == RecordLayout::of(ref).floats;
    out->accuracy =
        judgeAccuracy(ref, sub, regions, got, opts_.accuracy, same ? ref_code->f64 : nullptr);
    out->times.accuracy += now() - ta;
    return true;
}

}  // namespace facet::rt
