// `facet export --format json`: the library with its metadata (the content of
// `facet list --json`) plus, per model, its record layout (facet/layout.h). Also the format
// names and exportLibrary, which puts each format's text into its files.
#include <nlohmann/json.hpp>

#include "facet/export.h"
#include "facet/layout.h"

namespace facet {

bool parseExportFormat(const std::string& name, ExportFormat* out) {
    if (name == "json")
        *out = ExportFormat::Json;
    else if (name == "materialx")
        *out = ExportFormat::MaterialX;
    else if (name == "gltf")
        *out = ExportFormat::Gltf;
    else
        return false;
    return true;
}

std::vector<std::string> exportFormatNames() {
    return {"materialx", "gltf", "json"};
}

std::string exportJson(const Program& p, bool stdlib) {
    using nlohmann::ordered_json;
    ordered_json j =
        ordered_json::parse(listProgramJson(p, stdlib ? ListScope::Library : ListScope::User));
    // The record layout of each model: where its parameters' lanes sit in a sample record.
    for (ordered_json& mj : j["models"]) {
        const ModelDecl* m = p.models.at(mj["name"].get<std::string>());
        std::vector<IrParam> params;
        for (const ModelParam& mp : m->params) {
            IrParam ip;
            ip.name = mp.name;
            ip.type = mp.type;
            params.push_back(ip);
        }
        const RecordLayout layout(params, false);
        ordered_json offsets = ordered_json::object();
        for (size_t i = 0; i < params.size(); ++i) offsets[params[i].name] = layout.offset[i];
        mj["layout"] = {{"floats", layout.floats},
                        {"offsets", offsets},
                        {"columns", RecordLayout::columns(params)}};
    }
    return j.dump(2) + "\n";
}

ExportResult exportLibrary(const Program& p, ExportFormat format, bool stdlib,
                           const std::string& base) {
    ExportResult r;
    switch (format) {
        case ExportFormat::Json:
            r.files.push_back({base + ".json", exportJson(p, stdlib)});
            break;
        case ExportFormat::MaterialX:
            r.files.push_back({base + ".mtlx", exportMaterialX(p, stdlib)});
            break;
        case ExportFormat::Gltf: {
            std::string gltf = exportGltf(p, stdlib, &r.unmapped);
            std::string report;
            for (const std::string& u : r.unmapped) report += u + "\n";
            r.files.push_back({base + ".gltf", std::move(gltf)});
            r.files.push_back({base + ".unmapped.txt", std::move(report)});
            break;
        }
    }
    return r;
}

}  // namespace facet
