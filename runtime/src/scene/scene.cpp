// Scenes: variants enumerated from the terms' @approximates traits and the brdf's top-level
// lobes, measured over the scene's domain against the full model, the cheapest inside the
// budget chosen (docs/SCENES.md).
#include "facet/runtime/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/format.h"
#include "facet/passes.h"
#include "facet/runtime/exact.h"
#include "facet/runtime/judge.h"
#include "facet/runtime/spirv.h"
#include "facet/target.h"

namespace facet::rt {

namespace {

// A term call of the model: where it is (which top-level lobe; SIZE_MAX for a `let`).
struct Site {
    const Expr* call;
    const TermDecl* term;
    size_t lobe;
};

void collectSites(const Expr& e, size_t lobe, std::vector<Site>* out) {
    if (e.kind == Expr::Kind::Call && e.ref == Ref::Term && e.term)
        out->push_back({&e, e.term, lobe});
    for (const auto& a : e.args) collectSites(*a, lobe, out);
}

// One alternative of a call: the term evaluated instead, how its parameters are fed, its label.
struct Alternative {
    const TermDecl* with;
    size_t mapped;
    std::vector<double> settings;
    std::string label;
};

// The terms that may stand in for `t` at `call` (docs/SCENES.md, "Variants"): those declaring
// @approximates(t); the term t approximates; the other approximations of that term. Never a
// term's @unguarded or @unrewritten form. An alternative with one extra parameter is tried once
// per @approximates setting of it; one with several extra parameters is left out.
std::vector<Alternative> alternatives(const Program& p, const Expr& call, const TermDecl& t) {
    const TermDecl* ref = nullptr;
    if (!t.traits.approximates.empty())
        if (auto it = p.terms.find(t.traits.approximates); it != p.terms.end()) ref = it->second;
    std::vector<Alternative> out;
    for (const TermDecl* a : p.term_order) {
        if (a == &t || a->kind != t.kind) continue;
        if (!a->traits.unguarded_of.empty() || !a->traits.unrewritten_of.empty()) continue;
        size_t mapped = 0;
        if (a->traits.approximates == t.name)
            mapped = t.params.size();
        else if (ref && a == ref)
            mapped = ref->params.size();
        else if (ref && a->traits.approximates == ref->name)
            mapped = ref->params.size();
        else
            continue;
        if (mapped > a->params.size() || mapped > call.args.size()) continue;
        bool ok = true;  // an rgb argument cannot feed a float parameter
        for (size_t i = 0; i < mapped; ++i)
            ok &= !(a->params[i].type != Type::Rgb && call.args[i]->type == Type::Rgb) &&
                  (a->params[i].type == Type::Bool) == (call.args[i]->type == Type::Bool);
        if (!ok) continue;
        const size_t extras = a->params.size() - mapped;
        if (extras == 0) {
            out.push_back({a, mapped, {}, a->name});
        } else if (extras == 1) {
            for (const auto& [k, v] : a->traits.approximation_settings)
                out.push_back({a, mapped, {v}, a->name + "(" + k + " = " + sigDigits(v, 6) + ")"});
        }
    }
    return out;
}

std::string lobeLabel(const Expr& lobe, const std::vector<Site>& sites, size_t index) {
    std::string what;
    if (lobe.kind == Expr::Kind::Call && lobe.ref == Ref::Microfacet) {
        what = "microfacet";
    } else {
        for (const Site& s : sites)
            if (s.lobe == index) {
                what = s.term->name;
                break;
            }
    }
    return "drop lobe " + std::to_string(index + 1) + (what.empty() ? "" : " (" + what + ")");
}

struct Enumerated {
    std::string name;
    size_t changes;
    ModelVariant variant;
};

// Every combination of one option per call site (as written or an alternative) and at most one
// dropped lobe, fewest changes first; beyond kMaxSceneCombinations, one change at a time.
std::vector<Enumerated> enumerate(const Program& p, const ModelDecl& m) {
    std::vector<Site> sites;
    for (const Let& l : m.lets) collectSites(*l.value, SIZE_MAX, &sites);
    const std::vector<const Expr*> lobes = topLevelLobes(m);
    for (size_t i = 0; i < lobes.size(); ++i) collectSites(*lobes[i], i, &sites);
    std::vector<std::vector<Alternative>> alts;
    size_t product = lobes.size() >= 2 ? lobes.size() + 1 : 1;
    for (const Site& s : sites) {
        alts.push_back(alternatives(p, *s.call, *s.term));
        product = std::min<size_t>(product * (alts.back().size() + 1), kMaxSceneCombinations + 1);
    }
    const size_t drops = lobes.size() >= 2 ? lobes.size() : 0;
    // A combination: per site an option (0 as written, k the k-th alternative), a dropped lobe.
    struct Combo {
        std::vector<size_t> pick;
        size_t drop;  // SIZE_MAX: none
    };
    std::vector<Combo> combos;
    if (product <= kMaxSceneCombinations) {
        std::vector<size_t> pick(sites.size(), 0);
        for (;;) {
            for (size_t d = 0; d <= drops; ++d) {
                const size_t drop = d == drops ? SIZE_MAX : d;
                bool redundant = false;  // a swap inside the dropped lobe changes nothing
                for (size_t i = 0; i < sites.size(); ++i)
                    redundant |= drop != SIZE_MAX && pick[i] != 0 && sites[i].lobe == drop;
                if (!redundant) combos.push_back({pick, drop});
            }
            size_t i = 0;
            for (; i < sites.size(); ++i) {
                if (++pick[i] <= alts[i].size()) break;
                pick[i] = 0;
            }
            if (i == sites.size()) break;
        }
    } else {
        combos.push_back({std::vector<size_t>(sites.size(), 0), SIZE_MAX});
        for (size_t i = 0; i < sites.size(); ++i)
            for (size_t k = 1; k <= alts[i].size(); ++k) {
                std::vector<size_t> pick(sites.size(), 0);
                pick[i] = k;
                combos.push_back({pick, SIZE_MAX});
            }
        for (size_t d = 0; d < drops; ++d)
            combos.push_back({std::vector<size_t>(sites.size(), 0), d});
    }
    std::vector<Enumerated> out;
    for (const Combo& c : combos) {
        Enumerated e;
        e.changes = 0;
        std::string name;
        for (size_t i = 0; i < sites.size(); ++i) {
            if (c.pick[i] == 0) continue;
            const Alternative& a = alts[i][c.pick[i] - 1];
            e.variant.swaps.push_back({sites[i].call, a.with, a.mapped, a.settings});
            name += (name.empty() ? "" : "; ") + sites[i].term->name + " -> " + a.label;
            ++e.changes;
        }
        if (c.drop != SIZE_MAX) {
            e.variant.dropped.push_back(lobes[c.drop]);
            name += (name.empty() ? "" : "; ") + lobeLabel(*lobes[c.drop], sites, c.drop);
            ++e.changes;
        }
        e.name = name.empty() ? "as written" : name;
        out.push_back(std::move(e));
    }
    std::stable_sort(out.begin(), out.end(), [](const Enumerated& a, const Enumerated& b) {
        return a.changes < b.changes;
    });
    return out;
}

// An IR body without its name: two functions with the same text compute the same thing.
std::string bodyText(Function fn) {
    fn.name = "f";
    fn.doc.clear();
    fn.model.clear();
    return printIr(fn);
}

size_t opCount(const Function& fn) {
    size_t n = 0;
    for (const Node& node : fn.nodes)
        n += node.op != Op::Const && node.op != Op::Param && node.op != Op::Input;
    return n;
}

bool spirvCount(const Function& fn32, size_t* count, std::string* error) {
    SpirvModule mod;
    if (!compileJob(computeShaderJob(fn32), &mod, error)) return false;
    *count = mod.instructions;
    return true;
}

Function lowerEntry(const SceneEntry& e, Precision prec, const ModelVariant* v) {
    return optimize(e.material ? lowerMaterialVariant(*e.material, prec, v)
                               : lowerModelVariant(*e.model, prec, v));
}

constexpr uint8_t kEdgeRegion = 200;  // a sample moved onto the domain's edge

std::string regionText(uint8_t r) {
    return r == kEdgeRegion ? "domain_edge" : regionName(static_cast<Region>(r));
}

// Moves direction d (at offset o of the record) onto the cone NoD = c when it lies below it.
bool moveOntoEdge(float* rec, uint32_t o, double c) {
    const double n[3] = {rec[0], rec[1], rec[2]};
    double d[3] = {rec[o], rec[o + 1], rec[o + 2]};
    const double nd = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    if (nd >= c) return false;
    double t[3] = {d[0] - nd * n[0], d[1] - nd * n[1], d[2] - nd * n[2]};
    double len = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (len < 1e-9) {  // d = -N: any tangent will do, the record's own
        for (int k = 0; k < 3; ++k) t[k] = rec[RecordLayout::kT + k];
        len = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    }
    const double s = std::sqrt(1 - c * c);
    for (int k = 0; k < 3; ++k) rec[o + k] = static_cast<float>(c * n[k] + s * t[k] / len);
    return true;
}

// The sample's NoL, NoV and NoH, for the reports.
std::string cosines(const float* r) {
    auto dot = [&](uint32_t a, const double* b) {
        return r[a] * b[0] + r[a + 1] * b[1] + r[a + 2] * b[2];
    };
    const double n[3] = {r[0], r[1], r[2]};
    double h[3] = {double(r[3]) + r[6], double(r[4]) + r[7], double(r[5]) + r[8]};
    const double len = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    for (double& x : h) x /= len;
    return "NoL " + sigDigits(dot(RecordLayout::kL, n), 6) + ", NoV " +
           sigDigits(dot(RecordLayout::kV, n), 6) + ", NoH " +
           sigDigits(dot(RecordLayout::kN, h), 6);
}

struct Measure {
    double approx = 0, bound = 0, error = 0;
    std::string worst;
    size_t samples = 0, unstable = 0;
};

// The error of variant v64 against the full model full64 on the samples (docs/SCENES.md).
Measure measure(const Function& full64, const Function& v64, const SampleSet& s, double floor) {
    static const std::vector<const UlpTable*> tables = {&glibcUlps(), &lavapipeUlps()};
    const RecordLayout lf = RecordLayout::of(full64), lv = RecordLayout::of(v64);
    Measure m;
    std::vector<double> rec(s.stride);
    LaneBounds lb;
    for (size_t i = 0; i < s.count(); ++i) {
        const float* r = s.record(i);
        for (uint32_t k = 0; k < s.stride; ++k) rec[k] = r[k];
        double f[3];
        evaluateF64(full64, rec.data(), f, &lf);
        if (!std::isfinite(f[0]) || !std::isfinite(f[1]) || !std::isfinite(f[2])) continue;
        ++m.samples;
        evaluateWithBounds(v64, r, tables, &lb, &lv);
        // A branch (the horizon rule, a select) within float's rounding of flipping: the float
        // result may be either side's, which no variant changes; as `facet check` does, such a
        // sample carries no float bound (counted, reported).
        bool unstable = false;
        for (uint8_t u : lb.unstable) unstable |= u != 0;
        m.unstable += unstable;
        for (int c = 0; c < 3; ++c) {
            const double den = std::max(std::fabs(f[c]), floor);
            double b = 0;
            if (!unstable)
                for (const auto& t : lb.bound) b = std::max(b, t[c]);
            double a = std::fabs(lb.value[c] - f[c]) / den;
            if (!std::isfinite(lb.value[c])) a = INFINITY;
            const double bb = b / den, e = a + bb;
            m.approx = std::max(m.approx, a);
            m.bound = std::max(m.bound, bb);
            if (e > m.error || (std::isnan(e) && !std::isnan(m.error))) {
                m.error = std::isnan(e) ? INFINITY : e;
                m.worst = "sample " + std::to_string(i) + " (" + regionText(s.region[i]) + ", " +
                          cosines(r) + "), channel " + "rgb"[c];
            }
        }
    }
    return m;
}

std::vector<double> materialValues(const MaterialDecl& mat, const std::vector<IrParam>& params) {
    std::vector<double> values;
    for (size_t i = 0; i < params.size(); ++i) {
        double v[3] = {params[i].default_value[0], params[i].default_value[1],
                       params[i].default_value[2]};
        for (const MaterialArg& a : mat.args)
            if (a.param == static_cast<int>(i))
                for (int c = 0; c < 3; ++c) v[c] = a.evaluated[c];
        for (uint32_t c = 0; c < params[i].lanes(); ++c) values.push_back(v[c]);
    }
    return values;
}

}  // namespace

bool ScenePlan::within() const {
    for (const SceneEntry& e : entries)
        if (!e.candidates[e.chosen].within) return false;
    return true;
}

SampleSet sceneSamples(const ScenePlan& plan, const SceneEntry& e, const Function& fn, size_t count,
                       uint64_t seed) {
    std::vector<ParamSpec> specs = paramSpecs(fn);
    if (!e.material)
        for (ParamSpec& ps : specs)
            for (const SceneRange& r : plan.scene->ranges)
                if (r.name == ps.name) ps.has_range = true, ps.lo = r.lo, ps.hi = r.hi;
    SampleSet s = generateSamples(specs, count, seed);
    for (size_t i = 0; i < s.count(); ++i) {
        float* rec = s.data.data() + i * s.stride;
        bool moved = false;
        if (plan.scene->min_nol > 0)
            moved |= moveOntoEdge(rec, RecordLayout::kL, plan.scene->min_nol);
        if (plan.scene->min_nov > 0)
            moved |= moveOntoEdge(rec, RecordLayout::kV, plan.scene->min_nov);
        if (moved) s.region[i] = kEdgeRegion;
    }
    return s;
}

bool planScene(const Program& p, const std::string& name, const SceneOptions& options,
               ScenePlan* plan, std::string* error) {
    auto it = p.scenes.find(name);
    if (it == p.scenes.end()) {
        std::string names;
        for (const SceneDecl* s : p.scene_order) names += (names.empty() ? "" : ", ") + s->name;
        return *error = "no scene '" + name + "'" +
                        (names.empty() ? std::string(" (the files declare none)")
                                       : " (scenes: " + names + ")"),
               false;
    }
    const SceneDecl& sc = *it->second;
    plan->scene = &sc;
    plan->tolerance = sc.has_tolerance ? sc.tolerance : kDefaultSceneTolerance;
    plan->floor = sc.has_floor ? sc.floor : kDefaultSceneFloor;
    plan->options = options;
    plan->entries.clear();
    plan->shared.clear();
    for (const auto& [n, loc] : sc.materials) {
        SceneEntry e;
        e.name = n;
        if (auto m = p.materials.find(n); m != p.materials.end()) {
            e.material = m->second;
            e.model = m->second->resolved;
        } else {
            e.model = p.models.at(n);
        }
        plan->entries.push_back(std::move(e));
    }
    // Per model: its candidates once (their model-level IR distinct), then each entry of it.
    std::vector<const ModelDecl*> models;
    for (const SceneEntry& e : plan->entries)
        if (std::find(models.begin(), models.end(), e.model) == models.end())
            models.push_back(e.model);
    for (const ModelDecl* m : models) {
        SceneShared sh;
        sh.model = m;
        std::vector<SceneCandidate> cands;
        std::vector<size_t> model_spirv, model_ops;
        std::map<std::string, bool> seen;
        for (Enumerated& en : enumerate(p, *m)) {
            Function fn32 = optimize(lowerModelVariant(*m, Precision::F32, &en.variant));
            if (!seen.emplace(bodyText(fn32), true).second) continue;
            SceneCandidate c;
            c.name = en.name;
            c.changes = en.changes;
            c.variant = std::move(en.variant);
            size_t n = 0;
            if (!spirvCount(fn32, &n, error)) return false;
            model_spirv.push_back(n);
            model_ops.push_back(opCount(fn32));
            cands.push_back(std::move(c));
        }
        for (size_t ei = 0; ei < plan->entries.size(); ++ei) {
            SceneEntry& e = plan->entries[ei];
            if (e.model != m) continue;
            sh.entries.push_back(ei);
            e.candidates = cands;
            const Function full64 = lowerEntry(e, Precision::F64, nullptr);
            const SampleSet s = sceneSamples(*plan, e, full64, options.samples, options.seed);
            for (SceneCandidate& c : e.candidates) {
                Function v32 = lowerEntry(e, Precision::F32, &c.variant);
                if (!spirvCount(v32, &c.spirv, error)) return false;
                c.ops = opCount(v32);
                const Measure mm =
                    measure(full64, lowerEntry(e, Precision::F64, &c.variant), s, plan->floor);
                c.approx_error = mm.approx;
                c.float_bound = mm.bound;
                c.error = mm.error;
                c.worst = mm.worst;
                c.unstable = mm.unstable;
                c.within = mm.error <= plan->tolerance;
                e.samples = mm.samples;
            }
            // The cheapest inside the budget: fewest SPIR-V instructions, then fewest IR
            // operations, then the name (docs/SCENES.md, "The choice").
            auto cheaper = [](const SceneCandidate& a, const SceneCandidate& b) {
                if (a.spirv != b.spirv) return a.spirv < b.spirv;
                if (a.ops != b.ops) return a.ops < b.ops;
                return a.name < b.name;
            };
            bool any = false;
            for (size_t k = 0; k < e.candidates.size(); ++k) {
                if (!e.candidates[k].within) continue;
                if (!any || cheaper(e.candidates[k], e.candidates[e.chosen])) e.chosen = k;
                any = true;
            }
            const SceneCandidate& c = e.candidates[e.chosen];
            const SceneCandidate& w = e.candidates[0];
            if (!any) {
                e.chosen = 0;
                e.why = "no candidate inside the budget (the model as written: error " +
                        sigDigits(w.error, 6) + " > " + sigDigits(plan->tolerance, 6) +
                        "): the model as written, over budget";
            } else if (e.chosen == 0) {
                e.why = "the model as written is the cheapest inside the budget (" +
                        std::to_string(c.spirv) + " SPIR-V instructions, error " +
                        sigDigits(c.error, 6) + " <= " + sigDigits(plan->tolerance, 6) + ")";
            } else {
                e.why = "the cheapest inside the budget: " + std::to_string(c.spirv) +
                        " SPIR-V instructions against " + std::to_string(w.spirv) +
                        " as written, error " + sigDigits(c.error, 6) +
                        " <= " + sigDigits(plan->tolerance, 6);
            }
        }
        // One shader for every entry of the model: the cheapest candidate (model-level cost)
        // inside the budget for all of them; none: as written.
        bool any = false;
        for (size_t k = 0; k < cands.size(); ++k) {
            bool all = true;
            for (size_t ei : sh.entries) all &= plan->entries[ei].candidates[k].within;
            if (!all) continue;
            auto key = [&](size_t x) {
                return std::make_tuple(model_spirv[x], model_ops[x], cands[x].name);
            };
            if (!any || key(k) < key(sh.chosen)) sh.chosen = k;
            any = true;
        }
        if (!any) sh.chosen = 0;
        sh.within = any;
        sh.spirv = model_spirv[sh.chosen];
        sh.spirv_as_written = model_spirv[0];
        sh.ops = model_ops[sh.chosen];
        plan->shared.push_back(std::move(sh));
    }
    std::map<std::string, bool> distinct;
    for (const SceneEntry& e : plan->entries)
        distinct[bodyText(lowerEntry(e, Precision::F32, &e.candidates[e.chosen].variant))] = true;
    plan->distinct_per_material = distinct.size();
    return true;
}

std::vector<Function> sceneFunctions(const ScenePlan& plan, SceneShaders shaders, Precision prec,
                                     bool full) {
    std::vector<Function> out;
    if (shaders == SceneShaders::PerMaterial) {
        for (const SceneEntry& e : plan.entries) {
            Function fn = lowerEntry(e, prec, &e.candidates[e.chosen].variant);
            fn.name = e.name;
            fn.doc = "Scene " + plan.scene->name + ": " + e.name + " as " +
                     e.candidates[e.chosen].name + " (docs/SCENES.md). " + fn.doc;
            out.push_back(std::move(fn));
        }
    } else {
        for (const SceneShared& sh : plan.shared) {
            const SceneEntry& e = plan.entries[sh.entries[0]];
            Function fn =
                optimize(lowerModelVariant(*sh.model, prec, &e.candidates[sh.chosen].variant));
            fn.doc = "Scene " + plan.scene->name + ": model " + sh.model->name + " as " +
                     e.candidates[sh.chosen].name + " (docs/SCENES.md). " + fn.doc;
            out.push_back(std::move(fn));
        }
    }
    if (full)
        for (const SceneEntry& e : plan.entries) {
            Function fn = lowerEntry(e, prec, nullptr);
            fn.name = e.name + "__full";
            out.push_back(std::move(fn));
        }
    return out;
}

std::string sceneJson(const ScenePlan& plan, SceneShaders shaders) {
    nlohmann::ordered_json j;
    j["scene"] = plan.scene->name;
    j["budget"] = {{"tolerance", plan.tolerance},
                   {"floor", plan.floor},
                   {"error",
                    "max over samples and rgb channels of (|v - f| + B(v)) / max(|f|, "
                    "floor): v the variant and f the full model in double, B(v) the "
                    "variant's float error bound (glibc and lavapipe tables)"}};
    j["domain"] = {{"min_nov", plan.scene->min_nov}, {"min_nol", plan.scene->min_nol}};
    nlohmann::ordered_json ranges = nlohmann::ordered_json::array();
    for (const SceneRange& r : plan.scene->ranges)
        ranges.push_back({{"name", r.name}, {"lo", r.lo}, {"hi", r.hi}});
    j["domain"]["ranges"] = ranges;
    j["samples_per_material"] = plan.options.samples;
    j["seed"] = plan.options.seed;
    j["cost"] =
        "SPIR-V instructions of the compute shader after spirv-opt; ties: IR operations, "
        "then the candidate's name";
    j["shaders"] = shaders == SceneShaders::PerMaterial ? "per-material" : "per-model";
    j["distinct_shaders"] =
        shaders == SceneShaders::PerMaterial ? plan.distinct_per_material : plan.shared.size();
    j["within_budget"] = plan.within();
    nlohmann::ordered_json ents = nlohmann::ordered_json::array();
    for (const SceneEntry& e : plan.entries) {
        nlohmann::ordered_json je;
        je["name"] = e.name;
        je["kind"] = e.material ? "material" : "model";
        je["model"] = e.model->name;
        je["samples"] = e.samples;
        je["chosen"] = e.candidates[e.chosen].name;
        je["why"] = e.why;
        nlohmann::ordered_json cs = nlohmann::ordered_json::array();
        for (const SceneCandidate& c : e.candidates) {
            auto num = [](double v) {
                return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
            };
            cs.push_back({{"name", c.name},
                          {"error", num(c.error)},
                          {"approximation_error", num(c.approx_error)},
                          {"float_bound", num(c.float_bound)},
                          {"worst", c.worst},
                          {"unstable_samples", c.unstable},
                          {"spirv_instructions", c.spirv},
                          {"ir_ops", c.ops},
                          {"within_budget", c.within}});
        }
        je["candidates"] = cs;
        ents.push_back(je);
    }
    j["materials"] = ents;
    nlohmann::ordered_json shs = nlohmann::ordered_json::array();
    for (const SceneShared& sh : plan.shared) {
        nlohmann::ordered_json o;
        o["model"] = sh.model->name;
        nlohmann::ordered_json names = nlohmann::ordered_json::array();
        for (size_t ei : sh.entries) names.push_back(plan.entries[ei].name);
        o["entries"] = names;
        o["chosen"] = plan.entries[sh.entries[0]].candidates[sh.chosen].name;
        o["spirv_instructions"] = sh.spirv;
        o["spirv_instructions_as_written"] = sh.spirv_as_written;
        o["ir_ops"] = sh.ops;
        o["within_budget"] = sh.within;
        shs.push_back(o);
    }
    j["per_model"] = shs;
    return j.dump(2) + "\n";
}

std::string sceneMarkdown(const ScenePlan& plan, SceneShaders shaders) {
    std::ostringstream o;
    const SceneDecl& s = *plan.scene;
    o << "# Scene `" << s.name << "`\n\n";
    o << "Budget: relative error " << sigDigits(plan.tolerance, 6) << " with an absolute floor "
      << sigDigits(plan.floor, 6)
      << ": the error of a variant v is the largest (|v - f| + B(v)) / max(|f|, "
      << sigDigits(plan.floor, 6)
      << ") over the samples and rgb channels, f the full model in double and B(v) the "
         "variant's float error bound (docs/SCENES.md).\n\n";
    o << "Domain: NoV >= " << sigDigits(s.min_nov, 6) << ", NoL >= " << sigDigits(s.min_nol, 6);
    for (const SceneRange& r : s.ranges)
        o << ", " << r.name << " in [" << sigDigits(r.lo, 6) << ", " << sigDigits(r.hi, 6) << "]";
    o << "; " << plan.options.samples << " samples per material (seed " << plan.options.seed
      << "), the generator's strata, directions below the least cosines moved onto the "
         "domain's edge.\n\n";
    o << "Cost: SPIR-V instructions of the compute shader after spirv-opt; ties broken by IR "
         "operations, then by name.\n\n";
    o << "Shaders: "
      << (shaders == SceneShaders::PerMaterial ? "one specialized shader per material, "
                                               : "one shader per model, parameters as inputs, ")
      << (shaders == SceneShaders::PerMaterial ? plan.distinct_per_material : plan.shared.size())
      << " distinct (per material: " << plan.distinct_per_material
      << "; per model: " << plan.shared.size() << ").\n\n";
    for (const SceneEntry& e : plan.entries) {
        o << "## " << (e.material ? "Material" : "Model") << " `" << e.name << "` (model `"
          << e.model->name << "`)\n\n";
        o << "Chosen: **" << e.candidates[e.chosen].name << "** — " << e.why << ". " << e.samples
          << " samples; " << e.candidates[e.chosen].unstable
          << " of them within float's rounding of a branch (the horizon rule), where the float "
             "bound is not counted.\n\n";
        o << "| candidate | error | approximation | float bound | SPIR-V | IR ops | inside |\n";
        o << "|---|---|---|---|---|---|---|\n";
        for (size_t k = 0; k < e.candidates.size(); ++k) {
            const SceneCandidate& c = e.candidates[k];
            o << "| " << (k == e.chosen ? "**" + c.name + "**" : c.name) << " | "
              << sigDigits(c.error, 6) << " | " << sigDigits(c.approx_error, 6) << " | "
              << sigDigits(c.float_bound, 6) << " | " << c.spirv << " | " << c.ops << " | "
              << (c.within ? "yes" : "no") << " |\n";
        }
        o << "\n";
    }
    if (shaders == SceneShaders::PerModel) {
        o << "## One shader per model\n\n| model | materials | chosen | SPIR-V (as written) | "
             "inside |\n|---|---|---|---|---|\n";
        for (const SceneShared& sh : plan.shared) {
            std::string names;
            for (size_t ei : sh.entries)
                names += (names.empty() ? "" : ", ") + plan.entries[ei].name;
            o << "| " << sh.model->name << " | " << names << " | "
              << plan.entries[sh.entries[0]].candidates[sh.chosen].name << " | " << sh.spirv << " ("
              << sh.spirv_as_written << ") | " << (sh.within ? "yes" : "no") << " |\n";
        }
        o << "\n";
    }
    return o.str();
}

bool checkScene(const ScenePlan& plan, SceneShaders shaders, const CheckOptions& options,
                std::vector<SceneCheckRow>* rows, std::string* error, CpuArch arch) {
    UnitCode code;
    code.unit.name = "scene_" + plan.scene->name;
    code.f32 = sceneFunctions(plan, shaders, Precision::F32, true);
    code.f64 = sceneFunctions(plan, shaders, Precision::F64, true);
    // Only evaluated (Checker::eval): no running error analysis compiled.
    if (!compileUnitCode(&code, options.cache_dir, error, arch, false)) return false;
    std::unique_ptr<Checker> checker = Checker::create(options, error);
    if (!checker) return false;
    auto index = [&](const std::string& n) {
        for (size_t i = 0; i < code.f32.size(); ++i)
            if (code.f32[i].name == n) return i;
        return code.f32.size();
    };
    for (const SceneEntry& e : plan.entries) {
        const size_t fi = index(e.name + "__full");
        const SampleSet s = sceneSamples(plan, e, code.f32[fi], options.count, options.seed);
        std::vector<double> ref;
        if (!checker->eval(code, fi, s, Backend::Reference, &ref, error)) return false;
        // The shader this entry is shaded with, and its records (per model: the material's
        // values as the parameters).
        size_t si = index(e.name);
        SampleSet rs = s;
        if (shaders == SceneShaders::PerModel) {
            si = index(e.model->name);
            const Function& shader = code.f32[si];
            if (e.material) {
                const std::vector<double> values = materialValues(*e.material, shader.params);
                rs.stride = RecordLayout::kGeometry + static_cast<uint32_t>(values.size());
                rs.columns = sampleColumns(shader.params);
                rs.data.assign(s.count() * rs.stride, 0.0f);
                for (size_t i = 0; i < s.count(); ++i) {
                    std::copy(s.record(i), s.record(i) + RecordLayout::kGeometry,
                              rs.data.begin() + i * rs.stride);
                    for (size_t k = 0; k < values.size(); ++k)
                        rs.data[i * rs.stride + RecordLayout::kGeometry + k] =
                            static_cast<float>(values[k]);
                }
            }
        }
        // Samples where a branch of the full model is within float's rounding of flipping
        // (the horizon rule at NoL ~ 0): either side is a correct float result; skipped, counted.
        static const std::vector<const UlpTable*> tables = {&glibcUlps(), &lavapipeUlps()};
        const Function& full64 = code.f64[fi];
        const RecordLayout lf = RecordLayout::of(full64);
        std::vector<uint8_t> skip(s.count(), 0);
        size_t skipped = 0;
        LaneBounds lb;
        for (size_t i = 0; i < s.count(); ++i) {
            evaluateWithBounds(full64, s.record(i), tables, &lb, &lf);
            for (uint8_t u : lb.unstable) skip[i] |= u != 0;
            skipped += skip[i];
        }
        for (Backend b : {Backend::Vulkan, Backend::Cpu}) {
            if (!checker->available(b)) continue;
            std::vector<double> v;
            if (!checker->eval(code, si, rs, b, &v, error)) return false;
            SceneCheckRow row;
            row.entry = e.name;
            row.backend = backendName(b);
            row.unstable = skipped;
            for (size_t i = 0; i < s.count(); ++i)
                for (int c = 0; c < 3 && !skip[i]; ++c) {
                    const double f = ref[i * 3 + c], x = v[i * 3 + c];
                    if (!std::isfinite(f)) continue;
                    double err = std::fabs(x - f) / std::max(std::fabs(f), plan.floor);
                    if (!std::isfinite(err)) err = INFINITY;
                    if (err > row.error) {
                        row.error = err;
                        row.worst = "sample " + std::to_string(i) + " (" + regionText(s.region[i]) +
                                    ", " + cosines(s.record(i)) + "), channel " + "rgb"[c];
                    }
                }
            row.pass = row.error <= plan.tolerance;
            rows->push_back(row);
        }
    }
    return true;
}

}  // namespace facet::rt
