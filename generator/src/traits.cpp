// Traits of terms and models (docs/LANGUAGE.md, "Traits"): the annotations `@role`, `@pairs`,
// `@approximates`, `@unguarded`, `@claims`, `@lobe` and `@furnace`, checked against the
// declarations they name.
#include <set>

#include "facet/export.h"
#include "facet/format.h"
#include "facet/program.h"

namespace facet {

const char* roleName(Role r) {
    switch (r) {
        case Role::None:
            return "none";
        case Role::Width:
            return "width";
        case Role::Roughness:
            return "roughness";
        case Role::Exponent:
            return "exponent";
        case Role::Angle:
            return "angle";
        case Role::Reflectance:
            return "reflectance";
        case Role::Ior:
            return "ior";
        case Role::Extinction:
            return "extinction";
        case Role::Albedo:
            return "albedo";
    }
    return "?";
}

std::string roleText(Role r, double reflectance_at) {
    std::string s = roleName(r);
    if (r == Role::Reflectance && reflectance_at != 1)
        s += ", at = " + sigDigits(reflectance_at, 9);
    return s;
}

namespace {

const char* kTermTraits =
    "@pairs, @approximates, @unguarded, @unrewritten, @claims, @lobe, @kinks, @albedo";
const char* kModelTraits = "@claims, @lobe, @furnace, @gltf";
const char* kRoles = "width, roughness, exponent, angle, reflectance, ior, extinction, albedo";

std::string aKind(TermKind k) {
    return std::string(k == TermKind::F ? "an " : "a ") + termKindName(k);
}

class TraitChecker {
  public:
    explicit TraitChecker(Program& p) : p_(p) {}

    void run() {
        // Roles first: @pairs and @approximates look at the parameters' roles.
        for (const TermDecl* t : p_.term_order)
            for (TermParam& tp : const_cast<TermDecl*>(t)->params)
                tp.role = role(tp.annotations, tp.type, "term parameter", &tp.reflectance_at);
        for (const ModelDecl* m : p_.model_order)
            for (ModelParam& mp : const_cast<ModelDecl*>(m)->params)
                mp.role = role(mp.annotations, mp.type, "model parameter", &mp.reflectance_at);
        for (const TermDecl* t : p_.term_order) term(const_cast<TermDecl&>(*t));
        for (const ModelDecl* m : p_.model_order) model(const_cast<ModelDecl&>(*m));
    }

  private:
    Program& p_;

    static void once(const std::vector<Annotation>& as, const Annotation& a) {
        for (const Annotation& b : as) {
            if (&b == &a) return;
            if (b.name == a.name)
                throw CompileError(a.loc, "duplicate '@" + a.name + "': first given at " +
                                              std::to_string(b.loc.line) + ":" +
                                              std::to_string(b.loc.col));
        }
    }
    static void argCount(const Annotation& a, size_t lo, size_t hi, const char* what) {
        if (a.args.size() < lo || a.args.size() > hi)
            throw CompileError(a.loc, "'@" + a.name + "' takes " + what + ", found " +
                                          std::to_string(a.args.size()) + " argument" +
                                          (a.args.size() == 1 ? "" : "s"));
    }
    static const TraitArg& nameArg(const Annotation& a, size_t i, const char* what) {
        const TraitArg& g = a.args[i];
        if (g.kind != TraitArg::Kind::Name || g.text.empty())
            throw CompileError(g.loc, "'@" + a.name + "' expects " + what + " here");
        return g;
    }
    static bool isNamedNumber(const TraitArg& g) {
        return g.kind == TraitArg::Kind::Number && !g.text.empty();
    }

    /// A parameter's @role; `*at` the cosine of `@role(reflectance, at = c)` (1 without one).
    Role role(const std::vector<Annotation>& as, Type type, const char* where, double* at) {
        Role r = Role::None;
        for (const Annotation& a : as) {
            once(as, a);
            if (a.name != "role")
                throw CompileError(a.loc, "unknown trait '@" + a.name + "' on a " + where +
                                              " (a parameter takes @role)");
            argCount(a, 1, 2, "a role and, for a reflectance, optionally at = LoH");
            const TraitArg& g = nameArg(a, 0, "a role name");
            static const Role all[] = {Role::Width,      Role::Roughness,   Role::Exponent,
                                       Role::Angle,      Role::Reflectance, Role::Ior,
                                       Role::Extinction, Role::Albedo};
            for (Role x : all)
                if (g.text == roleName(x)) r = x;
            if (r == Role::None)
                throw CompileError(g.loc, "unknown role '" + g.text + "' (roles: " + kRoles + ")");
            if (a.args.size() == 2) {
                const TraitArg& c = a.args[1];
                if (r != Role::Reflectance || !isNamedNumber(c) || c.text != "at" ||
                    !(c.number >= 0 && c.number <= 1))
                    throw CompileError(c.loc,
                                       r != Role::Reflectance
                                           ? "only a reflectance takes a second argument "
                                             "(at = LoH)"
                                           : "'@role(reflectance, ...)': expected 'at = c' "
                                             "with c in [0, 1], the LoH the reflectance is at");
                *at = c.number;
            }
            const bool colour = r == Role::Reflectance || r == Role::Albedo || r == Role::Ior ||
                                r == Role::Extinction;
            if (type == Type::Bool || (type == Type::Rgb && !colour))
                throw CompileError(g.loc, std::string("a ") + typeName(type) +
                                              " parameter cannot have the role '" + g.text +
                                              "' (it needs a float)");
        }
        return r;
    }

    const TermDecl& termArg(const Annotation& a, const TraitArg& g) {
        auto it = p_.terms.find(g.text);
        if (it == p_.terms.end())
            throw CompileError(g.loc, "'@" + a.name + "': '" + g.text + "' is not a term");
        return *it->second;
    }

    static size_t roleCount(const TermDecl& t, Role r) {
        size_t n = 0;
        for (const TermParam& p : t.params) n += p.role == r;
        return n;
    }

    /// The same role (a reflectance at the same LoH), or a reflectance at normal incidence and an
    /// index of refraction: variants convert between the two (lower.cpp, swappedArg).
    static bool rolesMatch(const TermParam& a, const TermParam& b) {
        auto f0OrIor = [](const TermParam& p) {
            return p.role == Role::Ior || (p.role == Role::Reflectance && p.reflectance_at == 1);
        };
        return (a.role == b.role && a.reflectance_at == b.reflectance_at) ||
               (f0OrIor(a) && f0OrIor(b));
    }

    ClaimTrait claim(const Annotation& a, std::string* why) {
        argCount(a, 1, 2, "a claim and, optionally, its reason (a string)");
        const TraitArg& g = nameArg(a, 0,
                                    "a claim (normalized, conserves, bound, approximation "
                                    "or none)");
        if (a.args.size() == 2) {
            if (a.args[1].kind != TraitArg::Kind::String)
                throw CompileError(a.args[1].loc, "a claim's reason is a string");
            *why = a.args[1].text;
        }
        if (g.text == "normalized") return ClaimTrait::Normalized;
        if (g.text == "conserves") return ClaimTrait::Conserves;
        if (g.text == "bound") return ClaimTrait::Bound;
        if (g.text == "approximation") return ClaimTrait::Approximation;
        if (g.text == "none") return ClaimTrait::Unclaimed;
        throw CompileError(g.loc, "unknown claim '" + g.text +
                                      "' (normalized, conserves, bound, approximation or none)");
    }

    LobeTrait lobe(const Annotation& a, double* width) {
        argCount(a, 1, 2,
                 "a centre (normal, mirror, half_vector or tangent_cone) and, optionally, "
                 "width = radians");
        const TraitArg& g = nameArg(a, 0, "a centre");
        if (a.args.size() == 2) {
            const TraitArg& w = a.args[1];
            if (!isNamedNumber(w) || w.text != "width" || !(w.number > 0))
                throw CompileError(w.loc, "'@lobe': expected 'width = w' with w > 0 (radians)");
            *width = w.number;
        }
        if (g.text == "normal") return LobeTrait::Normal;
        if (g.text == "mirror") return LobeTrait::Mirror;
        if (g.text == "half_vector") return LobeTrait::HalfVector;
        if (g.text == "tangent_cone") return LobeTrait::TangentCone;
        throw CompileError(g.loc, "unknown lobe centre '" + g.text +
                                      "' (normal, mirror, half_vector or tangent_cone)");
    }

    void term(TermDecl& t) {
        Traits& tr = t.traits;
        for (const Annotation& a : t.annotations) {
            once(t.annotations, a);
            if (a.name == "pairs") {
                if (t.kind != TermKind::D)
                    throw CompileError(a.loc, "'@pairs' names the G terms of a D; '" + t.name +
                                                  "' is " + aKind(t.kind) + " term");
                if (roleCount(t, Role::Width) + roleCount(t, Role::Exponent) == 0)
                    throw CompileError(a.loc, "'@pairs' needs a parameter of '" + t.name +
                                                  "' with @role(width) or @role(exponent) (the "
                                                  "lab gives the G its alpha)");
                argCount(a, 1, 64, "one or more G terms");
                for (size_t i = 0; i < a.args.size(); ++i) {
                    const TraitArg& g = nameArg(a, i, "a G term's name");
                    const TermDecl& gt = termArg(a, g);
                    if (gt.kind != TermKind::G)
                        throw CompileError(g.loc, "'@pairs': '" + g.text + "' is " +
                                                      aKind(gt.kind) + " term, not a G term");
                    if (gt.params.size() != 1 || gt.params[0].role != Role::Width)
                        throw CompileError(
                            g.loc, "'@pairs': '" + g.text +
                                       "' must take one parameter, with @role(width) (the D's "
                                       "alpha), it takes " +
                                       std::to_string(gt.params.size()));
                    tr.pairs.push_back(g.text);
                }
            } else if (a.name == "approximates" || a.name == "unguarded" ||
                       a.name == "unrewritten") {
                // @unrewritten(T) takes T's parameters exactly, as @unguarded(T) does.
                const bool unguarded = a.name == "unguarded" || a.name == "unrewritten";
                size_t max_args = unguarded ? 1 : 64;
                argCount(a, 1, max_args,
                         unguarded ? "one term" : "a term and, optionally, settings name = value");
                const TraitArg& g = nameArg(a, 0, "a term's name");
                const TermDecl& r = termArg(a, g);
                if (&r == &t)
                    throw CompileError(g.loc, "'@" + a.name + "': a term cannot name itself");
                if (r.kind != t.kind)
                    throw CompileError(g.loc, "'@" + a.name + "': '" + g.text + "' is " +
                                                  aKind(r.kind) + " term, '" + t.name + "' is " +
                                                  aKind(t.kind) + " term");
                // Arity: the reference's parameters in order, matched by role (a reflectance
                // and an index of refraction convert); extra trailing parameters of the
                // approximation are set by `name = value` settings.
                const size_t n = r.params.size();
                if (unguarded ? t.params.size() != n : t.params.size() < n)
                    throw CompileError(g.loc, "'@" + a.name + "': '" + g.text + "' takes " +
                                                  std::to_string(n) + " parameter" +
                                                  (n == 1 ? "" : "s") + ", '" + t.name +
                                                  "' takes " + std::to_string(t.params.size()));
                for (size_t i = 0; i < n; ++i) {
                    const TermParam &mine = t.params[i], &theirs = r.params[i];
                    const bool ok = unguarded
                                        ? mine.type == theirs.type && mine.role == theirs.role &&
                                              mine.reflectance_at == theirs.reflectance_at
                                        : rolesMatch(mine, theirs);
                    if (!ok)
                        throw CompileError(
                            g.loc, "'@" + a.name + "': parameter " + std::to_string(i + 1) +
                                       " of '" + g.text + "' ('" + theirs.name + "', role " +
                                       roleText(theirs.role, theirs.reflectance_at) +
                                       ") does not match '" + mine.name + "' (role " +
                                       roleText(mine.role, mine.reflectance_at) + ")");
                }
                std::set<std::string> set;
                for (size_t i = 1; i < a.args.size(); ++i) {
                    const TraitArg& s = a.args[i];
                    if (!isNamedNumber(s))
                        throw CompileError(s.loc,
                                           "'@approximates': expected a setting "
                                           "'name = value' of an extra parameter");
                    bool extra = false;
                    for (size_t k = n; k < t.params.size(); ++k)
                        extra |= t.params[k].name == s.text;
                    if (!extra)
                        throw CompileError(s.loc, "'@approximates': '" + s.text +
                                                      "' is not an extra parameter of '" + t.name +
                                                      "'");
                    set.insert(s.text);
                    tr.approximation_settings.push_back({s.text, s.number});
                }
                for (size_t k = n; k < t.params.size(); ++k)
                    if (!set.count(t.params[k].name))
                        throw CompileError(a.loc, "'@approximates': '" + t.name +
                                                      "' has the extra parameter '" +
                                                      t.params[k].name + "'; give it a value ('" +
                                                      t.params[k].name + " = ...')");
                (a.name == "unrewritten" ? tr.unrewritten_of
                 : unguarded             ? tr.unguarded_of
                                         : tr.approximates) = g.text;
            } else if (a.name == "claims") {
                tr.claim = claim(a, &tr.claim_why);
                if (tr.claim == ClaimTrait::Normalized && t.kind != TermKind::D)
                    throw CompileError(a.loc, "'@claims(normalized)' is for a D term; '" + t.name +
                                                  "' is " + aKind(t.kind) + " term");
                if (tr.claim == ClaimTrait::Bound && t.kind != TermKind::G)
                    throw CompileError(a.loc, "'@claims(bound)' is for a G term");
            } else if (a.name == "lobe") {
                tr.lobe = lobe(a, &tr.lobe_width);
            } else if (a.name == "albedo") {
                if (!a.expr)
                    throw CompileError(a.loc, "'@albedo' needs an expression: '@albedo(E0)'");
                tr.albedo = a.expr;
                if (!a.args.empty()) tr.albedo_why = a.args[0].text;
            } else if (a.name == "kinks") {
                if (t.kind != TermKind::G) throw CompileError(a.loc, "'@kinks' is for a G term");
                argCount(a, 1, 1, "one kind of kink (v_cavity, min_nol_nov or clamped_lambda)");
                const TraitArg& g = nameArg(a, 0, "a kind of kink");
                if (g.text != "v_cavity" && g.text != "min_nol_nov" && g.text != "clamped_lambda")
                    throw CompileError(g.loc, "unknown kink '" + g.text +
                                                  "' (v_cavity, min_nol_nov or clamped_lambda)");
                tr.kinks = g.text;
            } else {
                throw CompileError(a.loc, "unknown trait '@" + a.name +
                                              "' on a term (a term takes " + kTermTraits + ")");
            }
        }
        if (tr.claim == ClaimTrait::Bound && tr.approximates.empty())
            throw CompileError(t.loc,
                               "'@claims(bound)' needs '@approximates(...)': bound by what?");
    }

    /// `@gltf("field", EXPR, "note")`: a known field, once per model, of its type.
    static Traits::Gltf gltf(const ModelDecl& m, const Annotation& a) {
        if (!a.expr || a.args.empty())
            throw CompileError(a.loc,
                               "'@gltf' needs a field and its value: '@gltf(\"field\", "
                               "EXPR, \"what the mapping loses\")'");
        const TraitArg& f = a.args[0];
        const GltfField* field = findGltfField(f.text);
        if (!field) {
            std::string known;
            for (const GltfField& g : gltfFields())
                known += std::string(known.empty() ? "" : ", ") + g.name;
            throw CompileError(f.loc, "unknown glTF field '" + f.text + "' (" + known + ")");
        }
        for (const Traits::Gltf& g : m.traits.gltf)
            if (g.field == f.text)
                throw CompileError(
                    f.loc, "duplicate '@gltf(\"" + f.text + "\", ...)': first given at " +
                               std::to_string(g.loc.line) + ":" + std::to_string(g.loc.col));
        if (!field->rgb && a.expr->type != Type::Float)
            throw CompileError(a.expr->loc,
                               "glTF's " + f.text + " is a float, found " + typeName(a.expr->type));
        Traits::Gltf g;
        g.field = f.text;
        g.value = a.expr;
        g.text = a.expr_text;
        g.loc = f.loc;
        if (a.args.size() > 1) g.note = a.args[1].text;
        return g;
    }

    void model(ModelDecl& m) {
        Traits& tr = m.traits;
        for (const Annotation& a : m.annotations) {
            if (a.name != "furnace" && a.name != "gltf") once(m.annotations, a);
            if (a.name == "claims") {
                tr.claim = claim(a, &tr.claim_why);
                if (tr.claim == ClaimTrait::Normalized || tr.claim == ClaimTrait::Bound)
                    throw CompileError(a.loc, "a model claims conserves, approximation or none");
            } else if (a.name == "lobe") {
                tr.lobe = lobe(a, &tr.lobe_width);
            } else if (a.name == "furnace") {
                Traits::Furnace fc;
                for (size_t i = 0; i < a.args.size(); ++i) {
                    const TraitArg& g = a.args[i];
                    if (g.kind == TraitArg::Kind::String && i == 0) {
                        fc.label = g.text;
                        continue;
                    }
                    if (g.kind == TraitArg::Kind::String && i + 1 == a.args.size() && i > 0) {
                        fc.why = g.text;
                        continue;
                    }
                    if (!isNamedNumber(g))
                        throw CompileError(g.loc,
                                           "'@furnace' takes an optional label (a string), "
                                           "settings 'param = value' and an optional "
                                           "reason (a string)");
                    bool found = false;
                    for (const ModelParam& p : m.params) found |= p.name == g.text;
                    if (!found)
                        throw CompileError(g.loc, "'@furnace': model '" + m.name +
                                                      "' has no parameter '" + g.text + "'");
                    fc.set.push_back({g.text, g.number});
                }
                tr.furnace.push_back(fc);
            } else if (a.name == "gltf") {
                tr.gltf.push_back(gltf(m, a));
            } else {
                throw CompileError(a.loc, "unknown trait '@" + a.name +
                                              "' on a model (a model takes " + kModelTraits + ")");
            }
        }
    }
};

}  // namespace

void checkTraits(Program& p) {
    TraitChecker(p).run();
}

}  // namespace facet
