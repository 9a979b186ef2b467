// What `facet list` prints besides its text: the library as JSON (a manifest for tools and
// build systems) and the term reference in Markdown (docs/terms.md, kept current by a test).
#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/driver.h"
#include "facet/program.h"

namespace facet {

namespace {

using nlohmann::ordered_json;

const char* claimName(ClaimTrait c) {
    switch (c) {
        case ClaimTrait::None:
            return "";
        case ClaimTrait::Normalized:
            return "normalized";
        case ClaimTrait::Conserves:
            return "conserves";
        case ClaimTrait::Bound:
            return "bound";
        case ClaimTrait::Approximation:
            return "approximation";
        case ClaimTrait::Unclaimed:
            return "none";
    }
    return "";
}

const char* lobeName(LobeTrait l) {
    switch (l) {
        case LobeTrait::Unset:
            return "";
        case LobeTrait::Normal:
            return "normal";
        case LobeTrait::Mirror:
            return "mirror";
        case LobeTrait::HalfVector:
            return "half_vector";
        case LobeTrait::TangentCone:
            return "tangent_cone";
    }
    return "";
}

// A value of type `t` from up to three doubles: a number, a boolean or an [r, g, b] array.
ordered_json valueOf(Type t, const double* v) {
    if (t == Type::Rgb) return ordered_json::array({v[0], v[1], v[2]});
    if (t == Type::Bool) return v[0] != 0;
    return v[0];
}

ordered_json where(const Loc& loc) {
    ordered_json j;
    j["file"] = loc.file ? loc.file->path : std::string();
    j["line"] = loc.line;
    return j;
}

ordered_json traitsOf(const Traits& t) {
    ordered_json j = ordered_json::object();
    if (!t.pairs.empty()) j["pairs"] = t.pairs;
    if (!t.approximates.empty()) j["approximates"] = t.approximates;
    if (!t.unguarded_of.empty()) j["unguarded_of"] = t.unguarded_of;
    if (t.claim != ClaimTrait::None) j["claims"] = claimName(t.claim);
    if (!t.claim_why.empty()) j["claim_why"] = t.claim_why;
    if (t.lobe != LobeTrait::Unset) j["lobe"] = lobeName(t.lobe);
    if (t.lobe_width != 0) j["lobe_width"] = t.lobe_width;
    if (!t.kinks.empty()) j["kinks"] = t.kinks;
    if (t.albedo) j["albedo"] = t.albedo_why.empty() ? "stated" : t.albedo_why;
    for (const Traits::Furnace& f : t.furnace) {
        ordered_json set = ordered_json::object();
        for (const auto& [k, v] : f.set) set[k] = v;
        ordered_json fj;
        fj["label"] = f.label;
        fj["set"] = set;
        fj["why"] = f.why;
        j["furnace"].push_back(fj);
    }
    for (const Traits::Gltf& g : t.gltf) {
        ordered_json gj;
        gj["field"] = g.field;
        gj["value"] = g.text;
        gj["loss"] = g.note;
        j["gltf"].push_back(gj);
    }
    return j;
}

}  // namespace

bool inListScope(const Program& p, const SourceFile* file, ListScope scope) {
    return scope == ListScope::All || (scope == ListScope::Library) == p.isStdlib(file);
}

std::string listProgramJson(const Program& p, ListScope scope) {
    ordered_json j;
    j["facet"] = FACET_VERSION;
    j["terms"] = ordered_json::array();
    for (const TermDecl* t : p.term_order) {
        if (!inListScope(p, t->loc.file, scope)) continue;
        ordered_json params = ordered_json::array();
        for (const TermParam& tp : t->params) {
            ordered_json q = {{"name", tp.name}, {"type", typeName(tp.type)}};
            if (tp.has_range) q["range"] = {tp.lo, tp.hi};
            if (tp.role != Role::None) q["role"] = roleName(tp.role);
            if (tp.role == Role::Reflectance && tp.reflectance_at != 1)
                q["reflectance_at"] = tp.reflectance_at;
            params.push_back(q);
        }
        ordered_json tj;
        tj["name"] = t->name;
        tj["kind"] = termKindName(t->kind);
        tj["returns"] = typeName(t->type);
        tj["vis"] = t->vis != nullptr;
        tj["params"] = params;
        tj["traits"] = traitsOf(t->traits);
        tj["doc"] = t->doc;
        tj["source"] = where(t->loc);
        j["terms"].push_back(tj);
    }
    j["models"] = ordered_json::array();
    for (const ModelDecl* m : p.model_order) {
        if (!inListScope(p, m->loc.file, scope)) continue;
        ordered_json params = ordered_json::array();
        for (const ModelParam& mp : m->params) {
            ordered_json q = {{"name", mp.name}, {"type", typeName(mp.type)}};
            q["range"] = mp.has_range ? ordered_json({mp.lo, mp.hi}) : ordered_json();
            q["default"] = valueOf(mp.type, mp.value);
            q["role"] = mp.role != Role::None ? roleName(mp.role) : "";
            if (mp.role == Role::Reflectance && mp.reflectance_at != 1)
                q["reflectance_at"] = mp.reflectance_at;
            q["doc"] = mp.doc;
            params.push_back(q);
        }
        ordered_json mj;
        mj["name"] = m->name;
        mj["params"] = params;
        mj["traits"] = traitsOf(m->traits);
        mj["doc"] = m->doc;
        mj["source"] = where(m->loc);
        j["models"].push_back(mj);
    }
    j["materials"] = ordered_json::array();
    for (const MaterialDecl* m : p.material_order) {
        if (!inListScope(p, m->loc.file, scope)) continue;
        ordered_json args = ordered_json::object();
        for (const MaterialArg& a : m->args) {
            const Type t =
                m->resolved && a.param >= 0 ? m->resolved->params[a.param].type : Type::Float;
            args[a.name] = valueOf(t, a.evaluated);
        }
        ordered_json mj;
        mj["name"] = m->name;
        mj["model"] = m->model;
        mj["args"] = args;
        mj["doc"] = m->doc;
        mj["source"] = where(m->loc);
        j["materials"].push_back(mj);
    }
    j["scenes"] = ordered_json::array();
    for (const SceneDecl* s : p.scene_order) {
        if (!inListScope(p, s->loc.file, scope)) continue;
        ordered_json mats = ordered_json::array();
        for (const auto& [name, loc] : s->materials) mats.push_back(name);
        ordered_json sj = {{"name", s->name}, {"materials", mats}};
        sj["tolerance"] = s->has_tolerance ? ordered_json(s->tolerance) : ordered_json();
        sj["doc"] = s->doc;
        sj["source"] = where(s->loc);
        j["scenes"].push_back(sj);
    }
    return j.dump(2) + "\n";
}

std::string termReferenceMarkdown(const Program& p) {
    std::ostringstream out;
    out << "# The standard library's terms\n\n"
        << "Generated from the doc comments of `templates/terms/*.facet` by\n"
        << "`facet list --markdown`; the test `Docs.TermReferenceIsCurrent` fails when this file\n"
        << "and the library differ (`scripts/update-docs.sh` rewrites it). Each entry: the\n"
        << "signature, the declared traits, and the term's own documentation: its formula, "
           "domain,\n"
        << "guards and citation.\n";
    std::string file;
    for (const TermDecl* t : p.term_order) {
        if (!p.isStdlib(t->loc.file)) continue;
        if (t->loc.file && t->loc.file->path != file) {
            file = t->loc.file->path;
            out << "\n## " << file << "\n";
        }
        out << "\n### `" << t->name << "` (" << termKindName(t->kind) << ")\n\n";
        out << "`" << termKindName(t->kind) << " " << t->name << "(";
        for (size_t i = 0; i < t->params.size(); ++i) {
            const TermParam& tp = t->params[i];
            out << (i ? ", " : "") << tp.name << ": " << typeName(tp.type);
            if (tp.has_range) out << " in [" << tp.lo << ", " << tp.hi << "]";
            if (tp.role != Role::None)
                out << " @role(" << roleText(tp.role, tp.reflectance_at) << ")";
        }
        out << ") -> " << typeName(t->type) << "`" << (t->vis ? " (a visibility form)" : "")
            << "\n";
        const ordered_json tr = traitsOf(t->traits);
        if (!tr.empty()) {
            out << "\nTraits:";
            for (auto it = tr.begin(); it != tr.end(); ++it)
                out << " " << it.key() << " = "
                    << (it->is_string() ? it->get<std::string>() : it->dump()) << ";";
            out << "\n";
        }
        if (!t->doc.empty()) out << "\n" << t->doc << "\n";
    }
    return out.str();
}

}  // namespace facet
