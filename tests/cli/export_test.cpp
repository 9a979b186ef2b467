// `facet export`: the JSON library round trip, the MaterialX document's structure against
// MaterialX's document rules (nodedefs, implementations, node instances; MaterialX's own
// validation runs in Export.MaterialXValidates, tests/cli/materialx_validate.sh), the glTF asset
// (structure, factors equal to the materials' facet values, everything unmapped reported), and
// an export into an unwritable target leaving nothing.
#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "facet/program.h"
#include "test_util.h"

namespace {

using facet::test::makeTempDir;
using facet::test::readText;
using facet::test::runCommand;
using nlohmann::json;

const std::string kFacet = FACET_BINARY;
const std::string kTests = FACET_TESTS_DIR;

const facet::Program& lib() {
    static auto p = facet::loadProgram({});
    return *p;
}

// Runs `facet export ARGS --format F -o DIR` into a fresh folder; returns the folder.
std::string exportTo(const std::string& format, const std::string& files = "",
                     std::string* out = nullptr) {
    const std::string dir = makeTempDir("facet_export") + "/out";
    std::string text;
    const int rc =
        runCommand(kFacet + " export " + files + " --format " + format + " -o " + dir, &text);
    EXPECT_EQ(rc, 0) << text;
    if (out) *out = text;
    return dir;
}

// ---- a small XML reader: elements with attributes and children (what a .mtlx holds) ----

struct Element {
    std::string tag;
    std::map<std::string, std::string> attrs;
    std::vector<Element> children;
    std::string attr(const std::string& k) const {
        auto it = attrs.find(k);
        return it == attrs.end() ? std::string() : it->second;
    }
};

std::string unescape(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] != '&') {
            out += s[i];
            continue;
        }
        const size_t e = s.find(';', i);
        if (e == std::string::npos) throw std::runtime_error("bad entity");
        const std::string ent = s.substr(i + 1, e - i - 1);
        if (ent == "amp")
            out += '&';
        else if (ent == "lt")
            out += '<';
        else if (ent == "gt")
            out += '>';
        else if (ent == "quot")
            out += '"';
        else if (ent == "apos")
            out += '\'';
        else
            throw std::runtime_error("unknown entity &" + ent + ";");
        i = e;
    }
    return out;
}

// Parses a well-formed document (declaration, comments, elements, attributes in double
// quotes); throws std::runtime_error on anything malformed, mismatched tags included.
struct XmlReader {
    const std::string& s;
    size_t i = 0;
    void ws() {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    }
    void skipMisc() {
        for (;;) {
            ws();
            if (s.compare(i, 4, "<!--") == 0) {
                const size_t e = s.find("-->", i);
                if (e == std::string::npos) throw std::runtime_error("unterminated comment");
                i = e + 3;
            } else if (s.compare(i, 2, "<?") == 0) {
                const size_t e = s.find("?>", i);
                if (e == std::string::npos) throw std::runtime_error("unterminated declaration");
                i = e + 2;
            } else {
                return;
            }
        }
    }
    std::string name() {
        const size_t b = i;
        while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_' ||
                                s[i] == ':' || s[i] == '-' || s[i] == '.'))
            ++i;
        if (b == i) throw std::runtime_error("a name expected at " + std::to_string(b));
        return s.substr(b, i - b);
    }
    Element element() {
        if (s[i] != '<') throw std::runtime_error("'<' expected at " + std::to_string(i));
        ++i;
        Element e;
        e.tag = name();
        for (;;) {
            ws();
            if (s.compare(i, 2, "/>") == 0) {
                i += 2;
                return e;
            }
            if (s[i] == '>') {
                ++i;
                break;
            }
            const std::string k = name();
            ws();
            if (s[i] != '=') throw std::runtime_error("'=' expected after " + k);
            ++i;
            ws();
            if (s[i] != '"') throw std::runtime_error("'\"' expected for " + k);
            const size_t end = s.find('"', i + 1);
            if (end == std::string::npos) throw std::runtime_error("unterminated value");
            if (!e.attrs.emplace(k, unescape(s.substr(i + 1, end - i - 1))).second)
                throw std::runtime_error("duplicate attribute " + k);
            i = end + 1;
        }
        for (;;) {
            skipMisc();
            if (s.compare(i, 2, "</") == 0) {
                i += 2;
                if (name() != e.tag) throw std::runtime_error("mismatched </...> for " + e.tag);
                ws();
                if (s[i] != '>') throw std::runtime_error("'>' expected");
                ++i;
                return e;
            }
            if (i >= s.size()) throw std::runtime_error("unterminated " + e.tag);
            e.children.push_back(element());
        }
    }
    Element document() {
        skipMisc();
        Element root = element();
        skipMisc();
        if (i != s.size()) throw std::runtime_error("content after the root element");
        return root;
    }
};

std::vector<double> numbers(const std::string& v) {
    std::vector<double> out;
    const char* p = v.c_str();
    for (char* end;; p = end) {
        while (*p == ' ' || *p == ',') ++p;
        if (!*p) break;
        out.push_back(std::strtod(p, &end));
        if (end == p) throw std::runtime_error("not a number: " + v);
    }
    return out;
}

const char* mxType(facet::Type t) {
    return t == facet::Type::Rgb ? "color3" : t == facet::Type::Bool ? "boolean" : "float";
}

// ---- JSON ----

TEST(ExportJson, EveryModelAndMaterialWithItsParametersAndLayout) {
    const std::string dir = exportTo("json");
    const json j = json::parse(readText(dir + "/facet_stdlib.json"));
    const facet::Program& p = lib();
    size_t models = 0;
    for (const facet::ModelDecl* m : p.model_order) {
        const json* mj = nullptr;
        for (const json& x : j["models"])
            if (x["name"] == m->name) mj = &x;
        ASSERT_NE(mj, nullptr) << m->name;
        ++models;
        ASSERT_EQ((*mj)["params"].size(), m->params.size()) << m->name;
        // The record layout: 12 geometry floats, then each parameter's lanes in order.
        uint32_t offset = 12;
        for (size_t i = 0; i < m->params.size(); ++i) {
            const facet::ModelParam& mp = m->params[i];
            const json& q = (*mj)["params"][i];
            EXPECT_EQ(q["name"], mp.name);
            EXPECT_EQ(q["type"], facet::typeName(mp.type));
            EXPECT_EQ(q["doc"], mp.doc);
            const int lanes = mp.type == facet::Type::Rgb ? 3 : 1;
            for (int c = 0; c < lanes; ++c) {
                const json& d = lanes == 3 ? q["default"][c] : q["default"];
                const double got = d.is_boolean() ? (d.get<bool>() ? 1 : 0) : d.get<double>();
                EXPECT_EQ(got, mp.value[c]) << m->name << "." << mp.name;
            }
            if (mp.has_range) {
                EXPECT_EQ(q["range"][0].get<double>(), mp.lo);
                EXPECT_EQ(q["range"][1].get<double>(), mp.hi);
            }
            EXPECT_EQ((*mj)["layout"]["offsets"][mp.name].get<uint32_t>(), offset) << mp.name;
            offset += lanes;
        }
        EXPECT_EQ((*mj)["layout"]["floats"].get<uint32_t>(), offset) << m->name;
    }
    EXPECT_EQ(models, j["models"].size());
    ASSERT_EQ(j["materials"].size(), p.material_order.size());
    for (const facet::MaterialDecl* m : p.material_order) {
        bool found = false;
        for (const json& x : j["materials"])
            if (x["name"] == m->name) {
                found = true;
                EXPECT_EQ(x["model"], m->model);
                EXPECT_EQ(x["args"].size(), m->args.size());
                EXPECT_FALSE(x["doc"].get<std::string>().empty()) << m->name << ": cite its data";
            }
        EXPECT_TRUE(found) << m->name;
    }
}

// ---- MaterialX ----

void checkMaterialX(const facet::Program& p, const Element& root, bool stdlib,
                    const std::string& glsl_unit, const std::string& glsl_text) {
    ASSERT_EQ(root.tag, "materialx");
    EXPECT_EQ(root.attr("version"), "1.38");
    std::map<std::string, const Element*> nodedefs, by_node, impls;
    std::set<std::string> names;
    for (const Element& e : root.children) {
        // Names are unique among the root's children (MaterialX: unique within a scope).
        EXPECT_TRUE(names.insert(e.attr("name")).second) << e.attr("name");
        if (e.tag == "nodedef") {
            nodedefs[e.attr("name")] = &e;
            by_node[e.attr("node")] = &e;
        } else if (e.tag == "implementation") {
            impls[e.attr("nodedef")] = &e;
        }
    }
    for (const facet::ModelDecl* m : p.model_order) {
        if (p.isStdlib(m->loc.file) != stdlib) continue;
        const std::string nd = "ND_facet_" + m->name;
        ASSERT_TRUE(nodedefs.count(nd)) << nd;
        const Element& def = *nodedefs[nd];
        EXPECT_EQ(def.attr("node"), "facet_" + m->name);
        std::map<std::string, const Element*> inputs;
        size_t outputs = 0;
        for (const Element& c : def.children) {
            if (c.tag == "input") inputs[c.attr("name")] = &c;
            if (c.tag == "output") {
                ++outputs;
                EXPECT_EQ(c.attr("type"), "color3");
            }
        }
        EXPECT_EQ(outputs, 1u) << nd;
        ASSERT_EQ(inputs.size(), m->params.size()) << nd;
        for (const facet::ModelParam& mp : m->params) {
            ASSERT_TRUE(inputs.count(mp.name)) << nd << "." << mp.name;
            const Element& in = *inputs[mp.name];
            EXPECT_EQ(in.attr("type"), mxType(mp.type)) << mp.name;
            EXPECT_EQ(in.attr("doc"), [&] {
                std::string d = mp.doc;
                for (char& c : d)
                    if (c == '\n') c = ' ';
                return d;
            }()) << mp.name;
            const size_t lanes = mp.type == facet::Type::Rgb ? 3 : 1;
            if (mp.type == facet::Type::Bool) {
                EXPECT_EQ(in.attr("value"), mp.value[0] != 0 ? "true" : "false");
                continue;
            }
            const std::vector<double> v = numbers(in.attr("value"));
            ASSERT_EQ(v.size(), lanes) << mp.name;
            for (size_t c = 0; c < lanes; ++c) EXPECT_EQ(v[c], mp.value[c]) << mp.name;
            if (!mp.has_range) continue;
            const std::vector<double> lo = numbers(in.attr("uimin")),
                                      hi = numbers(in.attr("uimax"));
            ASSERT_EQ(lo.size(), lanes);
            ASSERT_EQ(hi.size(), lanes);
            for (size_t c = 0; c < lanes; ++c) {
                EXPECT_EQ(lo[c], mp.lo) << nd << "." << mp.name << " uimin";
                EXPECT_EQ(hi[c], mp.hi) << nd << "." << mp.name << " uimax";
            }
        }
        // The genglsl implementation names facet's GLSL function, which the emitted file has.
        ASSERT_TRUE(impls.count(nd)) << nd;
        const Element& im = *impls[nd];
        EXPECT_EQ(im.attr("target"), "genglsl");
        EXPECT_EQ(im.attr("file"), "glsl/" + glsl_unit + ".glsl");
        EXPECT_EQ(im.attr("function"), "facet_" + m->name);
        EXPECT_NE(glsl_text.find("vec3 facet_" + m->name + "(FacetGeometry g"), std::string::npos)
            << "the GLSL function " << im.attr("function");
    }
    // Each material: a node instance of its model's node, typed as the nodedef's output, every
    // input on the nodedef with the nodedef's type, the value the material sets.
    size_t instances = 0;
    for (const facet::MaterialDecl* mat : p.material_order) {
        if (p.isStdlib(mat->loc.file) != stdlib) continue;
        const Element* inst = nullptr;
        for (const Element& e : root.children)
            if (e.attr("name") == mat->name) inst = &e;
        ASSERT_NE(inst, nullptr) << mat->name;
        ++instances;
        ASSERT_TRUE(by_node.count(inst->tag)) << mat->name << ": no nodedef for " << inst->tag;
        const Element& def = *by_node[inst->tag];
        EXPECT_EQ(inst->tag, "facet_" + mat->model);
        for (const Element& c : def.children)
            if (c.tag == "output") {
                EXPECT_EQ(inst->attr("type"), c.attr("type")) << mat->name;
            }
        EXPECT_EQ(inst->children.size(), mat->args.size()) << mat->name;
        for (const Element& in : inst->children) {
            const Element* din = nullptr;
            for (const Element& c : def.children)
                if (c.tag == "input" && c.attr("name") == in.attr("name")) din = &c;
            ASSERT_NE(din, nullptr) << mat->name << "." << in.attr("name") << " not on nodedef";
            EXPECT_EQ(in.attr("type"), din->attr("type")) << mat->name << "." << in.attr("name");
            for (const facet::MaterialArg& a : mat->args)
                if (a.name == in.attr("name")) {
                    const std::vector<double> v = numbers(in.attr("value"));
                    for (size_t c = 0; c < v.size(); ++c) EXPECT_EQ(v[c], a.evaluated[c]);
                }
        }
    }
    EXPECT_GT(instances, 0u);
}

TEST(ExportMaterialX, TheLibraryFollowsTheDocumentRules) {
    const std::string dir = exportTo("materialx");
    const std::string glsl = makeTempDir("facet_export_glsl");
    std::string out;
    ASSERT_EQ(runCommand(kFacet + " emit --target glsl -o " + glsl, &out), 0) << out;
    const std::string text = readText(dir + "/facet_stdlib.mtlx");
    Element root;
    ASSERT_NO_THROW(root = XmlReader{text}.document());
    checkMaterialX(lib(), root, true, "facet_stdlib", readText(glsl + "/glsl/facet_stdlib.glsl"));
}

TEST(ExportMaterialX, AUserFileFollowsTheDocumentRules) {
    const std::string file = kTests + "/in/plastic.facet";
    const std::string dir = exportTo("materialx", file);
    const std::string glsl = makeTempDir("facet_export_glsl");
    std::string out;
    ASSERT_EQ(runCommand(kFacet + " emit " + file + " --target glsl -o " + glsl, &out), 0) << out;
    auto p = facet::loadProgram({file});
    Element root;
    ASSERT_NO_THROW(root = XmlReader{readText(dir + "/plastic.mtlx")}.document());
    checkMaterialX(*p, root, false, "plastic", readText(glsl + "/glsl/plastic.glsl"));
}

TEST(ExportMaterialX, TheReaderRejectsMalformedXml) {
    for (const char* bad : {"<materialx><a></b></materialx>", "<materialx a=\"1\" a=\"2\"/>",
                            "<materialx>", "<materialx x=\"&bogus;\"/>", "<m/><n/>"})
        EXPECT_THROW(XmlReader{std::string(bad)}.document(), std::runtime_error) << bad;
}

// ---- glTF ----

TEST(ExportGltf, StandardAndTheMappedModelsMaterialsWithTheirValuesEverythingElseReported) {
    std::string out;
    const std::string dir = exportTo("gltf", "", &out);
    const json j = json::parse(readText(dir + "/facet_stdlib.gltf"));
    // glTF 2.0: asset.version is required; materials[] of objects.
    ASSERT_TRUE(j.contains("asset"));
    EXPECT_EQ(j["asset"]["version"], "2.0");
    ASSERT_TRUE(j["materials"].is_array());
    const facet::Program& p = lib();
    const std::string report = readText(dir + "/facet_stdlib.unmapped.txt");
    std::set<std::string> reported;
    for (const auto& r : j["extras"]["facet"]["unmapped"]) reported.insert(r.get<std::string>());
    std::map<std::string, const json*> mats;
    for (const json& m : j["materials"]) mats[m["name"].get<std::string>()] = &m;
    size_t standard = 0;
    for (const facet::MaterialDecl* mat : p.material_order) {
        // The material's values: its model's defaults, then what it sets.
        std::map<std::string, std::vector<double>> v;
        for (const facet::ModelParam& mp : mat->resolved->params)
            v[mp.name] = {mp.value[0], mp.value[1], mp.value[2]};
        for (const facet::MaterialArg& a : mat->args)
            v[a.name] = {a.evaluated[0], a.evaluated[1], a.evaluated[2]};
        const std::string& model = mat->model;
        if (model != "standard" && model != "metal" && model != "dielectric_ggx") {
            // Not mapped: reported in the asset, the report file and on stdout.
            const std::string line =
                "material " + mat->name + " (" + model + "): its model has no glTF counterpart";
            EXPECT_TRUE(reported.count(line)) << line;
            EXPECT_NE(report.find(line), std::string::npos) << line;
            EXPECT_NE(out.find(line), std::string::npos) << line;
            EXPECT_FALSE(mats.count(mat->name)) << mat->name;
            continue;
        }
        ASSERT_TRUE(mats.count(mat->name)) << mat->name;
        const json& g = *mats[mat->name];
        const json& pbr = g["pbrMetallicRoughness"];
        EXPECT_EQ(g["extras"]["facet"]["model"], model);
        EXPECT_EQ(pbr["roughnessFactor"].get<double>(), v["roughness"][0])
            << "facet's roughness is perceptual, alpha = r^2, as glTF's";
        std::vector<double> base(3);
        if (model == "standard") {
            ++standard;
            base = v["base_color"];
            EXPECT_EQ(pbr["metallicFactor"].get<double>(), v["metallic"][0]);
        } else if (model == "metal") {
            // The conductor Fresnel at normal incidence (Born & Wolf): |(n - 1 + ik)/(n + 1 +
            // ik)|^2.
            for (int c = 0; c < 3; ++c) {
                const long double n = v["n"][c], k = v["k"][c];
                base[c] =
                    static_cast<double>(((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k));
            }
            EXPECT_EQ(pbr["metallicFactor"].get<double>(), 1.0);
        } else {
            base = v["albedo"];
            EXPECT_EQ(pbr["metallicFactor"].get<double>(), 0.0);
            EXPECT_EQ(g["extensions"]["KHR_materials_ior"]["ior"].get<double>(), v["ior"][0]);
        }
        ASSERT_EQ(pbr["baseColorFactor"].size(), 4u);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(pbr["baseColorFactor"][c].get<double>(), base[c], 1e-15) << mat->name;
        EXPECT_EQ(pbr["baseColorFactor"][3].get<double>(), 1.0);
        EXPECT_FALSE(g["extras"]["facet"]["approximations"].empty()) << mat->name;
    }
    EXPECT_GT(standard, 0u) << "the library has materials of standard";
    // Gold's F0 is the familiar gold colour (red > green > blue, red above 0.9).
    const json& gold = (*mats.at("gold"))["pbrMetallicRoughness"]["baseColorFactor"];
    EXPECT_GT(gold[0].get<double>(), 0.9);
    EXPECT_GT(gold[0].get<double>(), gold[1].get<double>());
    EXPECT_GT(gold[1].get<double>(), gold[2].get<double>());
    EXPECT_EQ(j["extensionsUsed"], json::array({"KHR_materials_ior"}));
    // Every model without a counterpart is reported once.
    for (const facet::ModelDecl* m : p.model_order)
        if (m->name != "standard" && m->name != "metal" && m->name != "dielectric_ggx") {
            EXPECT_TRUE(reported.count("model " + m->name +
                                       ": no glTF counterpart (its materials are not exported)"))
                << m->name;
        }
}

TEST(ExportGltf, AParameterWithoutACounterpartIsReported) {
    // A user's material of `standard`; a user model is reported whole.
    const std::string d = makeTempDir("facet_export_user");
    facet::test::writeText(d + "/u.facet",
                           "material red = standard(base_color = (0.9, 0.1, 0.1))\n"
                           "model glow {\n    param g: float in [0, 1] = 0.5\n"
                           "    brdf = lambert(g)\n}\n"
                           "material glowing = glow(g = 0.2)\n");
    std::string out;
    const std::string dir = exportTo("gltf", d + "/u.facet", &out);
    const json j = json::parse(readText(dir + "/u.gltf"));
    ASSERT_EQ(j["materials"].size(), 1u);
    EXPECT_EQ(j["materials"][0]["name"], "red");
    EXPECT_EQ(j["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"],
              json::array({0.9, 0.1, 0.1, 1.0}));
    EXPECT_NE(out.find("model glow: no glTF counterpart"), std::string::npos) << out;
    EXPECT_NE(out.find("material glowing (glow)"), std::string::npos) << out;
}

TEST(ExportGltf, AUserModelMapsThroughItsGltfTraits) {
    // The mapping is the model's own: expressions over its parameters, evaluated in double at
    // the material's values (expected values by hand: 0.8 / 2 = 0.4, sqrt(0.09) = 0.3).
    const std::string d = makeTempDir("facet_export_traits");
    facet::test::writeText(
        d + "/p.facet",
        "@gltf(\"baseColorFactor\", tint * 0.5)\n"
        "@gltf(\"metallicFactor\", 0)\n"
        "@gltf(\"roughnessFactor\", sqrt(alpha), \"facet's alpha is glTF's roughness squared\")\n"
        "@gltf(\"KHR_materials_clearcoat.clearcoatFactor\", coat)\n"
        "@gltf(\"emissiveFactor\", 0)\n"
        "model my_paint {\n"
        "    param tint: rgb in [0, 1] = (0.5, 0.5, 0.5)\n"
        "    param alpha: float in [0.01, 1] = 0.25\n"
        "    param coat: float in [0, 1] = 0\n"
        "    param unused: float in [0, 1] = 0.5\n"
        "    brdf = lambert(tint) * (1 - coat * unused) + microfacet(ggx(alpha), "
        "smith_ggx_correlated(alpha), schlick(0.04))\n"
        "}\n"
        "material car = my_paint(tint = (0.8, 0.2, 0.1), alpha = 0.09, coat = 1)\n"
        "material plain = my_paint()\n");
    std::string out;
    const std::string dir = exportTo("gltf", d + "/p.facet", &out);
    const json j = json::parse(readText(dir + "/p.gltf"));
    ASSERT_EQ(j["materials"].size(), 2u);
    const json& car = j["materials"][0];
    EXPECT_EQ(car["name"], "car");
    const json& pbr = car["pbrMetallicRoughness"];
    ASSERT_EQ(pbr["baseColorFactor"].size(), 4u);
    const double base[3] = {0.4, 0.1, 0.05};
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(pbr["baseColorFactor"][c].get<double>(), base[c]);
    EXPECT_EQ(pbr["baseColorFactor"][3].get<double>(), 1.0);
    EXPECT_EQ(pbr["metallicFactor"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(pbr["roughnessFactor"].get<double>(), 0.3);
    EXPECT_EQ(car["extensions"]["KHR_materials_clearcoat"]["clearcoatFactor"].get<double>(), 1.0);
    EXPECT_EQ(car["emissiveFactor"], json::array({0.0, 0.0, 0.0}));
    EXPECT_EQ(j["extensionsUsed"], json::array({"KHR_materials_clearcoat"}));
    // The defaults for a material that sets nothing.
    EXPECT_DOUBLE_EQ(j["materials"][1]["pbrMetallicRoughness"]["roughnessFactor"].get<double>(),
                     0.5);
    EXPECT_EQ(car["extras"]["facet"]["approximations"],
              json::array({"roughnessFactor: facet's alpha is glTF's roughness squared"}));
    EXPECT_EQ(car["extras"]["facet"]["unmapped"], json::array({"unused"}));
    EXPECT_NE(out.find("material car (my_paint): parameter unused has no glTF counterpart"),
              std::string::npos)
        << out;
    EXPECT_EQ(out.find("model my_paint: no glTF counterpart"), std::string::npos) << out;
    // `facet list --json` shows each mapping as written (whitespace runs as one space).
    std::string listed;
    ASSERT_EQ(runCommand(kFacet + " list --json " + d + "/p.facet 2>&1", &listed), 0) << listed;
    const json lj = json::parse(listed);
    ASSERT_EQ(lj["models"].size(), 1u);
    const json& g = lj["models"][0]["traits"]["gltf"];
    ASSERT_EQ(g.size(), 5u) << g;
    EXPECT_EQ(g[0], json({{"field", "baseColorFactor"}, {"value", "tint * 0.5"}, {"loss", ""}}));
    EXPECT_EQ(g[2], json({{"field", "roughnessFactor"},
                          {"value", "sqrt(alpha)"},
                          {"loss", "facet's alpha is glTF's roughness squared"}}));
}

// ---- the command ----

TEST(ExportCli, AnUnwritableTargetLeavesNothing) {
    // A file where the output folder's parent should be: the export fails, nothing is left.
    const std::string d = makeTempDir("facet_export_fail");
    facet::test::writeText(d + "/blocker", "x");
    for (const char* format : {"json", "materialx", "gltf"}) {
        std::string out;
        EXPECT_EQ(
            runCommand(kFacet + " export --format " + format + " -o " + d + "/blocker/out", &out),
            1)
            << out;
        EXPECT_NE(out.find("facet: error:"), std::string::npos) << out;
        EXPECT_EQ(readText(d + "/blocker"), "x");
        DIR* dd = opendir(d.c_str());
        std::vector<std::string> left;
        while (dirent* e = readdir(dd))
            if (std::string(e->d_name) != "." && std::string(e->d_name) != "..")
                left.push_back(e->d_name);
        closedir(dd);
        EXPECT_EQ(left, std::vector<std::string>{"blocker"}) << format;
    }
}

TEST(ExportCli, UsageErrorsAndHelp) {
    std::string out;
    EXPECT_EQ(runCommand(kFacet + " export --format materialz -o /tmp/x", &out), 2);
    EXPECT_NE(out.find("did you mean 'materialx'"), std::string::npos) << out;
    EXPECT_EQ(runCommand(kFacet + " export --formt json -o /tmp/x", &out), 2);
    EXPECT_NE(out.find("did you mean '--format'"), std::string::npos) << out;
    EXPECT_EQ(runCommand(kFacet + " export --format json", &out), 2) << out;
    EXPECT_EQ(runCommand(kFacet + " export -o /tmp/x", &out), 2) << out;
    EXPECT_EQ(runCommand(kFacet + " export --help", &out), 0);
    EXPECT_NE(out.find("export [FILE...] --format F -o DIR"), std::string::npos) << out;
    // --option=value.
    const std::string dir = makeTempDir("facet_export_eq") + "/o";
    EXPECT_EQ(runCommand(kFacet + " export --format=json --output=" + dir, &out), 0) << out;
    EXPECT_FALSE(readText(dir + "/facet_stdlib.json").empty());
}

// ---- the named materials ----

TEST(Materials, EachConductorsNormalIncidenceReflectanceIsPhysical) {
    // F0 = ((n-1)^2 + k^2)/((n+1)^2 + k^2) (Born & Wolf) from each material's n and k: in (0.3, 1),
    // and for the noble metals the known order of colours (gold and copper redder than blue).
    std::map<std::string, std::vector<double>> f0;
    for (const facet::MaterialDecl* mat : lib().material_order) {
        if (mat->model != "metal") continue;
        std::vector<double> n(3), k(3);
        for (const facet::MaterialArg& a : mat->args)
            for (int c = 0; c < 3; ++c) (a.name == "n" ? n : k)[c] = a.evaluated[c];
        for (int c = 0; c < 3; ++c) {
            const double r =
                ((n[c] - 1) * (n[c] - 1) + k[c] * k[c]) / ((n[c] + 1) * (n[c] + 1) + k[c] * k[c]);
            EXPECT_GT(r, 0.3) << mat->name;
            EXPECT_LT(r, 1.0) << mat->name;
            f0[mat->name].push_back(r);
        }
    }
    for (const char* m : {"gold", "silver", "copper", "aluminium", "chromium", "iron", "titanium"})
        ASSERT_EQ(f0[m].size(), 3u) << m;
    EXPECT_GT(f0["gold"][0] - f0["gold"][2], 0.4);
    EXPECT_GT(f0["copper"][0] - f0["copper"][2], 0.3);
    EXPECT_LT(std::fabs(f0["silver"][0] - f0["silver"][2]), 0.05);
}

// Iron's and titanium's n + i k, derived again here from their sources (the material's doc
// comments): n + i k = sqrt(e) of the permittivity at 630 / 532 / 465 nm.
TEST(Materials, IronAndTitaniumFromTheirSources) {
    auto nk = [&](const std::string& name, int c) {
        double n = -1, k = -1;
        for (const facet::MaterialArg& a : lib().materials.at(name)->args)
            (a.name == "n" ? n : k) = a.evaluated[c];
        return std::complex<double>(n, k);
    };
    const double lambda[3] = {630, 532, 465};
    // Titanium: Rakić et al. 1998, Appl. Opt. 37, 5271, the Lorentz-Drude model (their eq. 3)
    // e(w) = 1 - f0 wp^2 / (w (w + i G0)) + sum_j f_j wp^2 / (w_j^2 - w^2 - i w G_j), with
    // their Ti parameters (eV); hbar w = 1239.841984 eV nm / lambda.
    const double wp = 7.29, f0 = 0.148, g0 = 0.082;
    const double osc[4][3] = {
        {0.899, 2.276, 0.777}, {0.393, 2.518, 1.545}, {0.187, 1.663, 2.509}, {0.001, 1.762, 19.43}};
    for (int c = 0; c < 3; ++c) {
        const double w = 1239.841984 / lambda[c];
        std::complex<double> e = 1.0 - f0 * wp * wp / (w * std::complex<double>(w, g0));
        for (const auto& o : osc)
            e += o[0] * wp * wp / std::complex<double>(o[2] * o[2] - w * w, -w * o[1]);
        const std::complex<double> want = std::sqrt(e), got = nk("titanium", c);
        EXPECT_NEAR(got.real(), want.real(), 6e-5) << "titanium channel " << c;
        EXPECT_NEAR(got.imag(), want.imag(), 6e-5) << "titanium channel " << c;
    }
    // Iron: Palik via Lumerical, the two tabulated rows (nm, e1, e2) around each wavelength.
    const double rows[3][2][3] = {{{631.829, -7.2591, 23.6826}, {627.358, -7.23529, 23.5971}},
                                  {{533.066, -6.63988, 21.4592}, {529.88, -6.61607, 21.3737}},
                                  {{465.849, -6.0683, 19.4068}, {463.415, -6.04448, 19.3213}}};
    for (int c = 0; c < 3; ++c) {
        const auto& a = rows[c][0];
        const auto& b = rows[c][1];
        const double t = (lambda[c] - b[0]) / (a[0] - b[0]);
        const std::complex<double> e(b[1] + t * (a[1] - b[1]), b[2] + t * (a[2] - b[2]));
        const std::complex<double> want = std::sqrt(e), got = nk("iron", c);
        EXPECT_NEAR(got.real(), want.real(), 6e-5) << "iron channel " << c;
        EXPECT_NEAR(got.imag(), want.imag(), 6e-5) << "iron channel " << c;
    }
}

}  // namespace
