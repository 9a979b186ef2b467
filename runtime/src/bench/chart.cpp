#include "facet/runtime/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "facet/escape.h"
#include "facet/program.h"
#include "facet/runtime/check.h"
#include "facet/runtime/exact.h"
#include "facet/runtime/samples.h"
#include "facet/runtime/spirv.h"
#include "facet/runtime/vulkan.h"
#include "timing.h"

namespace facet::rt {

namespace {

using timing::timeRuns;
using timing::Timing;

struct FamilyKind {
    const char* id;
    const char* title;
    const char* term_kind;  // "" = the models
};
// The families are the term kinds the language has (docs/LANGUAGE.md), and the models.
constexpr FamilyKind kFamilies[] = {
    {"fresnel", "Fresnel (F)", "F"},
    {"geometry", "Shadowing-masking (G)", "G"},
    {"distribution", "Normal distributions (D)", "D"},
    {"specular", "Specular lobes and their normalizations", "specular"},
    {"diffuse", "Diffuse lobes", "diffuse"},
    {"models", "Models", ""},
};

const Function* findFn(const std::vector<Function>& fns, const std::string& name) {
    for (const Function& f : fns)
        if (f.name == name && f.kind != Function::Kind::TermVis) return &f;
    return nullptr;
}

// The end of the @approximates / @unrewritten chain (itself if it declares neither).
const Function* referenceOf(const std::vector<Function>& fns, const Function& fn) {
    const Function* at = &fn;
    for (int guard = 0; guard < 16; ++guard) {
        const std::string& next =
            !at->traits.approximates.empty() ? at->traits.approximates : at->traits.unrewritten_of;
        const Function* up = next.empty() ? nullptr : findFn(fns, next);
        if (!up || up == at) break;
        at = up;
    }
    return at;
}

// Where each lane of a variant's parameter comes from.
struct Source {
    enum Kind { Copy, F0FromIor, Constant } kind = Constant;
    uint32_t from = 0;  // the reference's record index (Copy, F0FromIor)
    bool broadcast = false;
    double value[3] = {0, 0, 0};
};

// The variant's parameters from the reference's, by role (see chart.h); *words says how.
std::vector<Source> mapParams(const Function& a, const Function& r,
                              const std::pair<std::string, double>* setting, std::string* words) {
    const RecordLayout rl = RecordLayout::of(r);
    std::vector<Source> out;
    // Per role (a reflectance per LoH), how many of a's parameters took one already.
    std::map<std::pair<Role, double>, int> seen;
    for (const IrParam& p : a.params) {
        Source s;
        std::copy(p.default_value, p.default_value + 3, s.value);
        std::string how = p.name + " = default";
        const int ordinal = seen[{p.role, p.reflectance_at}]++;
        if (setting && setting->first == p.name) {
            s.value[0] = s.value[1] = s.value[2] = setting->second;
            how = p.name + " = " + [&] {
                char b[32];
                std::snprintf(b, sizeof b, "%g", setting->second);
                return std::string(b);
            }() + " (setting)";
        } else {
            int k = 0, found = -1, ior = -1;
            for (size_t j = 0; j < r.params.size(); ++j) {
                const IrParam& q = r.params[j];
                const bool same = p.role == Role::None
                                      ? q.role == Role::None && q.name == p.name
                                      : q.role == p.role && q.reflectance_at == p.reflectance_at;
                if (same && (p.role == Role::None || k++ == ordinal) && found < 0 &&
                    (q.type == p.type || q.type == Type::Float))
                    found = static_cast<int>(j);
                if (q.role == Role::Ior && ior < 0) ior = static_cast<int>(j);
            }
            if (found >= 0) {
                s.kind = Source::Copy;
                s.from = rl.offset[found];
                s.broadcast = r.params[found].type == Type::Float && p.type == Type::Rgb;
                how = p.name + " = " + r.params[found].name;
            } else if (p.role == Role::Reflectance && p.reflectance_at == 1 && ior >= 0) {
                s.kind = Source::F0FromIor;
                s.from = rl.offset[ior];
                how = p.name + " = ((" + r.params[ior].name + " - 1) / (" + r.params[ior].name +
                      " + 1))^2";
            }
            if (p.role != Role::None && s.kind == Source::Constant)
                how += " (no " + std::string(roleName(p.role)) + " in " + r.name + ")";
        }
        out.push_back(s);
        if (!words->empty()) *words += ", ";
        *words += how;
    }
    return out;
}

// The variant's records: the reference's geometry and mapped parameters.
SampleSet remap(const SampleSet& ref, const Function& a, const std::vector<Source>& src) {
    const RecordLayout al = RecordLayout::of(a);
    SampleSet s;
    s.stride = al.floats;
    s.columns = sampleColumns(paramSpecs(a));
    s.region = ref.region;
    s.data.assign(ref.count() * s.stride, 0.0f);
    for (size_t i = 0; i < ref.count(); ++i) {
        const float* in = ref.record(i);
        float* o = s.data.data() + i * s.stride;
        std::copy(in, in + RecordLayout::kGeometry, o);
        for (size_t p = 0; p < a.params.size(); ++p) {
            const Source& x = src[p];
            for (uint32_t l = 0; l < a.params[p].lanes(); ++l) {
                float v;
                if (x.kind == Source::Copy)
                    v = in[x.from + (x.broadcast ? 0 : l)];
                else if (x.kind == Source::F0FromIor) {
                    const double ior = in[x.from];
                    v = static_cast<float>(std::pow((ior - 1) / (ior + 1), 2));
                } else
                    v = static_cast<float>(x.value[l]);
                o[al.offset[p] + l] = v;
            }
        }
    }
    return s;
}

// The exact value of `f64` (an F64 lowering) on every record, every lane (count * 3).
std::vector<double> exactValues(const Function& f64, const SampleSet& s, unsigned threads) {
    std::vector<double> out(s.count() * 3);
    timing::split(s.count(), threads, [&](size_t lo, size_t n) {
        ExactEvaluator ev(f64, kExactBits, ExactArithmetic::DoubleDouble);
        for (size_t i = lo; i < lo + n; ++i)
            ev.value(s.record(i), ExactMode::AsGiven, out.data() + i * 3);
    });
    return out;
}

template <typename T>
ChartError errorsOf(const std::vector<T>& v, const std::vector<double>& exact, size_t lanes,
                    const SampleSet& s) {
    ChartError e;
    std::vector<double> all, edge;
    for (size_t i = 0; i < s.count(); ++i) {
        double worst = 0;
        bool any = false, bad = false;
        for (size_t c = 0; c < lanes; ++c) {
            const double r = exact[i * 3 + c], a = static_cast<double>(v[i * 3 + c]);
            if (!std::isfinite(r)) continue;
            any = true;
            if (!std::isfinite(a)) {
                bad = true;
                continue;
            }
            worst = std::max(worst, std::fabs(a - r) / std::max(std::fabs(r), kChartFloor));
        }
        if (!any) continue;
        if (bad) {
            ++e.nonfinite;
            continue;
        }
        (s.region[i] == static_cast<uint8_t>(Region::Stratified) ? all : edge).push_back(worst);
    }
    auto stats = [](std::vector<double>& x, double* mx, double* p99) {
        if (x.empty()) return;
        *mx = *std::max_element(x.begin(), x.end());
        const size_t k = std::min(x.size() - 1, static_cast<size_t>(0.99 * (x.size() - 1) + 0.5));
        std::nth_element(x.begin(), x.begin() + k, x.end());
        *p99 = x[k];
    };
    stats(all, &e.max, &e.p99);
    stats(edge, &e.edge_max, &e.edge_p99);
    return e;
}

// Marks the front of (cost, error) among the measured points: not dominated by another.
template <typename Cost, typename Err, typename Mark>
void markFront(std::vector<ChartPoint>& pts, Cost cost, Err err, Mark mark) {
    for (ChartPoint& p : pts) {
        double cp, ep;
        if (!cost(p, &cp) || !err(p, &ep)) continue;
        bool dominated = false;
        for (ChartPoint& q : pts) {
            double cq, eq;
            if (&q == &p || !cost(q, &cq) || !err(q, &eq)) continue;
            if (cq <= cp && eq <= ep && (cq < cp || eq < ep)) dominated = true;
        }
        mark(p, !dominated);
    }
}

std::string fmtG(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

}  // namespace

bool runChart(const ChartOptions& o, ChartReport* r, std::string* error) {
    if (!o.only_family.empty()) {
        bool known = false;
        for (const FamilyKind& f : kFamilies) known = known || o.only_family == f.id;
        if (!known) {
            std::string ids;
            for (const FamilyKind& f : kFamilies)
                ids += std::string(ids.empty() ? "" : ", ") + f.id;
            return *error = "no family '" + o.only_family + "' (" + ids + ")", false;
        }
    }
    auto prog = loadProgram(o.files);
    const bool stdlib = o.files.empty();
    UnitCode code;
    if (!prepareUnits(unitsOf(*prog, stdlib), stdlib, "", &code, error, /*with_terms=*/true, "",
                      o.cpu_arch))
        return false;

    std::unique_ptr<VulkanContext> vk;
    if (o.use_vulkan) {
        VulkanOptions vo;
        vo.device = o.device;
        std::string vk_error;
        vk = VulkanContext::create(vo, &vk_error);
        if (!vk && !o.device.empty()) return *error = vk_error, false;
    }
    r->count = o.count;
    r->repetitions = std::max(1u, o.repetitions);
    r->threads = cpuThreads(o.threads);
    r->cpu_flags = code.compile.command;
    r->vulkan_device = vk ? vk->device().name : "";
    r->families.clear();

    // The harness alone: a term returning a constant, to read the instruction counts against.
    for (const Function& f : code.f32)
        if (f.kind == Function::Kind::Term && f.params.empty() && f.traits.unguarded_of.empty()) {
            SpirvModule m;
            if (compileJob(computeShaderJob(f), &m, error))
                r->harness_instructions = r->harness_instructions
                                              ? std::min(r->harness_instructions, m.instructions)
                                              : m.instructions;
        }

    std::map<std::string, std::pair<SampleSet, std::vector<double>>> refs;  // by reference
    auto referenceData =
        [&](const Function& ref) -> const std::pair<SampleSet, std::vector<double>>& {
        auto it = refs.find(ref.name);
        if (it != refs.end()) return it->second;
        SampleSet s = generateSamples(paramSpecs(ref), o.count, o.seed);
        const Function* f64 = findFn(code.f64, ref.name);
        std::vector<double> ex = exactValues(f64 ? *f64 : ref, s, r->threads);
        return refs.emplace(ref.name, std::make_pair(std::move(s), std::move(ex))).first->second;
    };

    const unsigned reps = r->repetitions;
    for (const FamilyKind& fk : kFamilies) {
        if (!o.only_family.empty() && o.only_family != fk.id) continue;
        ChartFamily fam;
        fam.id = fk.id;
        fam.title = fk.title;
        for (const Function& fn : code.f32) {
            const bool model = fn.kind == Function::Kind::Model;
            if (*fk.term_kind ? fn.kind != Function::Kind::Term || fn.term_kind != fk.term_kind
                              : !model)
                continue;
            if (!fn.traits.unguarded_of.empty()) continue;  // its NaN are the point of it
            if (o.progress) o.progress("chart: " + std::string(fk.id) + ": " + fn.name);
            const Function& ref = *referenceOf(code.f32, fn);
            std::vector<const std::pair<std::string, double>*> settings;
            if (&ref != &fn)
                for (const auto& st : fn.traits.approximation_settings) settings.push_back(&st);
            if (settings.empty()) settings.push_back(nullptr);

            SpirvModule mod;
            if (!compileJob(computeShaderJob(fn), &mod, error)) return false;
            std::unique_ptr<Kernel> kernel;
            if (vk && !(kernel = vk->createKernel(mod.words, error, deviceRecordOf(fn))))
                return false;
            double sweep_ns = 0;  // the device sweep's ns per evaluation, once per function
            if (kernel) {
                std::unique_ptr<Kernel> sk = createSweepKernel(*vk, fn, error);
                Timing ts;
                if (!sk || !timing::timeSweep(*vk, *sk, o.seed, o.count, reps, &ts, error))
                    return false;
                sweep_ns = o.count ? ts.median / static_cast<double>(o.count) * 1e9 : 0;
            }
            const CpuModel* cpu = code.cpu->find(fn.name);
            if (!cpu) return *error = "no compiled CPU code for '" + fn.name + "'", false;
            const auto& [rs, exact] = referenceData(ref);
            for (const auto* setting : settings) {
                ChartPoint p;
                p.function = fn.name;
                p.reference = ref.name;
                p.label = fn.name + (setting ? " (" + setting->first + " = " +
                                                   fmtG("%g", setting->second) + ")"
                                             : "");
                if (&ref == &fn) {
                    p.mapping = "itself (its rounding alone)";
                }
                std::string words;
                const SampleSet s =
                    &ref == &fn ? rs : remap(rs, fn, mapParams(fn, ref, setting, &words));
                if (&ref != &fn) p.mapping = words.empty() ? "no parameters" : words;
                p.spirv_instructions = mod.instructions;
                const size_t lanes = fn.outputs.size() == 3 ? 3 : 1;
                const double n = static_cast<double>(s.count());
                for (const BackendInfo& b : kBackends) {
                    ChartCost& c = p.cost[static_cast<size_t>(b.id)];
                    Timing t;
                    if (b.id == Backend::Vulkan) {
                        if (!kernel) continue;
                        std::vector<float> out(s.count() * 3);
                        if (!timeRuns(
                                reps,
                                [&] {
                                    return vk->run(*kernel, s.data.data(), s.stride, out.data(), 3,
                                                   s.count(), nullptr, error);
                                },
                                &t))
                            return false;
                        c.error = errorsOf(out, exact, lanes, s);
                        c.sweep_ns_per_eval = sweep_ns;
                    } else if (b.id == Backend::Cpu) {
                        std::vector<float> out;
                        timeRuns(
                            reps, [&] { return runCpuF32(*cpu, s, &out, o.threads), true; }, &t);
                        c.error = errorsOf(out, exact, lanes, s);
                    } else {
                        std::vector<double> out;
                        timeRuns(
                            reps, [&] { return runCpuF64(*cpu, s, &out, o.threads), true; }, &t);
                        c.error = errorsOf(out, exact, lanes, s);
                    }
                    c.measured = true;
                    c.ns_per_eval = n > 0 ? t.median / n * 1e9 : 0;
                }
                fam.points.push_back(std::move(p));
            }
        }
        for (size_t b = 0; b < 3; ++b)
            markFront(
                fam.points,
                [b](const ChartPoint& p, double* x) {
                    return p.cost[b].measured && (*x = p.cost[b].ns_per_eval, true);
                },
                [b](const ChartPoint& p, double* y) {
                    return p.cost[b].measured && (*y = p.cost[b].error.max, true);
                },
                [b](ChartPoint& p, bool on) { p.cost[b].pareto = on; });
        const size_t vb = static_cast<size_t>(Backend::Vulkan),
                     cb = static_cast<size_t>(Backend::Cpu);
        markFront(
            fam.points,
            [](const ChartPoint& p, double* x) {
                return *x = static_cast<double>(p.spirv_instructions), true;
            },
            [&](const ChartPoint& p, double* y) {
                const size_t b = p.cost[vb].measured ? vb : cb;
                return *y = p.cost[b].error.max, true;
            },
            [](ChartPoint& p, bool on) { p.spirv_pareto = on; });
        if (!fam.points.empty()) r->families.push_back(std::move(fam));
    }
    return true;
}

std::string chartJson(const ChartReport& r) {
    using nlohmann::json;
    auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    json j;
    j["count"] = r.count;
    j["repetitions"] = r.repetitions;
    j["threads"] = r.threads;
    j["cpu"] = r.cpu_flags;
    j["vulkan_device"] = r.vulkan_device.empty() ? json(nullptr) : json(r.vulkan_device);
    j["error_measure"] = "max over output lanes of |a - r| / max(|r|, " + fmtG("%g", kChartFloor) +
                         "), r the exact value of the reference (MPFR), per sample";
    j["harness_spirv_instructions"] = r.harness_instructions;
    j["families"] = json::array();
    for (const ChartFamily& f : r.families) {
        json fj;
        fj["id"] = f.id;
        fj["title"] = f.title;
        fj["points"] = json::array();
        for (const ChartPoint& p : f.points) {
            json pj;
            pj["label"] = p.label;
            pj["function"] = p.function;
            pj["reference"] = p.reference;
            pj["mapping"] = p.mapping;
            pj["spirv_instructions"] = p.spirv_instructions;
            pj["spirv_pareto"] = p.spirv_pareto;
            pj["backends"] = json::object();
            for (const BackendInfo& b : kBackends) {
                const ChartCost& c = p.cost[static_cast<size_t>(b.id)];
                if (!c.measured) {
                    pj["backends"][backendName(b.id)] = nullptr;
                    continue;
                }
                pj["backends"][backendName(b.id)] = {{"ns_per_eval", num(c.ns_per_eval)},
                                                     {"error_max", num(c.error.max)},
                                                     {"error_p99", num(c.error.p99)},
                                                     {"edge_error_max", num(c.error.edge_max)},
                                                     {"edge_error_p99", num(c.error.edge_p99)},
                                                     {"nonfinite", c.error.nonfinite},
                                                     {"pareto", c.pareto}};
                if (b.id == Backend::Vulkan)
                    pj["backends"][backendName(b.id)]["sweep_ns_per_eval"] =
                        num(c.sweep_ns_per_eval);
            }
            fj["points"].push_back(pj);
        }
        j["families"].push_back(fj);
    }
    return j.dump(1) + "\n";
}

std::string chartSvg(const ChartReport& r, const ChartFamily& f) {
    const int pw = 330, ph = 300, ml = 58, mt = 46, gap = 40;
    const int W = ml + 4 * (pw + gap),
              H = mt + ph + 50 + 16 * static_cast<int>(f.points.size() / 4 + 1);
    std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(W) +
                      "\" height=\"" + std::to_string(H) +
                      "\" font-family=\"sans-serif\" font-size=\"10\">\n<rect width=\"100%\" "
                      "height=\"100%\" fill=\"white\"/>\n";
    out += "<text x=\"8\" y=\"18\" font-size=\"14\">" + xmlEscape(f.title) +
           ": error against cost (" + std::to_string(r.count) + " samples; front in red)</text>\n";
    // A floor for drawing only: errors below it (exact results) sit on the bottom line.
    const double efloor = 1e-17;
    struct Panel {
        const char* title;
        int backend;  // -1: SPIR-V instructions against lavapipe's error
    };
    const Panel panels[] = {{"CPU float: ns/eval", static_cast<int>(Backend::Cpu)},
                            {"lavapipe: ns/eval", static_cast<int>(Backend::Vulkan)},
                            {"CPU double: ns/eval", static_cast<int>(Backend::Reference)},
                            {"SPIR-V instructions (error: lavapipe)", -1}};
    const char* colours[] = {"#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2",
                             "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
    for (int k = 0; k < 4; ++k) {
        const Panel& pn = panels[k];
        const int x0 = ml + k * (pw + gap), y0 = mt;
        struct Pt {
            double x, y;
            bool front;
            size_t i;
        };
        std::vector<Pt> pts;
        for (size_t i = 0; i < f.points.size(); ++i) {
            const ChartPoint& p = f.points[i];
            const size_t eb = pn.backend >= 0 ? static_cast<size_t>(pn.backend)
                              : p.cost[static_cast<size_t>(Backend::Vulkan)].measured
                                  ? static_cast<size_t>(Backend::Vulkan)
                                  : static_cast<size_t>(Backend::Cpu);
            const ChartCost& c = p.cost[eb];
            if (!c.measured) continue;
            const double x = pn.backend >= 0 ? c.ns_per_eval : double(p.spirv_instructions);
            pts.push_back({std::max(x, 1e-3), std::max(c.error.max, efloor),
                           pn.backend >= 0 ? c.pareto : p.spirv_pareto, i});
        }
        out += "<rect x=\"" + std::to_string(x0) + "\" y=\"" + std::to_string(y0) + "\" width=\"" +
               std::to_string(pw) + "\" height=\"" + std::to_string(ph) +
               "\" fill=\"none\" stroke=\"#888\"/>\n";
        out += "<text x=\"" + std::to_string(x0 + pw / 2) + "\" y=\"" + std::to_string(y0 - 6) +
               "\" text-anchor=\"middle\" font-size=\"11\">" + pn.title + "</text>\n";
        if (pts.empty()) {
            out += "<text x=\"" + std::to_string(x0 + pw / 2) + "\" y=\"" +
                   std::to_string(y0 + ph / 2) + "\" text-anchor=\"middle\">not measured</text>\n";
            continue;
        }
        double xl = 1e300, xh = 0, yl = 1e300, yh = 0;
        for (const Pt& p : pts)
            xl = std::min(xl, p.x), xh = std::max(xh, p.x), yl = std::min(yl, p.y),
            yh = std::max(yh, p.y);
        xl = std::floor(std::log10(xl) * 4 - 1) / 4, xh = std::ceil(std::log10(xh) * 4 + 1) / 4;
        yl = std::floor(std::log10(yl)) - 0.5, yh = std::ceil(std::log10(yh)) + 0.5;
        auto X = [&](double v) { return x0 + (std::log10(v) - xl) / (xh - xl) * pw; };
        auto Y = [&](double v) { return y0 + ph - (std::log10(v) - yl) / (yh - yl) * ph; };
        for (int e = static_cast<int>(std::ceil(yl)); e <= static_cast<int>(std::floor(yh)); ++e) {
            const double y = y0 + ph - (e - yl) / (yh - yl) * ph;
            out += "<line x1=\"" + std::to_string(x0) + "\" x2=\"" + std::to_string(x0 + pw) +
                   "\" y1=\"" + fmtG("%.1f", y) + "\" y2=\"" + fmtG("%.1f", y) +
                   "\" stroke=\"#eee\"/>\n<text x=\"" + std::to_string(x0 - 4) + "\" y=\"" +
                   fmtG("%.1f", y + 3) + "\" text-anchor=\"end\">1e" + std::to_string(e) +
                   "</text>\n";
        }
        for (int e = static_cast<int>(std::ceil(xl)); e <= static_cast<int>(std::floor(xh)); ++e)
            for (int m : {1, 2, 5}) {
                const double v = m * std::pow(10.0, e);
                if (std::log10(v) < xl || std::log10(v) > xh) continue;
                out += "<text x=\"" + fmtG("%.1f", X(v)) + "\" y=\"" +
                       std::to_string(y0 + ph + 12) + "\" text-anchor=\"middle\">" + fmtG("%g", v) +
                       "</text>\n";
            }
        std::vector<Pt> front;
        for (const Pt& p : pts)
            if (p.front) front.push_back(p);
        std::sort(front.begin(), front.end(), [](const Pt& a, const Pt& b) { return a.x < b.x; });
        if (front.size() > 1) {
            out += "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\" points=\"";
            for (const Pt& p : front) out += fmtG("%.1f", X(p.x)) + "," + fmtG("%.1f ", Y(p.y));
            out += "\"/>\n";
        }
        for (const Pt& p : pts) {
            out += "<circle cx=\"" + fmtG("%.1f", X(p.x)) + "\" cy=\"" + fmtG("%.1f", Y(p.y)) +
                   "\" r=\"4\" fill=\"" + colours[p.i % 10] + "\"" +
                   (p.front ? " stroke=\"#d62728\" stroke-width=\"2\"" : "") + "><title>" +
                   xmlEscape(f.points[p.i].label) + "</title></circle>\n";
            out += "<text x=\"" + fmtG("%.1f", X(p.x) + 5) + "\" y=\"" + fmtG("%.1f", Y(p.y) - 4) +
                   "\" font-size=\"8\" fill=\"#444\">" + std::to_string(p.i + 1) + "</text>\n";
        }
        out += "<text x=\"" + std::to_string(x0 - 44) + "\" y=\"" + std::to_string(y0 + ph / 2) +
               "\" transform=\"rotate(-90 " + std::to_string(x0 - 44) + " " +
               std::to_string(y0 + ph / 2) +
               ")\" text-anchor=\"middle\">max relative error</text>\n";
    }
    // The legend: number, label, reference.
    for (size_t i = 0; i < f.points.size(); ++i) {
        const int col = static_cast<int>(i % 4), row = static_cast<int>(i / 4);
        const ChartPoint& p = f.points[i];
        out += "<text x=\"" + std::to_string(ml + col * (pw + gap)) + "\" y=\"" +
               std::to_string(mt + ph + 34 + row * 16) + "\" fill=\"" + colours[i % 10] + "\">" +
               std::to_string(i + 1) + ". " + xmlEscape(p.label) +
               (p.reference != p.function ? " vs " + xmlEscape(p.reference) : "") + "</text>\n";
    }
    return out + "</svg>\n";
}

std::string formatChartTable(const ChartReport& r) {
    std::string out =
        "family         point                                         cpu ns  vk ns   spirv   "
        "max rel err (cpu)   (lavapipe)  front\n";
    for (const ChartFamily& f : r.families)
        for (const ChartPoint& p : f.points) {
            const ChartCost& c = p.cost[static_cast<size_t>(Backend::Cpu)];
            const ChartCost& v = p.cost[static_cast<size_t>(Backend::Vulkan)];
            char line[320];
            std::snprintf(line, sizeof line, "%-14s %-45s %7.2f %7s %6zu   %10.3g   %12s  %s\n",
                          f.id.c_str(), p.label.c_str(), c.ns_per_eval,
                          v.measured ? fmtG("%.2f", v.ns_per_eval).c_str() : "-",
                          p.spirv_instructions, c.error.max,
                          v.measured ? fmtG("%.3g", v.error.max).c_str() : "-",
                          c.pareto ? "cpu" : "");
            out += line;
        }
    return out;
}

}  // namespace facet::rt
