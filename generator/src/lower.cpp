// Lowering: every rgb value becomes three lanes, every term call is inlined (its nodes tagged
// with the term as their origin), geometric inputs are built on first use from N, L, V, T.
#include "facet/lower.h"

#include <cmath>
#include <stdexcept>

#include "facet/builtins.h"
#include "facet/passes.h"

namespace facet {

namespace {

struct Val {
    Type type = Type::Float;
    uint32_t lane[3] = {kNone, kNone, kNone};
    uint32_t lanes() const { return type == Type::Rgb ? 3 : 1; }
    uint32_t at(int c) const { return type == Type::Rgb ? lane[c] : lane[0]; }  // broadcast
};

std::string firstLine(const std::string& s) {
    return s.substr(0, s.find('\n'));
}

class Lowerer {
  public:
    Lowerer(Function& fn) : fn_(fn), b_(fn, false, false) {}

    Builder& b() { return b_; }

    // ---- geometry -----------------------------------------------------------------
    Val vec(uint32_t x, uint32_t y, uint32_t z) {
        Val v;
        v.type = Type::Rgb;
        v.lane[0] = x, v.lane[1] = y, v.lane[2] = z;
        return v;
    }
    Val scalar(uint32_t x) {
        Val v;
        v.lane[0] = x;
        return v;
    }
    uint32_t named(const std::string& name, uint32_t node) {
        if (fn_.nodes[node].name.empty()) fn_.nodes[node].name = name;
        return node;
    }
    Val geomVector(GeomVector g) {
        uint32_t l[3];
        for (int c = 0; c < 3; ++c) {
            Node n;
            n.op = Op::Input;
            n.index = static_cast<uint32_t>(g) * 3 + c;
            l[c] = b_.add(n);
        }
        return vec(l[0], l[1], l[2]);
    }
    uint32_t dot(const Val& a, const Val& c) {
        // x·x + y·y + z·z, in that order, on every target.
        uint32_t xy =
            b_.op(Op::Add, b_.op(Op::Mul, a.at(0), c.at(0)), b_.op(Op::Mul, a.at(1), c.at(1)));
        return b_.op(Op::Add, xy, b_.op(Op::Mul, a.at(2), c.at(2)));
    }
    Val normalize(const Val& v, const std::string& name) {
        uint32_t len = b_.op(Op::Sqrt, dot(v, v));
        if (!name.empty()) named("len_" + name, len);
        uint32_t l[3];
        for (int c = 0; c < 3; ++c) l[c] = b_.op(Op::Div, v.at(c), len);
        return vec(l[0], l[1], l[2]);
    }
    Val cross(const Val& a, const Val& c) {
        auto comp = [&](int i, int j) {
            return b_.op(Op::Sub, b_.op(Op::Mul, a.at(i), c.at(j)),
                         b_.op(Op::Mul, a.at(j), c.at(i)));
        };
        return vec(comp(1, 2), comp(2, 0), comp(0, 1));
    }

    Val input(Input in) {
        int i = static_cast<int>(in);
        if (cache_[i].lane[0] != kNone) return cache_[i];
        std::string saved = b_.origin;
        b_.origin = "geometry";  // inputs belong to the function, whichever term asked first
        Val v;
        switch (in) {
            case Input::N:
                v = geomVector(GeomVector::N);
                break;
            case Input::L:
                v = geomVector(GeomVector::L);
                break;
            case Input::V:
                v = geomVector(GeomVector::V);
                break;
            case Input::T:
                v = geomVector(GeomVector::T);
                break;
            case Input::B:
                v = cross(input(Input::N), input(Input::T));
                break;
            case Input::H: {
                Val l = input(Input::L), w = input(Input::V);
                Val s =
                    vec(b_.op(Op::Add, l.lane[0], w.lane[0]), b_.op(Op::Add, l.lane[1], w.lane[1]),
                        b_.op(Op::Add, l.lane[2], w.lane[2]));
                v = normalize(s, "");
                named("len_H", fn_.nodes[v.lane[0]].b);
                break;
            }
            case Input::R: {
                Val n = input(Input::N), l = input(Input::L);
                uint32_t two_nol = b_.op(Op::Mul, b_.constant(2.0), input(Input::NoL).lane[0]);
                uint32_t r[3];
                for (int c = 0; c < 3; ++c)
                    r[c] = b_.op(Op::Sub, b_.op(Op::Mul, two_nol, n.lane[c]), l.lane[c]);
                v = vec(r[0], r[1], r[2]);
                break;
            }
            default: {
                static const Input pairs[][2] = {
                    {Input::N, Input::L}, {Input::N, Input::V}, {Input::N, Input::H},
                    {Input::L, Input::H}, {Input::V, Input::H}, {Input::V, Input::R},
                    {Input::L, Input::V}, {Input::L, Input::T}, {Input::V, Input::T},
                    {Input::H, Input::T}, {Input::H, Input::B}};
                const Input* pr = pairs[i - static_cast<int>(Input::NoL)];
                v = scalar(dot(input(pr[0]), input(pr[1])));
                break;
            }
        }
        if (v.type == Type::Rgb) {
            static const char* lanes[] = {"_x", "_y", "_z"};
            for (int c = 0; c < 3; ++c)
                if (in > Input::T) named(std::string(inputName(in)) + lanes[c], v.lane[c]);
        } else {
            named(inputName(in), v.lane[0]);
        }
        b_.origin = saved;
        cache_[i] = v;
        return v;
    }

    // ---- expressions --------------------------------------------------------------
    struct Env {
        std::vector<Val> params;
        std::vector<Val> lets;
    };

    Val lanewise(const Val& x, const Val& y, Op op) {
        Val r;
        r.type = (x.type == Type::Rgb || y.type == Type::Rgb) ? Type::Rgb : Type::Float;
        for (uint32_t c = 0; c < r.lanes(); ++c) r.lane[c] = b_.op(op, x.at(c), y.at(c));
        return r;
    }
    Val lanewise1(const Val& x, Op op) {
        Val r;
        r.type = x.type;
        for (uint32_t c = 0; c < r.lanes(); ++c) r.lane[c] = b_.op(op, x.at(c));
        return r;
    }
    Val broadcastConst(double v) { return scalar(b_.constant(v)); }

    Val expr(const Expr& e, const Env& env) {
        switch (e.kind) {
            case Expr::Kind::Number:
                return broadcastConst(e.number);
            case Expr::Kind::Bool: {
                Node n;
                n.op = Op::Const;
                n.value = e.boolean ? 1 : 0;
                n.is_bool = true;
                Val v = scalar(b_.add(n));
                v.type = Type::Bool;
                return v;
            }
            case Expr::Kind::Name:
                switch (e.ref) {
                    case Ref::Let:
                        return env.lets[e.slot];
                    case Ref::Param:
                        return env.params[e.slot];
                    case Ref::Input:
                        return input(static_cast<Input>(e.slot));
                    case Ref::Constant:
                        return broadcastConst(M_PI);
                    default:
                        break;
                }
                break;
            case Expr::Kind::Unary: {
                Val x = expr(*e.args[0], env);
                Val r = lanewise1(x, e.name == "!" ? Op::Not : Op::Neg);
                if (e.name == "!") r.type = Type::Bool;
                return r;
            }
            case Expr::Kind::Binary: {
                Val x = expr(*e.args[0], env), y = expr(*e.args[1], env);
                static const struct {
                    const char* s;
                    Op op;
                } ops[] = {{"+", Op::Add}, {"-", Op::Sub}, {"*", Op::Mul},  {"/", Op::Div},
                           {"<", Op::Lt},  {"<=", Op::Le}, {">", Op::Gt},   {">=", Op::Ge},
                           {"==", Op::Eq}, {"!=", Op::Ne}, {"&&", Op::And}, {"||", Op::Or}};
                for (const auto& o : ops)
                    if (e.name == o.s) {
                        Val r = lanewise(x, y, o.op);
                        if (opIsBool(o.op)) r.type = Type::Bool;
                        return r;
                    }
                break;
            }
            case Expr::Kind::Ternary: {
                Val c = expr(*e.args[0], env), x = expr(*e.args[1], env), y = expr(*e.args[2], env);
                return select(c, x, y);
            }
            case Expr::Kind::Tuple: {
                Val r;
                r.type = Type::Rgb;
                for (int c = 0; c < 3; ++c) r.lane[c] = expr(*e.args[c], env).lane[0];
                return r;
            }
            case Expr::Kind::Member:
                return scalar(expr(*e.args[0], env).at(e.slot));
            case Expr::Kind::Call:
                return call(e, env);
        }
        return broadcastConst(0);
    }

    Val select(const Val& c, const Val& x, const Val& y) {
        Val r;
        r.type = x.type == Type::Bool
                     ? Type::Bool
                     : ((x.type == Type::Rgb || y.type == Type::Rgb) ? Type::Rgb : Type::Float);
        for (uint32_t k = 0; k < r.lanes(); ++k)
            r.lane[k] = b_.op(Op::Select, c.lane[0], x.at(k), y.at(k));
        return r;
    }

    Val call(const Expr& e, const Env& env) {
        if (e.ref == Ref::Term) return term(*e.term, e, env, false).first;
        if (e.ref == Ref::Microfacet) return microfacet(e, env);
        const Builtin& bi = builtins()[e.slot];
        std::vector<Val> a;
        for (const auto& arg : e.args) a.push_back(expr(*arg, env));
        switch (bi.kind) {
            case BuiltinKind::Sqrt:
                return lanewise1(a[0], Op::Sqrt);
            case BuiltinKind::Exp:
                return lanewise1(a[0], Op::Exp);
            case BuiltinKind::Exp2:
                return lanewise1(a[0], Op::Exp2);
            case BuiltinKind::Log:
                return lanewise1(a[0], Op::Log);
            case BuiltinKind::Log2:
                return lanewise1(a[0], Op::Log2);
            case BuiltinKind::Erf:
                return lanewise1(a[0], Op::Erf);
            case BuiltinKind::Abs:
                return lanewise1(a[0], Op::Abs);
            case BuiltinKind::Saturate:
                return lanewise(lanewise(a[0], broadcastConst(0), Op::Max), broadcastConst(1),
                                Op::Min);
            case BuiltinKind::Pow:
                return lanewise(a[0], a[1], Op::Pow);
            case BuiltinKind::Min:
                return lanewise(a[0], a[1], Op::Min);
            case BuiltinKind::Max:
                return lanewise(a[0], a[1], Op::Max);
            case BuiltinKind::Clamp:
                return lanewise(lanewise(a[0], a[1], Op::Max), a[2], Op::Min);
            case BuiltinKind::Mix: {
                // a·(1 − t) + b·t: exact at t = 0 and t = 1.
                Val one_minus = lanewise(broadcastConst(1), a[2], Op::Sub);
                return lanewise(lanewise(a[0], one_minus, Op::Mul), lanewise(a[1], a[2], Op::Mul),
                                Op::Add);
            }
            case BuiltinKind::Select:
                return select(a[0], a[1], a[2]);
            case BuiltinKind::Dot:
                return scalar(dot(a[0], a[1]));
            case BuiltinKind::Cross:
                return cross(a[0], a[1]);
            case BuiltinKind::Normalize:
                return normalize(a[0], "");
            case BuiltinKind::Length:
                return scalar(b_.op(Op::Sqrt, dot(a[0], a[0])));
        }
        return broadcastConst(0);
    }

    void noteOrigin(const TermDecl& t) {
        for (const Origin& o : fn_.origins)
            if (o.term == t.name) return;
        // @unrewritten and @unguarded terms are exactly as written: no accuracy rewrite.
        fn_.origins.push_back({t.name, termKindName(t.kind), firstLine(t.doc),
                               !t.traits.unrewritten_of.empty() || !t.traits.unguarded_of.empty()});
    }

    const TermSwap* swapOf(const Expr& call) const {
        if (!variant_) return nullptr;
        for (const TermSwap& s : variant_->swaps)
            if (s.call == &call) return &s;
        return nullptr;
    }

    /// A variant's argument: the call's argument `i`, converted between a reflectance and an
    /// index of refraction where the two terms' roles differ.
    Val swappedArg(const TermDecl& from, const TermDecl& to, size_t i, const Val& v) {
        const Role a = from.params[i].role, r = to.params[i].role;
        if (a == Role::Ior && r == Role::Reflectance) {  // f0 = ((ior - 1) / (ior + 1))^2
            Val q = lanewise(lanewise(v, broadcastConst(1), Op::Sub),
                             lanewise(v, broadcastConst(1), Op::Add), Op::Div);
            return lanewise(q, q, Op::Mul);
        }
        if (a == Role::Reflectance && r == Role::Ior) {  // ior = (1 + sqrt(f0)) / (1 - sqrt(f0))
            Val s = lanewise1(v, Op::Sqrt);
            return lanewise(lanewise(broadcastConst(1), s, Op::Add),
                            lanewise(broadcastConst(1), s, Op::Sub), Op::Div);
        }
        return v;
    }

    /// Inlines a term call: returns (value, vis) — vis only when asked and present.
    std::pair<Val, Val> term(const TermDecl& called, const Expr& call, const Env& caller,
                             bool want_vis) {
        const TermSwap* swap = swapOf(call);
        const TermDecl& t = swap ? *swap->with : called;
        Env env;
        for (size_t i = 0; i < t.params.size(); ++i) {
            Val v;
            if (!swap) {
                v = expr(*call.args[i], caller);
            } else if (i < swap->mapped) {
                v = swappedArg(called, t, i, expr(*call.args[i], caller));
            } else {
                v = broadcastConst(swap->settings.at(i - swap->mapped));
            }
            if (t.params[i].type == Type::Rgb && v.type == Type::Float)
                v = vec(v.lane[0], v.lane[0], v.lane[0]);
            env.params.push_back(v);
        }
        std::string saved = b_.origin;
        b_.origin = t.name;
        noteOrigin(t);
        std::pair<Val, Val> r = body(t, env, want_vis);
        b_.origin = saved;
        return r;
    }

    std::pair<Val, Val> body(const TermDecl& t, Env& env, bool want_vis) {
        for (const Let& l : t.lets) {
            Val v = expr(*l.value, env);
            nameVal(l.name, v);
            env.lets.push_back(v);
        }
        Val ret = (!want_vis || !t.vis) ? expr(*t.ret, env) : Val{};
        Val vis = (want_vis && t.vis) ? expr(*t.vis, env) : Val{};
        return {ret, vis};
    }

    void nameVal(const std::string& name, const Val& v) {
        static const char* lanes[] = {"_r", "_g", "_b"};
        for (uint32_t c = 0; c < v.lanes(); ++c) {
            Node& n = fn_.nodes[v.lane[c]];
            if (n.name.empty() && n.op != Op::Const && n.op != Op::Param && n.op != Op::Input)
                n.name = v.type == Type::Rgb ? name + lanes[c] : name;
        }
    }

    Val microfacet(const Expr& e, const Env& env) {
        const TermSwap* gs = swapOf(*e.args[1]);
        const TermDecl& g = gs ? *gs->with : *e.args[1]->term;
        Val d = term(*e.args[0]->term, *e.args[0], env, false).first;
        Val f = term(*e.args[2]->term, *e.args[2], env, false).first;
        std::string saved = b_.origin;
        Val spec;
        if (g.vis) {
            Val vis = term(g, *e.args[1], env, true).second;
            b_.origin = "microfacet";
            // F · (Vis · D): the lane-uniform product once, then one multiply per channel.
            spec = lanewise(f, lanewise(vis, d, Op::Mul), Op::Mul);
        } else {
            Val gv = term(g, *e.args[1], env, false).first;
            b_.origin = "microfacet";
            uint32_t denom =
                b_.op(Op::Mul, b_.op(Op::Mul, b_.constant(4.0), input(Input::NoL).lane[0]),
                      input(Input::NoV).lane[0]);
            Val q = scalar(b_.op(Op::Div, b_.op(Op::Mul, gv.lane[0], d.lane[0]), denom));
            spec = lanewise(f, q, Op::Mul);
        }
        b_.origin = saved;
        return spec;
    }

    Function& fn_;
    Builder b_;
    Val cache_[static_cast<int>(Input::Count)];

  public:
    const ModelVariant* variant_ = nullptr;
};

void flattenSum(const Expr& e, std::vector<const Expr*>* out) {
    if (e.kind == Expr::Kind::Binary && e.name == "+") {
        flattenSum(*e.args[0], out);
        flattenSum(*e.args[1], out);
    } else {
        out->push_back(&e);
    }
}

IrParam toIr(const ModelParam& p) {
    IrParam ip;
    ip.name = p.name;
    ip.type = p.type;
    ip.doc = p.doc;
    ip.has_range = p.has_range;
    ip.lo = p.lo;
    ip.hi = p.hi;
    ip.role = p.role;
    ip.reflectance_at = p.reflectance_at;
    for (int c = 0; c < 3; ++c) ip.default_value[c] = p.value[c];
    return ip;
}

Lowerer::Env paramEnv(Lowerer& lw, const std::vector<IrParam>& params) {
    Lowerer::Env env;
    for (size_t i = 0; i < params.size(); ++i) {
        Val v;
        v.type = params[i].type;
        for (uint32_t c = 0; c < params[i].lanes(); ++c) {
            Node n;
            n.op = Op::Param;
            n.index = static_cast<uint32_t>(i * 3 + c);
            v.lane[c] = lw.b().add(n);
        }
        env.params.push_back(v);
    }
    return env;
}

void setOutputs(Function& fn, const Val& v, bool rgb) {
    for (uint32_t c = 0; c < (rgb ? 3u : v.lanes()); ++c) fn.outputs.push_back(v.at(c));
}

}  // namespace

std::vector<const Expr*> topLevelLobes(const ModelDecl& model) {
    std::vector<const Expr*> out;
    flattenSum(*model.brdf, &out);
    return out;
}

Function lowerModel(const ModelDecl& model, Precision p) {
    return lowerModelVariant(model, p, nullptr);
}

Function lowerModelVariant(const ModelDecl& model, Precision p, const ModelVariant* variant) {
    Function fn;
    fn.name = model.name;
    fn.kind = Function::Kind::Model;
    fn.doc = model.doc;
    fn.precision = p;
    fn.traits = model.traits;
    for (const ModelParam& mp : model.params) fn.params.push_back(toIr(mp));
    Lowerer lw(fn);
    lw.variant_ = variant;
    Lowerer::Env env = paramEnv(lw, fn.params);
    // The horizon rule first, so that its inputs lead the emitted function.
    uint32_t nol = lw.input(Input::NoL).lane[0], nov = lw.input(Input::NoV).lane[0];
    uint32_t zero = lw.b().constant(0.0);
    fn.guard = lw.b().op(Op::And, lw.b().op(Op::Gt, nol, zero), lw.b().op(Op::Gt, nov, zero));
    for (const Let& l : model.lets) {
        Val v = lw.expr(*l.value, env);
        lw.nameVal(l.name, v);
        env.lets.push_back(v);
    }
    Val brdf;
    if (!variant || variant->dropped.empty()) {
        brdf = lw.expr(*model.brdf, env);
    } else {
        // The kept lobes summed left to right, as the `+` chain sums them; none kept: 0.
        bool any = false;
        for (const Expr* lobe : topLevelLobes(model)) {
            bool drop = false;
            for (const Expr* d : variant->dropped) drop |= d == lobe;
            if (drop) continue;
            Val v = lw.expr(*lobe, env);
            brdf = any ? lw.lanewise(brdf, v, Op::Add) : v;
            any = true;
        }
        if (!any) brdf = lw.broadcastConst(0);
    }
    setOutputs(fn, brdf, true);
    return fn;
}

Function lowerMaterial(const MaterialDecl& material, Precision p) {
    return lowerMaterialVariant(material, p, nullptr);
}

Function lowerMaterialVariant(const MaterialDecl& material, Precision p,
                              const ModelVariant* variant) {
    Function fn = lowerModelVariant(*material.resolved, p, variant);
    std::vector<double> values(fn.params.size() * 3, 0.0);
    for (size_t i = 0; i < fn.params.size(); ++i)
        for (int c = 0; c < 3; ++c) values[i * 3 + c] = fn.params[i].default_value[c];
    for (const MaterialArg& a : material.args)
        for (int c = 0; c < 3; ++c) values[a.param * 3 + c] = a.evaluated[c];
    Function out = specializeParams(fn, values);
    out.name = material.name;
    out.kind = Function::Kind::Material;
    out.model = material.resolved->name;
    out.doc = material.doc.empty()
                  ? "Material: model " + material.resolved->name + " with baked parameters."
                  : material.doc;
    return out;
}

namespace {

// A term's function shell: name, kind, traits and parameters (each with the middle of its range
// as the default for probing the term alone).
Function termShell(const TermDecl& term, Precision p, bool vis) {
    Function fn;
    fn.name = vis ? term.name + "_vis" : term.name;
    fn.kind = vis ? Function::Kind::TermVis : Function::Kind::Term;
    fn.doc = term.doc;
    fn.precision = p;
    fn.term_kind = termKindName(term.kind);
    fn.traits = term.traits;
    for (const TermParam& tp : term.params) {
        IrParam ip;
        ip.name = tp.name;
        ip.type = tp.type;
        ip.has_range = tp.has_range;
        ip.lo = tp.lo;
        ip.hi = tp.hi;
        ip.role = tp.role;
        ip.reflectance_at = tp.reflectance_at;
        // A default for probing the term alone: the middle of its range (or 0.5).
        for (double& d : ip.default_value) d = tp.has_range ? 0.5 * (tp.lo + tp.hi) : 0.5;
        fn.params.push_back(ip);
    }
    return fn;
}

}  // namespace

Function lowerAlbedo(const TermDecl& term, Precision p) {
    if (!term.traits.albedo) throw std::invalid_argument(term.name + " has no @albedo");
    Function fn = termShell(term, p, false);
    fn.name = term.name + "_albedo";
    Lowerer lw(fn);
    Lowerer::Env env = paramEnv(lw, fn.params);
    lw.b().origin = term.name;
    setOutputs(fn, lw.expr(*term.traits.albedo, env), false);
    return fn;
}

Function lowerGltfField(const ModelDecl& model, size_t field, Precision p) {
    const Traits::Gltf& g = model.traits.gltf.at(field);
    Function fn;
    fn.name = model.name + "_gltf";
    fn.kind = Function::Kind::Model;
    fn.precision = p;
    for (const ModelParam& mp : model.params) fn.params.push_back(toIr(mp));
    Lowerer lw(fn);
    Lowerer::Env env = paramEnv(lw, fn.params);
    setOutputs(fn, lw.expr(*g.value, env), false);
    return fn;
}

Function lowerTerm(const TermDecl& term, Precision p, bool vis) {
    Function fn = termShell(term, p, vis);
    Lowerer lw(fn);
    Lowerer::Env env = paramEnv(lw, fn.params);
    lw.b().origin = term.name;
    lw.noteOrigin(term);
    auto [ret, v] = lw.body(term, env, vis);
    setOutputs(fn, vis ? v : ret, false);
    return fn;
}

}  // namespace facet
