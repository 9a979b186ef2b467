// The GLSL 450 emitter. Every float temporary is `precise`: glslang then marks each operation
// NoContraction, which keeps lavapipe (and any other driver) from fusing a*b+c into an FMA or
// re-associating sums, so the GPU rounds exactly like the CPU variant.
#include <string>

#include "emit_common.h"
#include "facet/emit.h"
#include "facet/layout.h"
#include "facet/sweep.h"

namespace facet {

const Spelling& glslSpelling() {
    static const Spelling s = [] {
        Spelling x;
        auto set = [&](Op op, const char* f) { x.call[static_cast<int>(op)] = f; };
        set(Op::Sqrt, "sqrt"), set(Op::Exp, "exp"), set(Op::Exp2, "exp2"), set(Op::Log, "log");
        set(Op::Log2, "log2"), set(Op::Abs, "abs");
        // The shared semantics (prelude.glsl): NaN-ignoring min/max, pow(0, 0) = 1, one erf.
        set(Op::Pow, "facet_pow"), set(Op::Erf, "facet_erf"), set(Op::Min, "facet_min");
        set(Op::Max, "facet_max");
        x.f32_suffix = "";
        x.declare = [](bool is_bool, const std::string& type) {
            return is_bool ? std::string("bool ") : "precise " + type + " ";
        };
        return x;
    }();
    return s;
}

const std::vector<std::string>& glslReservedWords() {
    // GLSL 4.50 keywords, reserved words and the built-in functions a temporary could shadow.
    static const std::vector<std::string> words = {
        "attribute", "const",     "uniform",   "varying",       "buffer",     "shared",
        "coherent",  "volatile",  "restrict",  "readonly",      "writeonly",  "layout",
        "centroid",  "flat",      "smooth",    "noperspective", "patch",      "sample",
        "break",     "continue",  "do",        "for",           "while",      "switch",
        "case",      "default",   "if",        "else",          "subroutine", "in",
        "out",       "inout",     "float",     "double",        "int",        "void",
        "bool",      "true",      "false",     "invariant",     "precise",    "discard",
        "return",    "mat2",      "mat3",      "mat4",          "vec2",       "vec3",
        "vec4",      "ivec2",     "ivec3",     "ivec4",         "bvec2",      "bvec3",
        "bvec4",     "uint",      "uvec2",     "uvec3",         "uvec4",      "lowp",
        "mediump",   "highp",     "precision", "struct",        "common",     "partition",
        "active",    "asm",       "class",     "union",         "enum",       "typedef",
        "template",  "this",      "resource",  "goto",          "inline",     "noinline",
        "public",    "static",    "extern",    "external",      "interface",  "long",
        "short",     "half",      "fixed",     "unsigned",      "superp",     "input",
        "output",    "hvec2",     "hvec3",     "hvec4",         "fvec2",      "fvec3",
        "fvec4",     "filter",    "sizeof",    "cast",          "namespace",  "using",
        "sqrt",      "exp",       "exp2",      "log",           "log2",       "pow",
        "abs",       "min",       "max",       "clamp",         "mix",        "dot",
        "cross",     "normalize", "length",    "sign",          "floor",      "ceil",
        "fract",     "mod",       "step",      "sin",           "cos",        "tan",
        "radians",   "degrees",   "reflect",   "refract",       "distance",   "all",
        "any",       "not",
    };
    return words;
}

namespace {

const std::vector<std::string> kHarnessNames = {"g", "i",  "b",  "o",   "f",
                                                "t", "tl", "r2", "nol", "main"};

std::vector<std::string> paramNames(const Function& fn) {
    Namer namer(kHarnessNames);
    std::vector<std::string> names;
    for (const IrParam& p : fn.params) names.push_back(namer.unique(p.name));
    return names;
}

const char* glslType(Type t) {
    return t == Type::Rgb ? "vec3" : (t == Type::Bool ? "bool" : "float");
}

std::string glslFunction(const Function& fn) {
    std::vector<std::string> pnames = paramNames(fn);
    Syntax syn;
    syn.spelling = &glslSpelling();
    syn.precision = Precision::F32;
    syn.float_type = "float";
    syn.input = [](uint32_t idx) {
        static const char* v[] = {"N", "L", "V", "T"};
        static const char* c[] = {"x", "y", "z"};
        return std::string("g.") + v[idx / 3] + "." + c[idx % 3];
    };
    syn.param = [&](uint32_t p, uint32_t lane) {
        static const char* c[] = {"r", "g", "b"};
        return fn.params[p].type == Type::Rgb ? pnames[p] + "." + c[lane] : pnames[p];
    };
    std::vector<std::string> taken = pnames;
    taken.push_back("g");
    BodyPrinter body(fn, syn, taken);

    bool rgb = fn.outputs.size() == 3;
    std::string out = docComment(fn.doc, "");
    out += std::string(rgb ? "vec3 " : "float ") + glslFunctionName(fn) + "(FacetGeometry g";
    for (size_t i = 0; i < fn.params.size(); ++i)
        out += std::string(", ") + glslType(fn.params[i].type) + " " + pnames[i];
    out += ") {\n";
    if (fn.guard != kNone) {
        out += body.statements({fn.guard});
        out += "    // The horizon rule: no light from below, none seen from below.\n";
        out += "    if (!" + body.ref(fn.guard) + ") return vec3(0.0);\n";
    }
    out += body.statements(fn.outputs);
    // The results go through precise temporaries too: an expression in a return statement is
    // not covered by `precise`, and lavapipe then turns x / c into x * (1 / c).
    static const char* lanes[] = {"f_r", "f_g", "f_b"};
    std::string ret;
    for (size_t c = 0; c < fn.outputs.size(); ++c) {
        std::string e = body.ref(fn.outputs[c]);
        bool plain = true;
        for (char ch : e)
            plain =
                plain && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.');
        if (!plain) {
            std::string name = std::string("facet_") + (rgb ? lanes[c] : "f");
            out += "    precise float " + name + " = " + e + ";\n";
            e = name;
        }
        ret += (c ? ", " : "") + e;
    }
    out += rgb ? "    return vec3(" + ret + ");\n" : "    return " + ret + ";\n";
    out += "}\n";
    return out;
}

/// For a model with parameters: a struct of them, a function returning the declared defaults
/// and an overload taking the struct (the C++ header's model_x_params, in GLSL).
std::string glslParamStruct(const Function& fn) {
    if (fn.kind != Function::Kind::Model || fn.params.empty()) return "";
    const std::vector<std::string> pnames = paramNames(fn);
    const std::string name = glslFunctionName(fn), type = name + "_params";
    std::string out = "/// The parameters of " + name + ".\n";
    out += "struct " + type + " {\n";
    for (size_t i = 0; i < fn.params.size(); ++i)
        out += paramDocComment(fn.params[i], "    ") + "    " + glslType(fn.params[i].type) + " " +
               pnames[i] + ";\n";
    out += "};\n\n/// The declared defaults of " + name + "'s parameters.\n";
    out += type + " " + type + "_default() {\n    return " + type + "(";
    for (size_t i = 0; i < fn.params.size(); ++i) {
        const IrParam& p = fn.params[i];
        const double* d = p.default_value;
        out += i ? ", " : "";
        if (p.type == Type::Rgb)
            out += "vec3(" + floatLiteral(d[0], Precision::F32, "") + ", " +
                   floatLiteral(d[1], Precision::F32, "") + ", " +
                   floatLiteral(d[2], Precision::F32, "") + ")";
        else if (p.type == Type::Bool)
            out += d[0] != 0 ? "true" : "false";
        else
            out += floatLiteral(d[0], Precision::F32, "");
    }
    out += ");\n}\n\n/// " + name + " with its parameters from a table.\n";
    out += std::string(fn.outputs.size() == 3 ? "vec3 " : "float ") + name + "(FacetGeometry g, " +
           type + " p) {\n    return " + name + "(g";
    for (const std::string& n : pnames) out += ", p." + n;
    return out + ");\n}\n";
}

std::string callOf(const Function& fn) {
    std::vector<std::string> pnames = paramNames(fn);
    std::string call = glslFunctionName(fn) + "(g";
    for (const std::string& n : pnames) call += ", " + n;
    call += ")";
    return fn.outputs.size() == 1 ? "vec3(" + call + ")" : call;  // a float term fills all three
}

}  // namespace

std::string glslFunctionName(const Function& fn) {
    switch (fn.kind) {
        case Function::Kind::Model:
            return "facet_" + Namer::sanitize(fn.name);
        case Function::Kind::Material:
            return "facet_material_" + Namer::sanitize(fn.name);
        default:
            return "facet_term_" + Namer::sanitize(fn.name);
    }
}

std::string generatedBanner(const std::string& comment, const std::string& unit) {
    return comment + " Generated by facet " FACET_VERSION " from " + unit + ". Do not edit.\n";
}

std::string emitGlslLibrary(const std::string& unit, const std::vector<Function>& fns) {
    std::string guard = "FACET_" + Namer::sanitize(unit) + "_GLSL";
    for (char& c : guard) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    std::string out = generatedBanner("//", unit);
    out += "// Include after `#version 450`. Functions return the BRDF in 1/sr.\n";
    out += "#ifndef " + guard + "\n#define " + guard + "\n\n";
    out += templateText("glsl/prelude.glsl") + "\n";
    for (const Function& fn : fns) {
        out += glslFunction(fn) + "\n";
        if (std::string st = glslParamStruct(fn); !st.empty()) out += st + "\n";
    }
    out += "#endif\n";
    return out;
}

namespace {

// Host float k of the record in the compute harness, which loads the device record
// (RecordLayout::deviceLane) as whole vec4s facet_r0, ...
std::string recordLane(const RecordLayout& layout, uint32_t k) {
    static const char* c[] = {"x", "y", "z", "w"};
    const uint32_t d = layout.deviceLane(k);
    return "facet_r" + std::to_string(d / 4) + "." + c[d % 4];
}

// The compute harness's loads: the record's vec4 texels, then the geometry from them.
std::string loadRecord(const Function& fn) {
    const uint32_t vec4s = RecordLayout::of(fn).deviceRecordFloats() / 4;
    std::string out;
    for (uint32_t v = 0; v < vec4s; ++v)
        out += "    vec4 facet_r" + std::to_string(v) + " = texelFetch(facet_in, int(b + " +
               std::to_string(v) + "u));\n";
    return out;
}

// A shader's text with the generated banner after its `#version` line, which must come first.
std::string withBanner(const std::string& text, const std::string& unit) {
    const size_t nl = text.find('\n');
    return text.substr(0, nl + 1) + generatedBanner("//", unit) + text.substr(nl + 1);
}

std::string loadGeometry(const RecordLayout& layout) {
    std::string out;
    const char* names[] = {"N", "L", "V", "T"};
    for (uint32_t v = 0; v < 4; ++v) {
        out += std::string("    g.") + names[v] + " = vec3(";
        if (v == 3 && !layout.reads_tangent) {
            out += "0.0);  // not read: the device record has no T\n";
            continue;
        }
        for (uint32_t k = 0; k < 3; ++k) out += (k ? ", " : "") + recordLane(layout, v * 3 + k);
        out += ");\n";
    }
    return out;
}

}  // namespace

static std::string loadParams(const Function& fn, bool fragment) {
    std::vector<std::string> pnames = paramNames(fn);
    std::string out;
    const RecordLayout layout = RecordLayout::of(fn);
    for (size_t i = 0; i < fn.params.size(); ++i) {
        const IrParam& p = fn.params[i];
        const uint32_t off = layout.offset[i];
        std::string at = fragment ? "facet_scene.params[" + std::to_string(i) + "]" : "";
        auto in = [&](uint32_t k) { return recordLane(layout, off + k); };
        out += std::string("    ") + glslType(p.type) + " " + pnames[i] + " = ";
        if (p.type == Type::Rgb)
            out += fragment ? at + ".xyz" : "vec3(" + in(0) + ", " + in(1) + ", " + in(2) + ")";
        else if (p.type == Type::Bool)
            out += (fragment ? at + ".x" : in(0)) + " != 0.0";
        else
            out += fragment ? at + ".x" : in(0);
        out += ";\n";
    }
    return out;
}

std::string emitGlslCompute(const Function& fn) {
    std::string text = fillTemplate(templateText("glsl/compute.glsl"),
                                    {{"NAME", fn.name},
                                     {"PRELUDE", templateText("glsl/prelude.glsl")},
                                     {"FUNCTION", glslFunction(fn)},
                                     {"LOAD_RECORD", loadRecord(fn)},
                                     {"LOAD_GEOMETRY", loadGeometry(RecordLayout::of(fn))},
                                     {"LOAD_PARAMS", loadParams(fn, false)},
                                     {"CALL", callOf(fn)}});
    return withBanner(text, fn.name);
}

namespace {

// The sweep harness's record: its vec4s from the generated floats.
std::string loadSweepRecord(const Function& fn) {
    const RecordLayout layout = RecordLayout::of(fn);
    const uint32_t vec4s = layout.deviceRecordFloats() / 4;
    std::string out;
    for (uint32_t v = 0; v < vec4s; ++v) {
        out += "        vec4 facet_r" + std::to_string(v) + " = vec4(";
        for (uint32_t k = 0; k < 4; ++k) {
            const uint32_t h = layout.hostLane(4 * v + k);
            out += (k ? ", " : "") +
                   (h < layout.floats ? "facet_rec[" + std::to_string(h) + "]" : "0.0");
        }
        out += ");\n";
    }
    return out;
}

// The parameter lanes of the sweep stream, draw 4 + j for lane j (facet/sweep.h).
std::string sweepParams(const Function& fn) {
    const RecordLayout layout = RecordLayout::of(fn);
    auto f = [](float v) { return floatLiteral(v, Precision::F32, ""); };
    std::string out;
    uint32_t draw = 4;
    for (size_t i = 0; i < fn.params.size(); ++i) {
        const IrParam& p = fn.params[i];
        for (uint32_t lane = 0; lane < p.lanes(); ++lane, ++draw) {
            const SweepLane s = sweepLane(p, static_cast<int>(lane));
            const std::string k = std::to_string(draw) + "u";
            out += "    facet_rec[" + std::to_string(layout.offset[i] + lane) + "] = ";
            switch (s.kind) {
                case SweepLane::Kind::Bool:
                    out += "facet_sweep_bool(key, " + k + ");\n";
                    break;
                case SweepLane::Kind::LogUniform:
                    out += "facet_sweep_log(key, " + k + ", " + f(s.a) + ", " + f(s.b) + ", " +
                           f(s.hi) + ");\n";
                    break;
                case SweepLane::Kind::Uniform:
                    out += "facet_sweep_uniform(key, " + k + ", " + f(s.a) + ", " + f(s.b) + ", " +
                           f(s.hi) + ");\n";
                    break;
            }
        }
    }
    return out;
}

}  // namespace

std::string emitGlslSweep(const Function& fn, bool records) {
    const uint32_t floats = RecordLayout::deviceFloats(RecordLayout::of(fn).floats);
    std::string text = fillTemplate(templateText("glsl/sweep.glsl"),
                                    {{"NAME", fn.name},
                                     {"MODE", records ? "#define FACET_SWEEP_RECORDS 1\n" : ""},
                                     {"PRELUDE", templateText("glsl/prelude.glsl")},
                                     {"STREAM", sweepGlslStream()},
                                     {"FUNCTION", glslFunction(fn)},
                                     {"RECORD_FLOATS", std::to_string(floats)},
                                     {"SWEEP_PARAMS", sweepParams(fn)},
                                     {"LOAD_RECORD", loadSweepRecord(fn)},
                                     {"LOAD_GEOMETRY", loadGeometry(RecordLayout::of(fn))},
                                     {"LOAD_PARAMS", loadParams(fn, false)},
                                     {"CALL", callOf(fn)}});
    return withBanner(text, fn.name);
}

std::string emitGlslFragment(const Function& fn) {
    std::string text =
        fillTemplate(templateText("glsl/fragment.glsl"),
                     {{"NAME", fn.name},
                      {"PARAM_SLOTS", std::to_string(fn.params.empty() ? 1 : fn.params.size())},
                      {"PRELUDE", templateText("glsl/prelude.glsl")},
                      {"FUNCTION", glslFunction(fn)},
                      {"LOAD_PARAMS", loadParams(fn, true)},
                      {"CALL", callOf(fn)}});
    return withBanner(text, fn.name);
}

}  // namespace facet
