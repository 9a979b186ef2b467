// The type checker: resolves every name and call, gives every expression its type, checks
// term kinds, arities, parameter ranges and material values (docs/LANGUAGE.md).
#include <cmath>
#include <cstring>
#include <sstream>

#include "facet/builtins.h"
#include "facet/format.h"
#include "facet/program.h"
#include "facet/suggest.h"

namespace facet {

namespace {

/// Names visible in one body: parameters, then lets in order.
template <typename Map>
std::vector<std::string> keysOf(const Map& m) {
    std::vector<std::string> keys;
    for (const auto& kv : m) keys.push_back(kv.first);
    return keys;
}

struct Scope {
    struct Entry {
        std::string name;
        Type type;
        Ref ref;
        int slot;
        Loc loc;
    };
    std::vector<Entry> entries;
    const Entry* find(const std::string& n) const {
        for (auto it = entries.rbegin(); it != entries.rend(); ++it)
            if (it->name == n) return &*it;
        return nullptr;
    }
};

Type join(Type a, Type b) {
    return (a == Type::Rgb || b == Type::Rgb) ? Type::Rgb : Type::Float;
}

bool numeric(Type t) {
    return t == Type::Float || t == Type::Rgb;
}

/// "a D", "an F", "a diffuse": the kind with its article.
std::string aTermKind(TermKind k) {
    return std::string(k == TermKind::F ? "an " : "a ") + termKindName(k);
}

class TypeChecker {
  public:
    explicit TypeChecker(Program& p) : p_(p) {}

    void run() {
        for (const TermDecl* t : p_.term_order) term(const_cast<TermDecl&>(*t));
        for (const ModelDecl* m : p_.model_order) model(const_cast<ModelDecl&>(*m));
        for (const MaterialDecl* m : p_.material_order) material(const_cast<MaterialDecl&>(*m));
        for (const SceneDecl* s : p_.scene_order) scene(*s);
    }

  private:
    void bindName(Scope& s, const std::string& name, const Loc& loc, Type t, Ref ref, int slot) {
        if (const Scope::Entry* e = s.find(name))
            throw CompileError(loc, "duplicate definition of '" + name + "': first defined at " +
                                        std::to_string(e->loc.line) + ":" +
                                        std::to_string(e->loc.col));
        if (inputByName(name) >= 0 || name == "PI")
            throw CompileError(loc, "'" + name + "' is a built-in input and cannot be redefined");
        s.entries.push_back({name, t, ref, slot, loc});
    }

    void term(TermDecl& t) {
        Scope s;
        for (size_t i = 0; i < t.params.size(); ++i)
            bindName(s, t.params[i].name, t.params[i].loc, t.params[i].type, Ref::Param,
                     static_cast<int>(i));
        lets(s, t.lets, /*in_term=*/true);
        t.type = expr(*t.ret, s, true);
        auto requireFloat = [&](Expr& e, const char* what) {
            if (e.type != Type::Float)
                throw CompileError(e.loc, std::string("a ") + termKindName(t.kind) + " term's " +
                                              what + " is a float, found " + typeName(e.type));
        };
        if (t.kind == TermKind::D || t.kind == TermKind::G) requireFloat(*t.ret, "value");
        if (!numeric(t.type))
            throw CompileError(t.ret->loc, std::string("a term's value is float or rgb, found ") +
                                               typeName(t.type));
        if (t.vis) {
            expr(*t.vis, s, true);
            requireFloat(*t.vis, "'vis' form");
        }
        for (Annotation& a : t.annotations) {
            if (a.name != "albedo" || !a.expr) continue;
            // Over the parameters alone: E(0) depends on no direction, and no let.
            Scope ps;
            for (size_t i = 0; i < t.params.size(); ++i)
                bindName(ps, t.params[i].name, t.params[i].loc, t.params[i].type, Ref::Param,
                         static_cast<int>(i));
            if (expr(*a.expr, ps, true) != Type::Float)
                throw CompileError(a.expr->loc, "'@albedo(...)' is a float, found " +
                                                    std::string(typeName(a.expr->type)));
            if (const Expr* in = firstInput(*a.expr))
                throw CompileError(in->loc,
                                   "'@albedo(...)' is E at normal incidence, a "
                                   "function of the parameters: it cannot read '" +
                                       in->name + "'");
        }
    }

    static const Expr* firstInput(const Expr& e) {
        if (e.kind == Expr::Kind::Name && e.ref == Ref::Input) return &e;
        for (const auto& a : e.args)
            if (const Expr* f = firstInput(*a)) return f;
        return nullptr;
    }

    void lets(Scope& s, std::vector<Let>& ls, bool in_term) {
        for (size_t i = 0; i < ls.size(); ++i) {
            Type ty = expr(*ls[i].value, s, in_term);
            bindName(s, ls[i].name, ls[i].loc, ty, Ref::Let, static_cast<int>(i));
        }
    }

    void model(ModelDecl& m) {
        Scope s;
        for (size_t i = 0; i < m.params.size(); ++i) {
            ModelParam& p = m.params[i];
            if (p.has_range && p.type == Type::Bool)
                throw CompileError(p.range_loc, "a bool parameter has no range");
            Type dt = constValue(*p.default_value, p.value);
            coerce(*p.default_value, dt, p.type, "the default of '" + p.name + "'");
            if (dt == Type::Float && p.type == Type::Rgb) p.value[1] = p.value[2] = p.value[0];
            checkRange(p, p.value, *p.default_value, "default");
            bindName(s, p.name, p.loc, p.type, Ref::Param, static_cast<int>(i));
        }
        for (Annotation& a : m.annotations) {
            if (a.name != "gltf" || !a.expr) continue;
            // Over the parameters alone (the scope before the lets): a material's constants.
            const Type t = expr(*a.expr, s, true);
            if (!numeric(t))
                throw CompileError(a.expr->loc, "'@gltf(...)' is a float or an rgb value, found " +
                                                    std::string(typeName(t)));
            if (const Expr* in = firstInput(*a.expr))
                throw CompileError(in->loc,
                                   "'@gltf(...)' is a function of the parameters: it cannot "
                                   "read '" +
                                       in->name + "'");
        }
        lets(s, m.lets, false);
        Type bt = expr(*m.brdf, s, false);
        if (!numeric(bt))
            throw CompileError(
                m.brdf->loc,
                std::string("expected an rgb or float value for 'brdf', found ") + typeName(bt));
    }

    /// `e` is the value's expression: for an rgb tuple the error points at the component.
    void checkRange(const ModelParam& p, const double* v, const Expr& e, const char* what) {
        if (!p.has_range) return;
        int n = p.type == Type::Rgb ? 3 : 1;
        for (int c = 0; c < n; ++c)
            if (!(v[c] >= p.lo && v[c] <= p.hi))
                throw CompileError(e.kind == Expr::Kind::Tuple ? e.args[c]->loc : e.loc,
                                   std::string(what) + " of '" + p.name + "' is " +
                                       sigDigits(v[c], 9) + ", outside its range [" +
                                       sigDigits(p.lo, 9) + ", " + sigDigits(p.hi, 9) + "]");
    }

    void coerce(const Expr& e, Type have, Type want, const std::string& what) {
        if (have == want || (have == Type::Float && want == Type::Rgb)) return;
        throw CompileError(e.loc, "wrong type for " + what + ": expected " + typeName(want) +
                                      ", found " + typeName(have));
    }

    void material(MaterialDecl& m) {
        auto it = p_.models.find(m.model);
        if (it == p_.models.end()) {
            std::string hint = p_.terms.count(m.model)
                                   ? " ('" + m.model + "' is a term, a material needs a model)"
                                   : "";
            if (hint.empty()) hint = didYouMean(m.model, keysOf(p_.models));
            throw CompileError(m.model_loc, "unknown model '" + m.model + "'" + hint);
        }
        m.resolved = it->second;
        const ModelDecl& model = *m.resolved;
        for (size_t i = 0; i < m.args.size(); ++i) {
            MaterialArg& a = m.args[i];
            for (size_t j = 0; j < i; ++j)
                if (m.args[j].name == a.name)
                    throw CompileError(a.loc, "parameter '" + a.name + "' is given twice");
            for (size_t k = 0; k < model.params.size(); ++k)
                if (model.params[k].name == a.name) a.param = static_cast<int>(k);
            if (a.param < 0) {
                std::vector<std::string> names;
                for (const ModelParam& mp : model.params) names.push_back(mp.name);
                throw CompileError(a.loc, "model '" + model.name + "' has no parameter '" + a.name +
                                              "'" + didYouMean(a.name, names));
            }
            const ModelParam& p = model.params[a.param];
            Type t = constValue(*a.value, a.evaluated);
            coerce(*a.value, t, p.type, "parameter '" + a.name + "'");
            if (t == Type::Float && p.type == Type::Rgb)
                a.evaluated[1] = a.evaluated[2] = a.evaluated[0];
            checkRange(p, a.evaluated, *a.value, "value");
        }
    }

    void scene(const SceneDecl& s) {
        // A scene lists materials, or models (their parameters free over the domain's ranges).
        std::vector<const ModelDecl*> models;
        for (size_t i = 0; i < s.materials.size(); ++i) {
            const auto& [name, loc] = s.materials[i];
            for (size_t j = 0; j < i; ++j)
                if (s.materials[j].first == name)
                    throw CompileError(loc, "'" + name + "' is listed twice in the scene");
            if (p_.materials.count(name)) continue;
            if (auto m = p_.models.find(name); m != p_.models.end()) {
                models.push_back(m->second);
                continue;
            }
            std::string hint =
                p_.terms.count(name)
                    ? " ('" + name + "' is a term, a scene lists materials or models)"
                    : didYouMean(name, keysOf(p_.materials));
            throw CompileError(loc, "unknown material '" + name + "'" + hint);
        }
        if (s.materials.empty())
            throw CompileError(s.loc, "scene '" + s.name + "' lists no materials");
        // Each narrowed range names a parameter of a listed model and lies inside its range.
        for (const SceneRange& r : s.ranges) {
            bool found = false;
            for (const ModelDecl* m : models)
                for (const ModelParam& mp : m->params) {
                    if (mp.name != r.name) continue;
                    found = true;
                    if (mp.type == Type::Bool)
                        throw CompileError(r.loc, "'" + r.name + "' of model '" + m->name +
                                                      "' is a bool: it takes no range");
                    if (mp.has_range && (r.lo < mp.lo || r.hi > mp.hi))
                        throw CompileError(r.loc, "the domain's range of '" + r.name +
                                                      "' must lie inside model '" + m->name +
                                                      "''s range [" + sigDigits(mp.lo, 9) + ", " +
                                                      sigDigits(mp.hi, 9) + "]");
                }
            if (!found)
                throw CompileError(r.loc, "no model listed in scene '" + s.name +
                                              "' has a parameter '" + r.name +
                                              "' (a material fixes its parameters; list the "
                                              "model to let them vary)");
        }
    }

    /// Evaluates a constant expression (numbers, rgb tuples, PI, true/false, + - * /).
    Type constValue(const Expr& e, double* out) {
        switch (e.kind) {
            case Expr::Kind::Number:
                out[0] = e.number;
                return Type::Float;
            case Expr::Kind::Bool:
                out[0] = e.boolean ? 1 : 0;
                return Type::Bool;
            case Expr::Kind::Name:
                if (e.name == "PI") return out[0] = M_PI, Type::Float;
                break;
            case Expr::Kind::Tuple:
                for (int c = 0; c < 3; ++c) {
                    double v[3];
                    if (constValue(*e.args[c], v) != Type::Float)
                        throw CompileError(e.args[c]->loc,
                                           "expected a number for an rgb component");
                    out[c] = v[0];
                }
                return Type::Rgb;
            case Expr::Kind::Unary:
                if (e.name == "-") {
                    Type t = constValue(*e.args[0], out);
                    if (!numeric(t)) break;
                    for (int c = 0; c < 3; ++c) out[c] = -out[c];
                    return t;
                }
                break;
            case Expr::Kind::Binary: {
                if (std::strchr("+-*/", e.name[0]) == nullptr || e.name.size() != 1) break;
                double a[3], b[3];
                Type ta = constValue(*e.args[0], a), tb = constValue(*e.args[1], b);
                if (!numeric(ta) || !numeric(tb)) break;
                if (ta == Type::Float) a[1] = a[2] = a[0];
                if (tb == Type::Float) b[1] = b[2] = b[0];
                for (int c = 0; c < 3; ++c) {
                    switch (e.name[0]) {
                        case '+':
                            out[c] = a[c] + b[c];
                            break;
                        case '-':
                            out[c] = a[c] - b[c];
                            break;
                        case '*':
                            out[c] = a[c] * b[c];
                            break;
                        default:
                            out[c] = a[c] / b[c];
                            break;
                    }
                    if (!std::isfinite(out[c]))
                        throw CompileError(e.loc, "constant value is not finite");
                }
                return join(ta, tb);
            }
            default:
                break;
        }
        throw CompileError(
            e.loc, "expected a constant value (a number, an rgb value (r, g, b) or true/false)");
    }

    Type expr(Expr& e, const Scope& s, bool in_term) {
        e.type = exprImpl(e, s, in_term);
        return e.type;
    }

    Type exprImpl(Expr& e, const Scope& s, bool in_term) {
        switch (e.kind) {
            case Expr::Kind::Number:
                return Type::Float;
            case Expr::Kind::Bool:
                return Type::Bool;
            case Expr::Kind::Name: {
                if (const Scope::Entry* en = s.find(e.name)) {
                    e.ref = en->ref;
                    e.slot = en->slot;
                    return en->type;
                }
                int in = inputByName(e.name);
                if (in >= 0) {
                    e.ref = Ref::Input;
                    e.slot = in;
                    return inputIsVector(static_cast<Input>(in)) ? Type::Rgb : Type::Float;
                }
                if (e.name == "PI") {
                    e.ref = Ref::Constant;
                    return Type::Float;
                }
                if (p_.terms.count(e.name) || builtinByName(e.name))
                    throw CompileError(e.loc, "'" + e.name + "' is a function: expected a call '" +
                                                  e.name + "(...)'");
                std::vector<std::string> names;
                for (const Scope::Entry& en : s.entries) names.push_back(en.name);
                for (int i = 0; i < static_cast<int>(Input::Count); ++i)
                    names.push_back(inputName(static_cast<Input>(i)));
                names.push_back("PI");
                throw CompileError(e.loc,
                                   "undefined name '" + e.name + "'" + didYouMean(e.name, names));
            }
            case Expr::Kind::Unary: {
                Type t = expr(*e.args[0], s, in_term);
                if (e.name == "!") {
                    if (t != Type::Bool)
                        throw CompileError(
                            e.args[0]->loc,
                            std::string("wrong type for '!': expected bool, found ") + typeName(t));
                    return Type::Bool;
                }
                if (!numeric(t))
                    throw CompileError(
                        e.args[0]->loc,
                        std::string("wrong type for '-': expected float or rgb, found ") +
                            typeName(t));
                return t;
            }
            case Expr::Kind::Binary: {
                Type a = expr(*e.args[0], s, in_term), b = expr(*e.args[1], s, in_term);
                const std::string& op = e.name;
                if (op == "&&" || op == "||") {
                    for (int i = 0; i < 2; ++i)
                        if (e.args[i]->type != Type::Bool)
                            throw CompileError(e.args[i]->loc, "wrong type for '" + op +
                                                                   "': expected bool, found " +
                                                                   typeName(e.args[i]->type));
                    return Type::Bool;
                }
                if (op == "<" || op == "<=" || op == ">" || op == ">=" || op == "==" ||
                    op == "!=") {
                    for (int i = 0; i < 2; ++i)
                        if (e.args[i]->type != Type::Float)
                            throw CompileError(e.args[i]->loc, "wrong type for '" + op +
                                                                   "': expected float, found " +
                                                                   typeName(e.args[i]->type));
                    return Type::Bool;
                }
                for (int i = 0; i < 2; ++i)
                    if (!numeric(e.args[i]->type))
                        throw CompileError(e.args[i]->loc, "wrong type for '" + op +
                                                               "': expected float or rgb, found " +
                                                               typeName(e.args[i]->type));
                return join(a, b);
            }
            case Expr::Kind::Ternary: {
                Type c = expr(*e.args[0], s, in_term);
                if (c != Type::Bool)
                    throw CompileError(
                        e.args[0]->loc,
                        std::string("wrong type for the condition of '?': expected bool, found ") +
                            typeName(c));
                Type a = expr(*e.args[1], s, in_term), b = expr(*e.args[2], s, in_term);
                if (a == Type::Bool && b == Type::Bool) return Type::Bool;
                if (!numeric(a) || !numeric(b))
                    throw CompileError(e.loc,
                                       std::string("the branches of '?' have different types: ") +
                                           typeName(a) + " and " + typeName(b));
                return join(a, b);
            }
            case Expr::Kind::Tuple:
                for (auto& a : e.args) {
                    Type t = expr(*a, s, in_term);
                    if (t != Type::Float)
                        throw CompileError(
                            a->loc,
                            std::string("wrong type for an rgb component: expected float, found ") +
                                typeName(t));
                }
                return Type::Rgb;
            case Expr::Kind::Member: {
                Type t = expr(*e.args[0], s, in_term);
                static const char* chans = "rgbxyz";
                const char* p = e.name.size() == 1 ? std::strchr(chans, e.name[0]) : nullptr;
                if (!p)
                    throw CompileError(
                        e.loc, "expected a channel ('r', 'g', 'b', 'x', 'y' or 'z'), found '" +
                                   e.name + "'");
                if (t != Type::Rgb)
                    throw CompileError(e.loc, std::string("wrong type for '.") + e.name +
                                                  "': expected rgb, found " + typeName(t));
                e.slot = static_cast<int>(p - chans) % 3;
                return Type::Float;
            }
            case Expr::Kind::Call:
                return call(e, s, in_term);
        }
        return Type::Error;
    }

    void arity(const Expr& e, size_t want, const std::string& what) {
        if (e.args.size() != want)
            throw CompileError(e.loc, "wrong number of arguments for " + what + ": expected " +
                                          std::to_string(want) + ", found " +
                                          std::to_string(e.args.size()));
    }

    Type call(Expr& e, const Scope& s, bool in_term) {
        if (e.name == "microfacet") {
            if (in_term)
                throw CompileError(e.loc,
                                   "'microfacet' combines terms in a model, not inside a term");
            arity(e, 3, "'microfacet(D, G, F)'");
            static const TermKind kinds[3] = {TermKind::D, TermKind::G, TermKind::F};
            for (int i = 0; i < 3; ++i) {
                Expr& a = *e.args[i];
                auto it = a.kind == Expr::Kind::Call ? p_.terms.find(a.name) : p_.terms.end();
                if (it == p_.terms.end() || it->second->kind != kinds[i]) {
                    std::string found;
                    if (it != p_.terms.end())
                        found = ", found " + aTermKind(it->second->kind) + " term";
                    else if (a.kind == Expr::Kind::Call)
                        found = ", found '" + a.name + "', which is not a term";
                    throw CompileError(a.loc, std::string("argument ") + std::to_string(i + 1) +
                                                  " of 'microfacet' must be a call of " +
                                                  aTermKind(kinds[i]) + " term" + found);
                }
                expr(a, s, in_term);
            }
            e.ref = Ref::Microfacet;
            return join(e.args[0]->type, join(e.args[1]->type, e.args[2]->type));
        }
        if (const Builtin* b = builtinByName(e.name)) {
            arity(e, b->arity, "'" + e.name + "'");
            Type result = Type::Float;
            for (size_t i = 0; i < e.args.size(); ++i) {
                Type t = expr(*e.args[i], s, in_term);
                bool cond = b->kind == BuiltinKind::Select && i == 0;
                if (cond) {
                    if (t != Type::Bool)
                        throw CompileError(
                            e.args[i]->loc,
                            "wrong type for argument 1 of 'select': expected bool, found " +
                                std::string(typeName(t)));
                    continue;
                }
                if (!numeric(t))
                    throw CompileError(e.args[i]->loc,
                                       "wrong type for argument " + std::to_string(i + 1) +
                                           " of '" + e.name + "': expected float or rgb, found " +
                                           typeName(t));
                result = join(result, t);
            }
            e.ref = Ref::Builtin;
            e.slot = static_cast<int>(b - builtins());
            switch (b->kind) {
                case BuiltinKind::Dot:
                case BuiltinKind::Length:
                    return Type::Float;
                case BuiltinKind::Cross:
                case BuiltinKind::Normalize:
                    return Type::Rgb;
                default:
                    return result;
            }
        }
        auto it = p_.terms.find(e.name);
        if (it == p_.terms.end()) {
            if (p_.models.count(e.name))
                throw CompileError(
                    e.loc, "'" + e.name + "' is a model: a brdf can call terms, not models");
            std::vector<std::string> names = keysOf(p_.terms);
            names.push_back("microfacet");
            for (size_t i = 0; i < builtinCount(); ++i) names.push_back(builtins()[i].name);
            throw CompileError(
                e.loc, "unknown term or function '" + e.name + "'" + didYouMean(e.name, names));
        }
        if (in_term)
            throw CompileError(
                e.loc, "a term cannot call another term ('" + e.name + "'): write it in the model");
        const TermDecl& t = *it->second;
        arity(e, t.params.size(), "term '" + t.name + "'");
        for (size_t i = 0; i < e.args.size(); ++i) {
            Type have = expr(*e.args[i], s, in_term);
            coerce(*e.args[i], have, t.params[i].type,
                   "argument '" + t.params[i].name + "' of '" + t.name + "'");
        }
        e.ref = Ref::Term;
        e.term = &t;
        return t.type;
    }

    Program& p_;
};

}  // namespace

void typeCheck(Program& p) {
    TypeChecker(p).run();
    checkTraits(p);
}

}  // namespace facet
