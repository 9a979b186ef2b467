// `facet export --format materialx`: a MaterialX 1.38 document. Per model a nodedef
// ND_facet_<model> (node facet_<model>, one input per parameter: color3 / float / boolean, value
// = the default, uimin / uimax = the declared range, doc = the parameter's doc; one color3
// output, f_r in sr^-1), an implementation IM_facet_<model>_genglsl for target genglsl naming
// facet's GLSL function (facet_<model> in glsl/<unit>.glsl, the file `facet emit --target glsl`
// writes), and per material a node instance of its model's node with the values it sets.
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

#include "facet/export.h"

namespace facet {

namespace {

// The shortest decimal that reads back as the same double.
std::string number(double v) {
    char buf[40];
    for (int prec = 6; prec <= 17; ++prec) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

// A value of type `t` as MaterialX writes it: "r, g, b", a float, "true" / "false".
std::string mxValue(Type t, const double* v) {
    if (t == Type::Rgb) return number(v[0]) + ", " + number(v[1]) + ", " + number(v[2]);
    if (t == Type::Bool) return v[0] != 0 ? "true" : "false";
    return number(v[0]);
}

const char* mxType(Type t) {
    return t == Type::Rgb ? "color3" : t == Type::Bool ? "boolean" : "float";
}

// An attribute value: XML-escaped, the doc comment's lines joined by spaces.
std::string attr(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\n':
                out += ' ';
                break;
            default:
                out += c;
        }
    }
    return out;
}

}  // namespace

std::string exportMaterialX(const Program& p, bool stdlib) {
    std::ostringstream x;
    x << "<?xml version=\"1.0\"?>\n"
      << "<!-- facet " FACET_VERSION
         " export: each model is a node whose output is f_r "
         "(sr^-1, per RGB channel); its genglsl implementation is the function facet "
         "emits (the geometry N, L, V, T first, then the inputs in order). -->\n"
      << "<materialx version=\"1.38\">\n";
    // The models to define: the units' own, and the library models their materials use (a
    // user's material of `standard` needs ND_facet_standard in the same document).
    const std::vector<Unit> units = unitsOf(p, stdlib);
    std::vector<std::pair<const ModelDecl*, std::string>> defs;  // model, its unit
    std::set<std::string> defined;
    for (const Unit& u : units)
        for (const ModelDecl* m : u.models)
            if (defined.insert(m->name).second) defs.push_back({m, u.name});
    for (const Unit& u : units)
        for (const MaterialDecl* mat : u.materials)
            if (mat->resolved && defined.insert(mat->resolved->name).second)
                defs.push_back({mat->resolved, "facet_stdlib"});
    for (const auto& [m, unit] : defs) {
        {
            const std::string node = "facet_" + m->name;
            x << "  <nodedef name=\"ND_" << node << "\" node=\"" << node << "\"";
            if (!m->doc.empty()) x << " doc=\"" << attr(m->doc) << "\"";
            x << ">\n";
            for (const ModelParam& mp : m->params) {
                x << "    <input name=\"" << mp.name << "\" type=\"" << mxType(mp.type)
                  << "\" value=\"" << mxValue(mp.type, mp.value) << "\"";
                if (mp.has_range && mp.type != Type::Bool) {
                    const double lo[3] = {mp.lo, mp.lo, mp.lo}, hi[3] = {mp.hi, mp.hi, mp.hi};
                    x << " uimin=\"" << mxValue(mp.type, lo) << "\" uimax=\""
                      << mxValue(mp.type, hi) << "\"";
                }
                if (!mp.doc.empty()) x << " doc=\"" << attr(mp.doc) << "\"";
                x << " />\n";
            }
            x << "    <output name=\"out\" type=\"color3\" />\n  </nodedef>\n";
            x << "  <implementation name=\"IM_" << node << "_genglsl\" nodedef=\"ND_" << node
              << "\" target=\"genglsl\" file=\"glsl/" << unit << ".glsl\" function=\"" << node
              << "\" />\n";
        }
    }
    for (const Unit& u : units) {
        for (const MaterialDecl* mat : u.materials) {
            const ModelDecl* m = mat->resolved;
            if (!m) continue;
            x << "  <facet_" << m->name << " name=\"" << mat->name << "\" type=\"color3\"";
            if (!mat->doc.empty()) x << " doc=\"" << attr(mat->doc) << "\"";
            x << ">\n";
            for (const MaterialArg& a : mat->args) {
                if (a.param < 0) continue;
                const ModelParam& mp = m->params[a.param];
                x << "    <input name=\"" << mp.name << "\" type=\"" << mxType(mp.type)
                  << "\" value=\"" << mxValue(mp.type, a.evaluated) << "\" />\n";
            }
            x << "  </facet_" << m->name << ">\n";
        }
    }
    x << "</materialx>\n";
    return x.str();
}

}  // namespace facet
