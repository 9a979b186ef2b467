// The C++17 emitter: scalar functions that read like the GLSL, a batched structure-of-arrays
// form (`__restrict` pointers, a branch-free loop body GCC vectorizes), and the double
// reference — all from the same IR, so the operations and their order are the GLSL's.
#include <string>

#include "emit_common.h"
#include "facet/emit.h"
#include "facet/layout.h"

namespace facet {

const Spelling& cppSpelling() {
    static const Spelling s = [] {
        Spelling x;
        auto set = [&](Op op, const char* f) { x.call[static_cast<int>(op)] = f; };
        set(Op::Sqrt, "std::sqrt"), set(Op::Exp, "std::exp"), set(Op::Exp2, "std::exp2");
        set(Op::Log, "std::log"), set(Op::Log2, "std::log2"), set(Op::Abs, "std::fabs");
        // The shared semantics (facet_prelude.h): the same rules as the GLSL prelude's.
        set(Op::Pow, "facet::lib::pow"), set(Op::Erf, "facet::lib::erf");
        set(Op::Min, "facet::lib::min"), set(Op::Max, "facet::lib::max");
        x.f32_suffix = "f";  // 1.0 is a double in C++
        x.declare = [](bool is_bool, const std::string& type) {
            return "const " + (is_bool ? std::string("bool") : type) + " ";
        };
        return x;
    }();
    return s;
}

const std::vector<std::string>& cppReservedWords() {
    // C++17 keywords and the namespaces and helpers the generated code uses.
    static const std::vector<std::string> words = {
        "alignas",  "alignof",       "and",          "and_eq",    "auto",      "bitand",
        "bitor",    "catch",         "char",         "compl",     "constexpr", "const_cast",
        "decltype", "delete",        "dynamic_cast", "explicit",  "export",    "friend",
        "mutable",  "new",           "noexcept",     "not_eq",    "nullptr",   "operator",
        "or",       "or_eq",         "private",      "protected", "register",  "reinterpret_cast",
        "signed",   "static_assert", "static_cast",  "throw",     "try",       "typeid",
        "typename", "virtual",       "wchar_t",      "xor",       "xor_eq",    "char16_t",
        "char32_t", "thread_local",  "std",          "glm",       "facet",     "erf",
    };
    return words;
}

namespace {

const char* kLane[] = {"x", "y", "z"};
const char* kVec[] = {"N", "L", "V", "T"};
const char* kChan[] = {"r", "g", "b"};

struct CppTypes {
    std::string f, vec, geom;
};
CppTypes typesOf(Precision p) {
    if (p == Precision::F32) return {"float", "glm::vec3", "facet::Geometry"};
    return {"double", "glm::dvec3", "facet::GeometryD"};
}

std::vector<std::string> paramNames(const Function& fn) {
    Namer namer({"g", "i", "count"});
    std::vector<std::string> names;
    for (const IrParam& p : fn.params) names.push_back(namer.unique(p.name));
    return names;
}

std::string scalarFunction(const Function& fn) {
    CppTypes ty = typesOf(fn.precision);
    std::vector<std::string> pnames = paramNames(fn);
    Syntax syn;
    syn.spelling = &cppSpelling();
    syn.precision = fn.precision;
    syn.float_type = ty.f;
    syn.input = [](uint32_t idx) {
        return std::string("g.") + kVec[idx / 3] + "." + kLane[idx % 3];
    };
    syn.param = [&](uint32_t p, uint32_t lane) {
        return fn.params[p].type == Type::Rgb ? pnames[p] + "." + kLane[lane] : pnames[p];
    };
    std::vector<std::string> taken = pnames;
    taken.push_back("g");
    BodyPrinter body(fn, syn, taken);
    bool rgb = fn.outputs.size() == 3;
    std::string out = docComment(fn.doc, "");
    // Unread parameters keep their name in a comment: -Wunused-parameter stays quiet.
    std::vector<bool> read(fn.params.size(), false);
    bool reads_geometry = false;
    for (const Node& n : fn.nodes) {
        if (n.op == Op::Param) read[n.index / 3] = true;
        if (n.op == Op::Input) reads_geometry = true;
    }
    auto spell = [](const std::string& name, bool used) {
        return used ? name : "/*" + name + "*/";
    };
    out += "inline " + (rgb ? ty.vec : ty.f) + " " + cppFunctionName(fn) + "(const " + ty.geom +
           "& " + spell("g", reads_geometry);
    for (size_t i = 0; i < fn.params.size(); ++i) {
        Type t = fn.params[i].type;
        out += ", " + (t == Type::Rgb ? ty.vec : (t == Type::Bool ? std::string("bool") : ty.f)) +
               " " + spell(pnames[i], read[i]);
    }
    out += ") {\n";
    if (fn.guard != kNone) {
        out += body.statements({fn.guard});
        out += "    // The horizon rule: no light from below, none seen from below.\n";
        out += "    if (!" + body.ref(fn.guard) + ") return " + ty.vec + "(" +
               floatLiteral(0, fn.precision, "f") + ");\n";
    }
    out += body.statements(fn.outputs);
    if (rgb)
        out += "    return " + ty.vec + "(" + body.ref(fn.outputs[0]) + ", " +
               body.ref(fn.outputs[1]) + ", " + body.ref(fn.outputs[2]) + ");\n";
    else
        out += "    return " + body.ref(fn.outputs[0]) + ";\n";
    return out + "}\n";
}

/// For a model with parameters: a struct of them with their declared defaults (each member
/// documented with the parameter's doc comment, range and role) and an overload taking it, so
/// `model_x(g)` evaluates the model at its defaults and `model_x(g, p)` at a filled-in table.
std::string paramStruct(const Function& fn) {
    if (fn.kind != Function::Kind::Model || fn.params.empty()) return "";
    const CppTypes ty = typesOf(fn.precision);
    const std::vector<std::string> pnames = paramNames(fn);
    const std::string name = cppFunctionName(fn), type = name + "_params";
    const char* suffix = fn.precision == Precision::F32 ? "f" : "";
    std::string out = "/// The parameters of " + name + ", at their declared defaults.\n";
    out += "struct " + type + " {\n";
    for (size_t i = 0; i < fn.params.size(); ++i) {
        const IrParam& p = fn.params[i];
        const double* d = p.default_value;
        out += paramDocComment(p, "    ");
        if (p.type == Type::Rgb)
            out += "    " + ty.vec + " " + pnames[i] + " = " + ty.vec + "(" +
                   floatLiteral(d[0], fn.precision, suffix) + ", " +
                   floatLiteral(d[1], fn.precision, suffix) + ", " +
                   floatLiteral(d[2], fn.precision, suffix) + ");\n";
        else if (p.type == Type::Bool)
            out += "    bool " + pnames[i] + " = " + (d[0] != 0 ? "true" : "false") + ";\n";
        else
            out += "    " + ty.f + " " + pnames[i] + " = " +
                   floatLiteral(d[0], fn.precision, suffix) + ";\n";
    }
    out += "};\n\n";
    out +=
        "/// " + name + " with its parameters from a table (by default, the declared defaults).\n";
    out += "inline " + std::string(fn.outputs.size() == 3 ? ty.vec : ty.f) + " " + name +
           "(const " + ty.geom + "& g, const " + type + "& p = {}) {\n    return " + name + "(g";
    for (const std::string& n : pnames) out += ", p." + n;
    return out + ");\n}\n";
}

/// The column names of the batched form, one per record float (facet/layout.h): the geometry
/// floats, then parameter lanes.
std::vector<std::string> batchColumns(const Function& fn, const std::vector<std::string>& pnames) {
    std::vector<std::string> cols;
    for (int v = 0; v < 4; ++v)
        for (int c = 0; c < 3; ++c) cols.push_back(std::string(kVec[v]) + "_" + kLane[c]);
    for (size_t i = 0; i < fn.params.size(); ++i) {
        if (fn.params[i].type == Type::Rgb)
            for (int c = 0; c < 3; ++c) cols.push_back(pnames[i] + "_" + kChan[c]);
        else
            cols.push_back(pnames[i]);
    }
    return cols;
}

std::string batchFunction(const Function& fn) {
    CppTypes ty = typesOf(fn.precision);
    std::vector<std::string> pnames = paramNames(fn);
    std::vector<std::string> cols = batchColumns(fn, pnames);
    const RecordLayout layout = RecordLayout::of(fn);
    const std::vector<uint32_t>& param_col = layout.offset;
    std::vector<bool> used_in = fn.input_used();
    std::vector<bool> used_col(cols.size(), false);
    for (uint32_t k = 0; k < kGeomFloats; ++k) used_col[k] = used_in[k];
    for (const Node& n : fn.nodes)
        if (n.op == Op::Param) used_col[param_col[n.index / 3] + n.index % 3] = true;

    Syntax syn;
    syn.spelling = &cppSpelling();
    syn.precision = fn.precision;
    syn.float_type = ty.f;
    syn.indent = "        ";
    syn.input = [&](uint32_t idx) { return cols[idx] + "[i]"; };
    syn.param = [&](uint32_t p, uint32_t lane) {
        std::string col = cols[param_col[p] + lane] + "[i]";
        return fn.params[p].type == Type::Bool
                   ? "(" + col + " != " + floatLiteral(0, fn.precision, "f") + ")"
                   : col;
    };
    std::vector<std::string> taken = cols;
    for (const char* s :
         {"i", "count", "out_r", "out_g", "out_b", "lit", "res_r", "res_g", "res_b"})
        taken.push_back(s);
    BodyPrinter body(fn, syn, taken);

    std::string out = "/// Batched " + cppFunctionName(fn) +
                      ": structure of arrays, one element per sample (bool parameters as 0/1).\n";
    out += "inline void " + cppFunctionName(fn) + "_batch(std::size_t count";
    for (size_t k = 0; k < cols.size(); ++k)
        out += ",\n    const " + ty.f + "* __restrict " +
               (used_col[k] ? cols[k] : "/*" + cols[k] + "*/");
    out += ",\n    " + ty.f + "* __restrict out_r, " + ty.f + "* __restrict out_g, " + ty.f +
           "* __restrict out_b) {\n";
    out += "    for (std::size_t i = 0; i < count; ++i) {\n";
    std::vector<uint32_t> roots = fn.outputs;
    if (fn.guard != kNone) roots.push_back(fn.guard);
    out += body.statements(roots);
    if (fn.guard != kNone) {
        // Each value computed unconditionally, then masked (facet::lib::keep): with `lit ? v :
        // 0` GCC sinks v's loads and divisions under a branch and vectorizes the loop only with
        // masked loads (AVX, AVX-512), not on SSE.
        out += "        const bool lit = " + body.ref(fn.guard) + ";\n";
        for (int c = 0; c < 3; ++c)
            out += "        const " + ty.f + " res_" + kChan[c] + " = " + body.ref(fn.outputs[c]) +
                   ";\n";
        for (int c = 0; c < 3; ++c)
            out += std::string("        out_") + kChan[c] + "[i] = facet::lib::keep(lit, res_" +
                   kChan[c] + ");\n";
    } else {
        // A float term fills all three channels.
        for (int c = 0; c < 3; ++c)
            out += std::string("        out_") + kChan[c] +
                   "[i] = " + body.ref(fn.outputs[fn.outputs.size() == 3 ? c : 0]) + ";\n";
    }
    out += "    }\n}\n";
    return out;
}

}  // namespace

std::string cppFunctionName(const Function& fn) {
    switch (fn.kind) {
        case Function::Kind::Model:
            return "model_" + Namer::sanitize(fn.name);
        case Function::Kind::Material:
            return "material_" + Namer::sanitize(fn.name);
        default:
            return "term_" + Namer::sanitize(fn.name);
    }
}

std::string emitCppHeader(const std::string& unit, const std::vector<Function>& fns) {
    bool f32 = fns.empty() || fns[0].precision == Precision::F32;
    std::string out = generatedBanner("//", unit);
    out += f32 ? "// Float variant. Compile with -ffp-contract=off: the GLSL is emitted with "
                 "`precise`, and\n"
                 "// only unfused arithmetic on both sides rounds the same.\n"
               : "// Double-precision reference: the same formulas, evaluated in double.\n";
    out += "#pragma once\n\n";
    out += templateText("cpp/facet_prelude.h") + "\n";
    out += std::string("namespace facet::") + (f32 ? "f32" : "f64") + " {\n\n";
    for (const Function& fn : fns) {
        out += scalarFunction(fn) + "\n";
        if (std::string st = paramStruct(fn); !st.empty()) out += st + "\n";
        out += batchFunction(fn) + "\n";
    }
    out += std::string("}  // namespace facet::") + (f32 ? "f32" : "f64") + "\n";
    return out;
}

}  // namespace facet

namespace facet {

const char* abiKind(const Function& fn) {
    switch (fn.kind) {
        case Function::Kind::Model:
            return "model";
        case Function::Kind::Material:
            return "material";
        case Function::Kind::Term:
        case Function::Kind::TermVis:
            return "term";
    }
    return "term";
}

std::string abiSymbol(const std::string& unit) {
    std::string s = "facet_abi_";
    for (char c : unit) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return s;
}

std::string emitCppAbi(const std::string& unit, const std::vector<Function>& f32) {
    std::string out = generatedBanner("//", unit);
    out +=
        "// The unit's ABI table for the CPU runner. Compile with the flags of facet_abi.h's "
        "users:\n";
    out += "// -O3 -ffp-contract=off -fno-math-errno (and -march for the vector ISA).\n";
    out += templateText("cpp/facet_abi.h") + "\n";
    out += templateText("cpp/facet_abi_kernels.h") + "\n";
    out += "#include \"" + unit + ".h\"\n#include \"" + unit + "_double.h\"\n\nnamespace {\n\n";
    std::string table;
    for (size_t k = 0; k < f32.size(); ++k) {
        const Function& fn = f32[k];
        const uint32_t cols = RecordLayout::of(fn).floats;
        const std::string name = cppFunctionName(fn);
        const std::string stride = std::to_string(cols) + "u";
        for (int prec = 0; prec < 2; ++prec) {
            const std::string t = prec == 0 ? "float" : "double";
            const std::string suffix = prec == 0 ? "_f32" : "_f64";
            const std::string ns = prec == 0 ? "f32" : "f64";
            // The kernel: __restrict columns, out of line, the header's batch inlined into it.
            out += "FACET_KERNEL void " + name + suffix + "_cols(std::size_t count";
            for (uint32_t c = 0; c < cols; ++c)
                out += ", const " + t + "* __restrict c" + std::to_string(c);
            out += ",\n    " + t + "* __restrict r, " + t + "* __restrict g, " + t +
                   "* __restrict b) {\n";
            out += "    facet::" + ns + "::" + name + "_batch(count";
            for (uint32_t c = 0; c < cols; ++c) out += ", c" + std::to_string(c);
            out += ", r, g, b);\n}\n\n";
            out += "void " + name + suffix + "(std::size_t count, const " + t + "* const* in, " +
                   t + "* const* out) {\n";
            out += "    " + name + suffix + "_cols(count";
            for (uint32_t c = 0; c < cols; ++c) out += ", in[" + std::to_string(c) + "]";
            out += ", out[0], out[1], out[2]);\n}\n\n";
            out += "void " + name + suffix + "_records(std::size_t count, const float* records, " +
                   t + "* out) {\n";
            out += "    facet::abi::records" + std::string(prec == 0 ? "F32" : "F64") + "<" +
                   stride + ">(count, records, out, " + name + suffix + ");\n}\n\n";
        }
        table += "    {\"" + fn.name + "\", \"" + abiKind(fn) + "\", " + stride + ", " + name +
                 "_f32, " + name + "_f64, " + name + "_f32_records, " + name + "_f64_records},\n";
    }
    out += "const FacetAbiEntry kEntries[] = {\n" + table +
           "    {nullptr, nullptr, 0u, nullptr, nullptr, nullptr, nullptr},\n};\n\n";
    out += "}  // namespace\n\n";
    out += "extern \"C\" const FacetAbiEntry* " + abiSymbol(unit) + "(std::size_t* count) {\n";
    out += "    *count = sizeof kEntries / sizeof kEntries[0] - 1;\n    return kEntries;\n}\n";
    return out;
}

}  // namespace facet
