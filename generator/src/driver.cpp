#include "facet/driver.h"

#include <sstream>

#include "facet/emit.h"
#include "facet/format.h"
#include "facet/lower.h"
#include "facet/passes.h"

namespace facet {

std::vector<Unit> unitsOf(const Program& p, bool stdlib) {
    std::vector<Unit> units;
    if (stdlib) units.push_back({"facet_stdlib", {}, {}, {}});
    for (const auto& m : p.modules) {
        if (m->is_stdlib != stdlib) continue;
        Unit* u = nullptr;
        if (stdlib) {
            u = &units[0];
        } else {
            std::string stem = m->file->path;
            size_t s = stem.rfind('/');
            if (s != std::string::npos) stem = stem.substr(s + 1);
            size_t dot = stem.rfind('.');
            if (dot != std::string::npos && dot > 0) stem = stem.substr(0, dot);
            units.push_back({stem, {}, {}, {}});
            u = &units.back();
        }
        for (const auto& t : m->terms) u->terms.push_back(t.get());
        for (const auto& d : m->models) u->models.push_back(d.get());
        for (const auto& d : m->materials) u->materials.push_back(d.get());
    }
    // Two files with one stem would overwrite each other: number the later ones.
    for (size_t i = 0; i < units.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (units[j].name == units[i].name) units[i].name += "_" + std::to_string(i + 1);
    return units;
}

std::vector<Function> functionsOf(const Unit& u, Precision prec) {
    std::vector<Function> fns;
    for (const TermDecl* t : u.terms) {
        fns.push_back(optimize(lowerTerm(*t, prec, false)));
        if (t->vis) fns.push_back(optimize(lowerTerm(*t, prec, true)));
    }
    for (const ModelDecl* m : u.models) fns.push_back(optimize(lowerModel(*m, prec)));
    for (const MaterialDecl* m : u.materials) fns.push_back(optimize(lowerMaterial(*m, prec)));
    return fns;
}

static std::string firstLine(const std::string& s) {
    return s.substr(0, s.find('\n'));
}

std::string listProgram(const Program& p, ListScope scope) {
    std::ostringstream out;
    auto keep = [&](const SourceFile* f) { return inListScope(p, f, scope); };
    out << "Terms:\n";
    for (const TermDecl* t : p.term_order) {
        if (!keep(t->loc.file)) continue;
        out << "  " << termKindName(t->kind) << "  " << t->name << "(";
        for (size_t i = 0; i < t->params.size(); ++i) {
            const TermParam& tp = t->params[i];
            out << (i ? ", " : "") << tp.name << ": " << typeName(tp.type);
            if (tp.has_range)
                out << " in [" << sigDigits(tp.lo, 6) << ", " << sigDigits(tp.hi, 6) << "]";
        }
        out << ") -> " << typeName(t->type) << (t->vis ? "  [vis]" : "") << "\n";
        if (!t->doc.empty()) out << "        " << firstLine(t->doc) << "\n";
    }
    out << "Models:\n";
    for (const ModelDecl* m : p.model_order) {
        if (!keep(m->loc.file)) continue;
        out << "  " << m->name << "\n";
        if (!m->doc.empty()) out << "        " << firstLine(m->doc) << "\n";
        for (const ModelParam& mp : m->params) {
            // An annotation stands before its param, as in a model's source: a line copied from
            // here is a declaration the language reads.
            out << "        ";
            if (mp.role != Role::None)
                out << "@role(" << roleText(mp.role, mp.reflectance_at) << ") ";
            out << "param " << mp.name << ": " << typeName(mp.type);
            if (mp.has_range)
                out << " in [" << sigDigits(mp.lo, 6) << ", " << sigDigits(mp.hi, 6) << "]";
            out << " = ";
            if (mp.type == Type::Rgb)
                out << "(" << sigDigits(mp.value[0], 6) << ", " << sigDigits(mp.value[1], 6) << ", "
                    << sigDigits(mp.value[2], 6) << ")";
            else if (mp.type == Type::Bool)
                out << (mp.value[0] != 0 ? "true" : "false");
            else
                out << sigDigits(mp.value[0], 6);
            out << "\n";
            if (!mp.doc.empty()) out << "            " << firstLine(mp.doc) << "\n";
        }
        for (const Traits::Gltf& g : m->traits.gltf)
            out << "        glTF " << g.field << " = " << g.text
                << (g.note.empty() ? "" : "  (" + g.note + ")") << "\n";
    }
    bool any = false;
    for (const MaterialDecl* m : p.material_order) {
        if (!keep(m->loc.file)) continue;
        if (!any) out << "Materials:\n";
        any = true;
        out << "  " << m->name << " = " << m->model << "(";
        for (size_t i = 0; i < m->args.size(); ++i) out << (i ? ", " : "") << m->args[i].name;
        out << ")\n";
        if (!m->doc.empty()) out << "        " << firstLine(m->doc) << "\n";
    }
    any = false;
    for (const SceneDecl* s : p.scene_order) {
        if (!keep(s->loc.file)) continue;
        if (!any) out << "Scenes:\n";
        any = true;
        out << "  " << s->name << ": " << s->materials.size() << " materials";
        if (s->has_tolerance) out << ", tolerance " << sigDigits(s->tolerance, 6);
        out << "\n";
    }
    return out.str();
}

}  // namespace facet
