// The registry of generator targets, and the generator's own four.
#include <stdexcept>

#include "emit_common.h"
#include "facet/emit.h"
#include "facet/target.h"

namespace facet {

UnitFunctions::UnitFunctions(Unit u, std::vector<Function> f32, std::vector<Function> f64)
    : unit_(std::move(u)) {
    lowered_[0] = std::make_unique<std::vector<Function>>(std::move(f32));
    lowered_[1] = std::make_unique<std::vector<Function>>(std::move(f64));
}

const std::vector<Function>& UnitFunctions::of(Precision p) {
    auto& slot = lowered_[p == Precision::F32 ? 0 : 1];
    if (!slot) slot = std::make_unique<std::vector<Function>>(functionsOf(unit_, p));
    return *slot;
}

namespace {

bool isSelected(const std::vector<std::string>& selected, const char* name) {
    for (const std::string& s : selected)
        if (s == name) return true;
    return false;
}

bool isEvaluated(const Function& fn) {
    return fn.kind == Function::Kind::Model || fn.kind == Function::Kind::Material;
}

std::vector<Target>& registry() {
    static std::vector<Target> r = [] {
        std::vector<Target> t;
        t.push_back({"glsl", "GLSL 450: glsl/<unit>.glsl, and per model glsl/<name>.comp, .frag",
                     glslReservedWords(),
                     [](UnitFunctions& u, const std::vector<std::string>&,
                        std::vector<OutputFile>* out, std::string*) {
                         const auto& f32 = u.of(Precision::F32);
                         const std::string& name = u.unit().name;
                         out->push_back({"glsl/" + name + ".glsl", emitGlslLibrary(name, f32)});
                         for (const Function& fn : f32) {
                             if (!isEvaluated(fn)) continue;
                             out->push_back({"glsl/" + fn.name + ".comp", emitGlslCompute(fn)});
                             out->push_back({"glsl/" + fn.name + ".frag", emitGlslFragment(fn)});
                         }
                     }});
        t.push_back({"cpp", "C++17 float: cpp/<unit>.h (and cpp/<unit>_abi.cpp with cpp-double)",
                     cppReservedWords(),
                     [](UnitFunctions& u, const std::vector<std::string>& selected,
                        std::vector<OutputFile>* out, std::string*) {
                         const auto& f32 = u.of(Precision::F32);
                         const std::string& name = u.unit().name;
                         out->push_back({"cpp/" + name + ".h", emitCppHeader(name, f32)});
                         // The ABI table includes the double header: only with cpp-double.
                         if (isSelected(selected, "cpp-double"))
                             out->push_back({"cpp/" + name + "_abi.cpp", emitCppAbi(name, f32)});
                     }});
        t.push_back({"cpp-double",
                     "C++17 double reference: cpp-double/<unit>_double.h",
                     {},
                     [](UnitFunctions& u, const std::vector<std::string>&,
                        std::vector<OutputFile>* out, std::string*) {
                         const std::string& name = u.unit().name;
                         out->push_back({"cpp-double/" + name + "_double.h",
                                         emitCppHeader(name, u.of(Precision::F64))});
                     }});
        t.push_back({"cpp-bounds",
                     "C++17 running error analysis (facet check's tolerances), compiled: "
                     "cpp-bounds/<unit>_bounds.cpp",
                     {},
                     [](UnitFunctions& u, const std::vector<std::string>&,
                        std::vector<OutputFile>* out, std::string*) {
                         const std::string& name = u.unit().name;
                         out->push_back({"cpp-bounds/" + name + "_bounds.cpp",
                                         emitCppBounds(name, u.of(Precision::F64))});
                     }});
        return t;
    }();
    return r;
}

}  // namespace

const std::vector<Target>& targets() {
    return registry();
}

void registerTarget(Target t) {
    for (Target& existing : registry())
        if (existing.name == t.name) {
            existing = std::move(t);
            return;
        }
    registry().push_back(std::move(t));
}

bool unregisterTarget(const std::string& name) {
    auto& r = registry();
    for (auto it = r.begin(); it != r.end(); ++it)
        if (it->name == name) {
            r.erase(it);
            return true;
        }
    return false;
}

const Target* findTarget(const std::string& name) {
    for (const Target& t : registry())
        if (t.name == name) return &t;
    return nullptr;
}

std::string targetNames() {
    std::string s;
    const auto& r = registry();
    for (size_t i = 0; i < r.size(); ++i) s += (i == 0 ? "" : ", ") + r[i].name;
    return s;
}

namespace {

std::vector<std::string> selectedTargets(const EmitOptions& opts) {
    std::vector<std::string> selected = opts.targets;
    if (selected.empty())
        for (const Target& t : registry()) selected.push_back(t.name);
    for (const std::string& s : selected)
        if (!findTarget(s))
            throw std::invalid_argument("unknown target '" + s + "' (one of " + targetNames() +
                                        ")");
    return selected;
}

}  // namespace

std::vector<OutputFile> emitFunctions(UnitFunctions& unit, const EmitOptions& opts,
                                      std::string* summary) {
    const std::vector<std::string> selected = selectedTargets(opts);
    std::vector<OutputFile> out;
    for (const Target& t : registry())
        if (isSelected(selected, t.name.c_str())) t.emit(unit, selected, &out, summary);
    return out;
}

std::vector<OutputFile> emitUnits(const std::vector<Unit>& units, const EmitOptions& opts,
                                  std::string* summary) {
    const std::vector<std::string> selected = selectedTargets(opts);
    std::vector<OutputFile> out;
    for (const Unit& u : units) {
        UnitFunctions fns(u);
        // Registration order, whatever order the targets were asked for in.
        for (const Target& t : registry())
            if (isSelected(selected, t.name.c_str())) t.emit(fns, selected, &out, summary);
    }
    return out;
}

}  // namespace facet
