// Scenes (docs/SCENES.md): per material of a scene, the variants its terms allow (each declared
// approximation of a term, in either direction; a top-level lobe dropped), each one's error over
// the scene's domain against the full model and its cost; the cheapest inside the budget is
// chosen, deterministically. `facet emit --scene`, `facet check --scene`, `facet bench --scene`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/driver.h"
#include "facet/lower.h"
#include "facet/program.h"
#include "facet/runtime/check.h"
#include "facet/runtime/samples.h"

namespace facet::rt {

/// A scene without `tolerance` / `floor` gets these (docs/SCENES.md).
inline constexpr double kDefaultSceneTolerance = 1e-2;
inline constexpr double kDefaultSceneFloor = 1e-3;
/// The most combinations of swaps and drops measured per model; beyond it, one change at a time.
inline constexpr size_t kMaxSceneCombinations = 256;

struct SceneOptions {
    size_t samples = 4096;  // per material, in the scene's domain
    uint64_t seed = 1;
};

struct SceneCandidate {
    std::string
        name;  // "as written", or its changes: "dielectric -> schlick; drop lobe 1 (lambert)"
    size_t changes = 0;
    ModelVariant variant;
    double approx_error = 0;  // max |v - f| / max(|f|, floor): v the variant, f the full model
    double float_bound = 0;   // max B(v) / max(|f|, floor): v's float evaluation error bound
    double error = 0;         // max (|v - f| + B(v)) / max(|f|, floor): what the budget bounds
    std::string worst;        // where `error` is largest: the sample's region and channel
    size_t unstable = 0;      // samples where a branch may flip in float: no float bound there
    size_t spirv = 0;         // instructions of the compute shader after spirv-opt (the cost)
    size_t ops = 0;           // IR operations after optimize (the tie-break)
    bool within = false;      // error <= the scene's tolerance
};

/// One listed material (or model: its parameters free over the domain's ranges).
struct SceneEntry {
    std::string name;
    const MaterialDecl* material = nullptr;  // null where a model is listed
    const ModelDecl* model = nullptr;
    size_t samples = 0;                      // in the domain, where the full model is finite
    std::vector<SceneCandidate> candidates;  // [0]: the model as written
    size_t chosen = 0;
    std::string why;
};

/// One shader per model of the scene, its parameters as inputs (`--scene-shaders per-model`):
/// the cheapest candidate inside the budget for every entry of that model.
struct SceneShared {
    const ModelDecl* model = nullptr;
    std::vector<size_t> entries;  // indices into ScenePlan::entries
    size_t chosen = 0;            // candidate index (the same enumeration for every entry)
    size_t spirv = 0, ops = 0;    // of the unspecialized variant
    size_t spirv_as_written = 0;  // of the model as written, unspecialized
    bool within = false;
};

struct ScenePlan {
    const SceneDecl* scene = nullptr;
    double tolerance = 0, floor = 0;
    SceneOptions options;
    std::vector<SceneEntry> entries;
    std::vector<SceneShared> shared;
    size_t distinct_per_material = 0;  // distinct specialized shaders
    bool within() const;               // every chosen candidate inside the budget
};

/// Plans the scene `name` of `p`. False with *error for an unknown scene or a failed compile.
bool planScene(const Program& p, const std::string& name, const SceneOptions& options,
               ScenePlan* plan, std::string* error);

/// How `facet emit --scene` shades: one specialized shader per material, or one per model.
enum class SceneShaders : uint8_t { PerMaterial, PerModel };

/// `--scene-shaders per-material|per-model`; false for another word.
inline bool parseSceneShaders(const std::string& s, SceneShaders* out) {
    if (s == "per-material") return *out = SceneShaders::PerMaterial, true;
    if (s == "per-model") return *out = SceneShaders::PerModel, true;
    return false;
}

/// The functions the scene needs, optimized, in precision `prec`: per material its chosen
/// variant specialized (named as the material), or per model its shared variant (named as the
/// model). With `full`, each entry's full model as written follows, named NAME__full.
std::vector<Function> sceneFunctions(const ScenePlan& plan, SceneShaders shaders, Precision prec,
                                     bool full = false);

/// The samples of an entry: generated (samples.h) over the entry's parameters, the directions
/// below the domain's least cosines moved onto its edge (docs/SCENES.md).
SampleSet sceneSamples(const ScenePlan& plan, const SceneEntry& e, const Function& fn, size_t count,
                       uint64_t seed);

/// scene.json and scene.md: per entry the candidates, each's error and cost, the choice and why.
std::string sceneJson(const ScenePlan& plan, SceneShaders shaders);
std::string sceneMarkdown(const ScenePlan& plan, SceneShaders shaders);

/// `facet check --scene`: the chosen variants compiled and run on every backend asked for
/// (lavapipe, the CPU float code) on `count` samples of the domain and compared against the
/// full models' double reference; one row per entry and backend.
struct SceneCheckRow {
    std::string entry;
    std::string backend;
    double error = 0;  // max |v - f| / max(|f|, floor)
    std::string worst;
    size_t unstable = 0;  // samples skipped: a branch of the full model may flip in float
    bool pass = false;
};
bool checkScene(const ScenePlan& plan, SceneShaders shaders, const CheckOptions& options,
                std::vector<SceneCheckRow>* rows, std::string* error,
                CpuArch arch = defaultCpuArch());

}  // namespace facet::rt
