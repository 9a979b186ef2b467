// Generator targets as a registry. A target is a name (`facet emit --target NAME`), a line of
// help, its reserved words, and an emit function over one unit. The generator registers its
// own (glsl, cpp, cpp-double, in that order); a layer above may register more (the runtime's
// spirv). Adding a target is its own emitter file and one registration: nothing else names it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "facet/driver.h"
#include "facet/ir.h"

namespace facet {

/// One unit's functions, lowered and optimized once per precision and shared by every target
/// (and every stage above the generator) that asks for them.
class UnitFunctions {
  public:
    explicit UnitFunctions(Unit u) : unit_(std::move(u)) {}
    /// A unit of functions lowered elsewhere (a scene's variants): `of` returns these.
    UnitFunctions(Unit u, std::vector<Function> f32, std::vector<Function> f64);
    const Unit& unit() const { return unit_; }
    /// Terms (and G terms' visibility forms), models, materials, in declaration order.
    const std::vector<Function>& of(Precision p);

  private:
    Unit unit_;
    std::unique_ptr<std::vector<Function>> lowered_[2];
};

struct Target {
    std::string name;     // as `--target` spells it
    std::string summary;  // one line for the help text
    /// Identifiers the target's language reserves. Temporaries and parameters are named
    /// against the union over every target, so a name is the same in every output.
    std::vector<std::string> reserved;
    /// Appends the unit's files for this target, and optionally a line for `summary`.
    /// `selected` lists every target of this run (a target may add a file that needs
    /// another's, as cpp's ABI table needs cpp-double). Throws std::runtime_error on failure.
    std::function<void(UnitFunctions& unit, const std::vector<std::string>& selected,
                       std::vector<OutputFile>* out, std::string* summary)>
        emit;
};

/// emitUnits for one unit of functions lowered elsewhere (UnitFunctions' second constructor).
std::vector<OutputFile> emitFunctions(UnitFunctions& unit, const EmitOptions& opts,
                                      std::string* summary = nullptr);

/// Every registered target, in registration order (the order `--target all` emits them).
const std::vector<Target>& targets();
/// Registers a target defined above the generator; a second target of one name replaces the
/// first (registering twice is harmless).
void registerTarget(Target t);
/// Removes a registered target; false if there was none of that name.
bool unregisterTarget(const std::string& name);
/// The target named `name`, or null.
const Target* findTarget(const std::string& name);
/// The registered names, as "a, b, c" (for messages).
std::string targetNames();

}  // namespace facet
