// `facet export --format gltf`: the materials whose model maps onto glTF 2.0's metallic-roughness
// material (and KHR_materials_ior), as `materials[]` of a minimal asset. Whatever does not map,
// a model, a material or a parameter, is reported: in the returned list (the command prints it
// and writes BASE.unmapped.txt) and in the asset's `extras.facet.unmapped`. What maps with a
// loss (another Fresnel curve, a conductor reduced to its normal-incidence reflectance) is
// reported too, in each material's `extras.facet.approximations`. docs/EXPORT.md has the table.
//
// Which models map, and how, is knowledge about each model: its `@gltf("field", EXPR, "note")`
// traits (docs/LANGUAGE.md), so a user's model maps as the library's do. What glTF's fields
// are is knowledge about the format, kept here (gltfFields).
#include <algorithm>
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "facet/export.h"
#include "facet/lower.h"
#include "facet/semantics.h"

namespace facet {

namespace {

using nlohmann::ordered_json;
using Values = std::map<std::string, std::array<double, 3>>;

// A material's parameter values: the model's defaults, then the material's arguments.
Values valuesOf(const MaterialDecl& mat) {
    Values v;
    for (const ModelParam& mp : mat.resolved->params)
        v[mp.name] = {mp.value[0], mp.value[1], mp.value[2]};
    for (const MaterialArg& a : mat.args)
        if (a.param >= 0)
            v[mat.resolved->params[a.param].name] = {a.evaluated[0], a.evaluated[1],
                                                     a.evaluated[2]};
    return v;
}

ordered_json rgba(const std::array<double, 3>& c) {
    return {c[0], c[1], c[2], 1.0};
}

// A field's value for a material: the model's `@gltf` expression lowered in double and
// evaluated at the material's parameter values (the constant folder's arithmetic).
std::array<double, 3> fieldValue(const ModelDecl& model, size_t field, const Values& v) {
    const Function fn = lowerGltfField(model, field, Precision::F64);
    std::vector<double> x(fn.nodes.size(), 0.0);
    auto at = [&](uint32_t i) { return i == kNone ? 0.0 : x[i]; };
    for (size_t i = 0; i < fn.nodes.size(); ++i) {
        const Node& n = fn.nodes[i];
        if (n.op == Op::Const)
            x[i] = n.value;
        else if (n.op == Op::Param)
            x[i] = v.at(fn.params[n.index / 3].name)[n.index % 3];
        else
            x[i] = evalOp(Precision::F64, n.op, at(n.a), at(n.b), at(n.c));
    }
    std::array<double, 3> out{};
    for (size_t c = 0; c < 3; ++c) out[c] = x[fn.outputs[std::min(c, fn.outputs.size() - 1)]];
    return out;
}

// The parameters an expression reads.
void paramsRead(const Expr& e, std::set<int>* out) {
    if (e.kind == Expr::Kind::Name && e.ref == Ref::Param) out->insert(e.slot);
    for (const auto& a : e.args) paramsRead(*a, out);
}

// Sets `field` of a glTF material from a value: a core field in pbrMetallicRoughness (or the
// material, emissiveFactor), `EXTENSION.field` in the material's extensions.
void setField(const GltfField& f, const std::array<double, 3>& v, ordered_json& mat) {
    const std::string name = f.name;
    const size_t dot = name.find('.');
    ordered_json value =
        f.rgb ? (name == "baseColorFactor" ? rgba(v) : ordered_json{v[0], v[1], v[2]})
              : ordered_json(v[0]);
    if (dot != std::string::npos)
        mat["extensions"][name.substr(0, dot)][name.substr(dot + 1)] = value;
    else if (name == "emissiveFactor")
        mat[name] = value;
    else
        mat["pbrMetallicRoughness"][name] = value;
}

}  // namespace

const std::vector<GltfField>& gltfFields() {
    // glTF 2.0 §5.19 (material, pbrMetallicRoughness) and the ratified KHR material
    // extensions' factors (Khronos glTF repository, extensions/2.0/Khronos/*/README.md).
    static const std::vector<GltfField> f = {
        {"baseColorFactor", true},
        {"metallicFactor", false},
        {"roughnessFactor", false},
        {"emissiveFactor", true},
        {"KHR_materials_ior.ior", false},
        {"KHR_materials_specular.specularFactor", false},
        {"KHR_materials_specular.specularColorFactor", true},
        {"KHR_materials_clearcoat.clearcoatFactor", false},
        {"KHR_materials_clearcoat.clearcoatRoughnessFactor", false},
        {"KHR_materials_anisotropy.anisotropyStrength", false},
        {"KHR_materials_anisotropy.anisotropyRotation", false},
        {"KHR_materials_sheen.sheenColorFactor", true},
        {"KHR_materials_sheen.sheenRoughnessFactor", false},
    };
    return f;
}

const GltfField* findGltfField(const std::string& name) {
    for (const GltfField& f : gltfFields())
        if (name == f.name) return &f;
    return nullptr;
}

std::string exportGltf(const Program& p, bool stdlib, std::vector<std::string>* unmapped) {
    ordered_json j;
    j["asset"] = {{"version", "2.0"}, {"generator", "facet " FACET_VERSION " export"}};
    j["materials"] = ordered_json::array();
    std::vector<std::string> extensions, report;
    for (const Unit& u : unitsOf(p, stdlib)) {
        for (const ModelDecl* m : u.models)
            if (m->traits.gltf.empty())
                report.push_back("model " + m->name +
                                 ": no glTF counterpart (its materials are not exported)");
        for (const MaterialDecl* mat : u.materials) {
            if (!mat->resolved) continue;
            const ModelDecl& model = *mat->resolved;
            if (model.traits.gltf.empty()) {
                report.push_back("material " + mat->name + " (" + model.name +
                                 "): its model has no glTF counterpart");
                continue;
            }
            ordered_json gm;
            gm["name"] = mat->name;
            std::vector<std::string> approx, left;
            std::set<int> read;
            const Values values = valuesOf(*mat);
            for (size_t k = 0; k < model.traits.gltf.size(); ++k) {
                const Traits::Gltf& g = model.traits.gltf[k];
                setField(*findGltfField(g.field), fieldValue(model, k, values), gm);
                if (!g.note.empty()) approx.push_back(g.field + ": " + g.note);
                paramsRead(*g.value, &read);
            }
            for (size_t i = 0; i < model.params.size(); ++i) {
                const ModelParam& mp = model.params[i];
                if (!read.count(static_cast<int>(i))) {
                    left.push_back(mp.name);
                    report.push_back("material " + mat->name + " (" + model.name + "): parameter " +
                                     mp.name + " has no glTF counterpart");
                }
            }
            if (gm.contains("extensions"))
                for (auto e = gm["extensions"].begin(); e != gm["extensions"].end(); ++e)
                    if (std::find(extensions.begin(), extensions.end(), e.key()) ==
                        extensions.end())
                        extensions.push_back(e.key());
            gm["extras"]["facet"] = {{"model", model.name},
                                     {"unmapped", left},
                                     {"approximations", approx},
                                     {"doc", mat->doc}};
            j["materials"].push_back(gm);
        }
    }
    if (!extensions.empty()) j["extensionsUsed"] = extensions;
    j["extras"]["facet"]["unmapped"] = report;
    if (unmapped) unmapped->insert(unmapped->end(), report.begin(), report.end());
    return j.dump(2) + "\n";
}

}  // namespace facet
