// `facet export`: the library's models and materials in formats other tools read. JSON (the
// whole library with its metadata), MaterialX (a nodedef per model, a genglsl implementation
// pointing at facet's GLSL function, a node instance per material) and glTF 2.0 (the models that
// map onto pbrMetallicRoughness and its KHR extensions; everything that does not map is
// reported, never dropped silently). docs/EXPORT.md has the mapping table.
#pragma once

#include <string>
#include <vector>

#include "facet/driver.h"
#include "facet/files.h"
#include "facet/program.h"

namespace facet {

enum class ExportFormat { Json, MaterialX, Gltf };

/// "json", "materialx", "gltf"; false for another name.
bool parseExportFormat(const std::string& name, ExportFormat* out);
/// The names parseExportFormat accepts.
std::vector<std::string> exportFormatNames();

/// What an export produced: the files (relative to the output folder) and, one line each, what
/// did not map onto the format (empty for JSON and MaterialX, which carry everything).
struct ExportResult {
    std::vector<FileContents> files;
    std::vector<std::string> unmapped;
};

/// The exported library: `stdlib` true for the standard library, false for the user's files
/// (units as unitsOf names them). `base` names the files: BASE.json, BASE.mtlx, BASE.gltf (+
/// BASE.unmapped.txt for glTF).
ExportResult exportLibrary(const Program& p, ExportFormat format, bool stdlib,
                           const std::string& base);

/// The pieces, for tests.
std::string exportJson(const Program& p, bool stdlib);
std::string exportMaterialX(const Program& p, bool stdlib);
/// A glTF 2.0 material field a model's `@gltf("name", EXPR)` can set: `name` is the field's
/// name in the core material's `pbrMetallicRoughness` (or the material itself, for
/// emissiveFactor), or `EXTENSION.field` for a KHR material extension's field.
struct GltfField {
    const char* name;
    bool rgb;  // an RGB colour (written RGBA for baseColorFactor), else a float
};
const std::vector<GltfField>& gltfFields();
/// The field of that name, or null.
const GltfField* findGltfField(const std::string& name);

/// glTF 2.0 JSON; each thing that does not map is appended to `unmapped`.
std::string exportGltf(const Program& p, bool stdlib, std::vector<std::string>* unmapped);

}  // namespace facet
