// `facet export --format gltf`: the materials whose model maps onto glTF 2.0's metallic-roughness
// material (and KHR_materials_ior), as `materials[]` of a minimal asset. Whatever does not map,
// a model, a material or a parameter, is reported: in the returned list (the command prints it
// and writes BASE.unmapped.txt) and in the asset's `extras.facet.unmapped`. What maps with a
// loss (another Fresnel curve, a conductor reduced to its normal-incidence reflectance) is
// reported too, in each material's `extras.facet.approximations`. docs/EXPORT.md has the table.
//
// The mapping is knowledge about the glTF format, not about a term: it is keyed by the
// models whose whole BRDF has a glTF counterpart (docs/EXPORT.md says why each one does).
#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "facet/export.h"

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

// One model's mapping: the parameters it consumes and how it fills a glTF material.
struct Mapping {
    std::vector<std::string> params;
    std::function<void(const Values&, ordered_json& mat, std::vector<std::string>& approx)> fill;
};

const std::map<std::string, Mapping>& mappings() {
    static const std::map<std::string, Mapping> m = {
        // standard: glTF's own model (GGX, height-correlated Smith, Schlick, f0 = mix(0.04,
        // base_color, metallic)); glTF weights the dielectric's diffuse by (1 - F), facet's
        // standard by (1 - metallic) alone.
        {"standard",
         {{"base_color", "metallic", "roughness"},
          [](const Values& v, ordered_json& mat, std::vector<std::string>& approx) {
              mat["pbrMetallicRoughness"] = {{"baseColorFactor", rgba(v.at("base_color"))},
                                             {"metallicFactor", v.at("metallic")[0]},
                                             {"roughnessFactor", v.at("roughness")[0]}};
              approx.push_back(
                  "diffuse: glTF weights the dielectric diffuse by (1 - F), facet's standard "
                  "by (1 - metallic) only");
          }}},
        // metal: conductor Fresnel from n + i k; glTF's metal is Schlick's curve from
        // baseColor = F0 = ((n - 1)^2 + k^2) / ((n + 1)^2 + k^2), the same at normal incidence.
        {"metal",
         {{"n", "k", "roughness"},
          [](const Values& v, ordered_json& mat, std::vector<std::string>& approx) {
              std::array<double, 3> f0{};
              for (int c = 0; c < 3; ++c) {
                  const double n = v.at("n")[c], k = v.at("k")[c];
                  f0[c] = ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k);
              }
              mat["pbrMetallicRoughness"] = {{"baseColorFactor", rgba(f0)},
                                             {"metallicFactor", 1.0},
                                             {"roughnessFactor", v.at("roughness")[0]}};
              approx.push_back(
                  "n, k: reduced to baseColorFactor = F0 = ((n-1)^2+k^2)/((n+1)^2+k^2); glTF's "
                  "Schlick Fresnel departs from the conductor Fresnel towards grazing");
          }}},
        // dielectric_ggx: Lambert albedo + GGX with the exact dielectric Fresnel of `ior`;
        // glTF: metallic 0, KHR_materials_ior (glTF's f0 = ((ior - 1)/(ior + 1))^2, Schlick).
        {"dielectric_ggx",
         {{"albedo", "ior", "roughness"},
          [](const Values& v, ordered_json& mat, std::vector<std::string>& approx) {
              mat["pbrMetallicRoughness"] = {{"baseColorFactor", rgba(v.at("albedo"))},
                                             {"metallicFactor", 0.0},
                                             {"roughnessFactor", v.at("roughness")[0]}};
              mat["extensions"]["KHR_materials_ior"] = {{"ior", v.at("ior")[0]}};
              approx.push_back(
                  "ior: glTF's Fresnel is Schlick's from f0 = ((ior-1)/(ior+1))^2, facet's the "
                  "exact dielectric Fresnel; glTF weights the diffuse by (1 - F), facet does "
                  "not");
          }}},
    };
    return m;
}

}  // namespace

std::string exportGltf(const Program& p, bool stdlib, std::vector<std::string>* unmapped) {
    ordered_json j;
    j["asset"] = {{"version", "2.0"}, {"generator", "facet " FACET_VERSION " export"}};
    j["materials"] = ordered_json::array();
    std::vector<std::string> extensions, report;
    for (const Unit& u : unitsOf(p, stdlib)) {
        for (const ModelDecl* m : u.models)
            if (!mappings().count(m->name))
                report.push_back("model " + m->name +
                                 ": no glTF counterpart (its materials are not exported)");
        for (const MaterialDecl* mat : u.materials) {
            if (!mat->resolved) continue;
            const std::string& model = mat->resolved->name;
            auto it = mappings().find(model);
            if (it == mappings().end()) {
                report.push_back("material " + mat->name + " (" + model +
                                 "): its model has no glTF counterpart");
                continue;
            }
            ordered_json gm;
            gm["name"] = mat->name;
            std::vector<std::string> approx, left;
            it->second.fill(valuesOf(*mat), gm, approx);
            for (const ModelParam& mp : mat->resolved->params) {
                const auto& used = it->second.params;
                if (std::find(used.begin(), used.end(), mp.name) == used.end()) {
                    left.push_back(mp.name);
                    report.push_back("material " + mat->name + " (" + model + "): parameter " +
                                     mp.name + " has no glTF counterpart");
                }
            }
            if (gm.contains("extensions"))
                for (auto e = gm["extensions"].begin(); e != gm["extensions"].end(); ++e)
                    if (std::find(extensions.begin(), extensions.end(), e.key()) ==
                        extensions.end())
                        extensions.push_back(e.key());
            gm["extras"]["facet"] = {{"model", model},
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
