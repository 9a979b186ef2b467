#include "facet/parser.h"

#include <cmath>

#include "facet/lexer.h"

namespace facet {

const char* typeName(Type t) {
    switch (t) {
        case Type::Float:
            return "float";
        case Type::Rgb:
            return "rgb";
        case Type::Bool:
            return "bool";
        case Type::Error:
            return "<error>";
    }
    return "?";
}

const char* termKindName(TermKind k) {
    switch (k) {
        case TermKind::D:
            return "D";
        case TermKind::G:
            return "G";
        case TermKind::F:
            return "F";
        case TermKind::Diffuse:
            return "diffuse";
        case TermKind::Specular:
            return "specular";
    }
    return "?";
}

namespace {

// Expression nesting deeper than this is rejected (keeps recursion bounded for any input).
constexpr int kMaxDepth = 200;

class Parser {
  public:
    explicit Parser(const SourceFile& f) : toks_(lex(f)) { module_.file = &f; }

    /// Parses the whole file. A syntax error in one declaration does not end the parse: the
    /// parser records it, skips to the next line that starts with a declaration (or an
    /// annotation or doc comment) and goes on, so a file's independent mistakes are reported
    /// together (up to kMaxErrors), then thrown as one CompileError.
    Module run() {
        std::vector<CompileError> errors;
        for (;;) {
            const size_t at = pos_;
            try {
                if (!declaration()) break;
            } catch (const CompileError& e) {
                errors.push_back(e);
                if (errors.size() >= kMaxErrors) break;
                resync(at);
            }
        }
        if (!errors.empty()) throw CompileError(errors);
        return std::move(module_);
    }

  private:
    static constexpr size_t kMaxErrors = 20;

    /// After an error in the declaration that began at token `from`: from the token where the
    /// error was found (at least one past `from`), the first that begins a line with `import`,
    /// `term`, `model`, `material`, `scene`, an annotation or a doc comment (or the end).
    void resync(size_t from) {
        if (pos_ <= from) {  // no progress: step over the token the declaration began with
            pos_ = from;
            next();
        }
        for (;;) {
            const Token& t = peek();
            if (t.kind == Tok::End) return;
            const bool starts =
                t.loc.col == 1 && (t.kind == Tok::At || t.kind == Tok::DocComment ||
                                   (t.kind == Tok::Ident &&
                                    (t.text == "import" || t.text == "term" || t.text == "model" ||
                                     t.text == "material" || t.text == "scene")));
            if (starts) return;
            next();
        }
    }

    /// One top-level declaration (with its doc comment and annotations); false at the end.
    bool declaration() {
        std::string doc = docs();
        std::vector<Annotation> notes = annotations();  // after the doc comment
        const Token& t = peek();
        if (!notes.empty() && !isWord("term") && !isWord("model"))
            throw CompileError(notes.front().loc,
                               "an annotation stands before a 'term', a 'model', a term's "
                               "parameter or a model's 'param', not before " +
                                   describe(t));
        if (t.kind == Tok::End) {
            if (!doc.empty())
                throw CompileError(t.loc, "doc comment is not followed by a declaration");
            return false;
        }
        if (isWord("import")) {
            if (!doc.empty()) throw CompileError(t.loc, "a doc comment cannot document an import");
            next();
            const Token& s = expect(Tok::String, "a quoted file path after 'import'");
            module_.imports.push_back({s.text, s.loc});
        } else if (isWord("term")) {
            module_.terms.push_back(term(doc));
            module_.terms.back()->annotations = std::move(notes);
        } else if (isWord("model")) {
            module_.models.push_back(model(doc));
            module_.models.back()->annotations = std::move(notes);
        } else if (isWord("material")) {
            module_.materials.push_back(material(doc));
        } else if (isWord("scene")) {
            module_.scenes.push_back(scene(doc));
        } else {
            throw CompileError(
                t.loc,
                "expected 'import', 'term', 'model', 'material' or 'scene', found " + describe(t));
        }
        return true;
    }

    /// The source text from `from` up to (not including) `to`, both in this file, with each run
    /// of whitespace as one space and none at the ends.
    std::string sourceBetween(const Loc& from, const Loc& to) const {
        const SourceFile& f = *module_.file;
        auto offset = [&](const Loc& l) {
            return l.line >= 1 && l.line <= f.line_starts.size()
                       ? std::min(f.text.size(), f.line_starts[l.line - 1] + l.col - 1)
                       : f.text.size();
        };
        const size_t a = offset(from), b = std::max(a, offset(to));
        std::string out;
        for (size_t i = a; i < b; ++i) {
            const char c = f.text[i];
            const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r';
            if (!space)
                out += c;
            else if (!out.empty() && out.back() != ' ')
                out += ' ';
        }
        while (!out.empty() && out.back() == ' ') out.pop_back();
        return out;
    }

    const Token& peek(size_t ahead = 0) const {
        size_t i = pos_ + ahead;
        return i < toks_.size() ? toks_[i] : toks_.back();
    }
    const Token& next() {
        const Token& t = peek();
        if (pos_ < toks_.size() - 1) ++pos_;
        return t;
    }
    bool isWord(const char* w, size_t ahead = 0) const {
        const Token& t = peek(ahead);
        return t.kind == Tok::Ident && t.text == w;
    }
    static std::string describe(const Token& t) {
        switch (t.kind) {
            case Tok::Ident:
                return "'" + t.text + "'";
            case Tok::Number:
                return "number '" + t.text + "'";
            case Tok::String:
                return "string \"" + t.text + "\"";
            case Tok::DocComment:
                return "a doc comment";
            case Tok::End:
                return "end of file";
            default:
                return tokName(t.kind);
        }
    }
    static TraitArg stringArg(const Token& t) {
        TraitArg arg;
        arg.kind = TraitArg::Kind::String;
        arg.loc = t.loc;
        arg.text = t.text;
        return arg;
    }
    const Token& expect(Tok k, const std::string& what) {
        const Token& t = peek();
        if (t.kind != k) throw CompileError(t.loc, "expected " + what + ", found " + describe(t));
        return next();
    }
    void expectWord(const char* w, const std::string& what) {
        if (!isWord(w))
            throw CompileError(peek().loc, "expected " + what + ", found " + describe(peek()));
        next();
    }
    const Token& name(const std::string& what) {
        const Token& t = peek();
        if (t.kind != Tok::Ident)
            throw CompileError(t.loc, "expected " + what + ", found " + describe(t));
        static const char* reserved[] = {"import", "term", "model",  "material", "scene",
                                         "param",  "let",  "return", "vis",      "brdf",
                                         "in",     "true", "false"};
        for (const char* r : reserved)
            if (t.text == r)
                throw CompileError(t.loc, "expected " + what + ", found keyword '" + t.text + "'");
        return next();
    }
    std::string docs() {
        std::string doc;
        while (peek().kind == Tok::DocComment) {
            if (!doc.empty()) doc += "\n";
            doc += next().text;
        }
        return doc;
    }
    void noDoc(const std::string& doc, const Loc& at) {
        if (!doc.empty())
            throw CompileError(
                at, "a doc comment cannot stand here: it documents a declaration or a param");
    }

    // `@name` or `@name(arg, ...)`, repeated; each arg a name, a (signed) number or a string.
    std::vector<Annotation> annotations() {
        std::vector<Annotation> out;
        while (peek().kind == Tok::At) {
            Loc at = next().loc;
            const Token& n = peek();
            if (n.kind != Tok::Ident)
                throw CompileError(n.loc,
                                   "expected an annotation's name after '@', found " + describe(n));
            next();
            Annotation a{n.text, at, {}, nullptr, {}};
            const bool gltf = a.name == "gltf";
            if ((a.name == "albedo" || gltf) && peek().kind == Tok::LParen) {
                next();
                if (gltf) {  // `@gltf("field", EXPR, "note")`: the field first
                    a.args.push_back(stringArg(expect(Tok::String,
                                                      "a glTF field's name (a string) after "
                                                      "'@gltf('")));
                    expect(Tok::Comma,
                           "',' and the field's value after the field of "
                           "'@gltf(...)'");
                }
                const Loc from = peek().loc;
                a.expr = std::shared_ptr<Expr>(expr().release());
                a.expr_text = sourceBetween(from, peek().loc);
                if (peek().kind == Tok::Comma) {  // the convention, in words
                    next();
                    a.args.push_back(stringArg(expect(
                        Tok::String, "a string after the expression of '@" + a.name + "(...)'")));
                }
                expect(Tok::RParen, "')' after the expression of '@" + a.name + "(...)'");
            } else if (peek().kind == Tok::LParen) {
                next();
                while (peek().kind != Tok::RParen) {
                    const Token& v = peek();
                    TraitArg arg;
                    arg.loc = v.loc;
                    if (v.kind == Tok::Ident) {
                        arg.text = next().text;
                        if (peek().kind == Tok::Assign) {  // name = number (a setting)
                            next();
                            arg.kind = TraitArg::Kind::Number;
                            arg.number = signedNumber("a number after '='");
                        }
                    } else if (v.kind == Tok::String) {
                        arg.kind = TraitArg::Kind::String;
                        arg.text = next().text;
                    } else if (v.kind == Tok::Number || v.kind == Tok::Minus) {
                        arg.kind = TraitArg::Kind::Number;
                        arg.number = signedNumber("a number");
                    } else {
                        throw CompileError(v.loc, "expected a name, a number or a string in '@" +
                                                      a.name + "(...)', found " + describe(v));
                    }
                    a.args.push_back(arg);
                    if (peek().kind == Tok::Comma) {
                        next();
                        continue;
                    }
                    if (peek().kind != Tok::RParen)
                        throw CompileError(peek().loc, "expected ',' or ')' in '@" + a.name +
                                                           "(...)', found " + describe(peek()));
                }
                next();
            }
            out.push_back(std::move(a));
        }
        return out;
    }

    Type type() {
        const Token& t = peek();
        if (t.kind == Tok::Ident) {
            if (t.text == "float") return next(), Type::Float;
            if (t.text == "rgb" || t.text == "vec3") return next(), Type::Rgb;
            if (t.text == "bool") return next(), Type::Bool;
        }
        throw CompileError(t.loc,
                           "expected a type ('float', 'rgb' or 'bool'), found " + describe(t));
    }

    std::unique_ptr<TermDecl> term(const std::string& doc) {
        next();  // term
        auto d = std::make_unique<TermDecl>();
        d->doc = doc;
        const Token& k = peek();
        if (k.kind != Tok::Ident)
            throw CompileError(
                k.loc, "expected a term kind ('D', 'G', 'F', 'diffuse' or 'specular'), found " +
                           describe(k));
        if (k.text == "D")
            d->kind = TermKind::D;
        else if (k.text == "G")
            d->kind = TermKind::G;
        else if (k.text == "F")
            d->kind = TermKind::F;
        else if (k.text == "diffuse")
            d->kind = TermKind::Diffuse;
        else if (k.text == "specular")
            d->kind = TermKind::Specular;
        else
            throw CompileError(
                k.loc, "expected a term kind ('D', 'G', 'F', 'diffuse' or 'specular'), found " +
                           describe(k));
        next();
        const Token& n = name("the term's name");
        d->name = n.text;
        d->loc = n.loc;
        if (peek().kind == Tok::LParen) {
            next();
            if (peek().kind != Tok::RParen) {
                for (;;) {
                    std::vector<Annotation> notes = annotations();
                    const Token& p = name("a parameter name");
                    expect(Tok::Colon, "':' and the parameter's type");
                    TermParam tp;
                    tp.name = p.text;
                    tp.loc = p.loc;
                    tp.type = type();
                    tp.annotations = std::move(notes);
                    if (isWord("in")) {
                        next();
                        Loc at = expect(Tok::LBracket, "'[' to open the range").loc;
                        tp.has_range = true;
                        tp.lo = signedNumber("the range's lower bound (a number)");
                        expect(Tok::Comma, "',' between the range's bounds");
                        tp.hi = signedNumber("the range's upper bound (a number)");
                        expect(Tok::RBracket, "']' to close the range");
                        if (!(tp.lo <= tp.hi))
                            throw CompileError(
                                at, "empty range: the lower bound is above the upper bound");
                        if (tp.type == Type::Bool)
                            throw CompileError(at, "a bool parameter has no range");
                    }
                    d->params.push_back(tp);
                    if (peek().kind == Tok::Comma) {
                        next();
                        continue;
                    }
                    break;
                }
            }
            expect(Tok::RParen, "',' or ')' after a parameter");
        }
        expect(Tok::LBrace, "'{' to open the term's body");
        for (;;) {
            noDoc(docs(), peek().loc);
            if (isWord("let")) {
                d->lets.push_back(let());
            } else if (isWord("return")) {
                if (d->ret) throw CompileError(peek().loc, "a term has one 'return'");
                next();
                d->ret = expr();
            } else if (isWord("vis")) {
                Loc at = next().loc;
                if (d->kind != TermKind::G)
                    throw CompileError(at, std::string("only G terms have a 'vis' form, this is ") +
                                               (d->kind == TermKind::F ? "an " : "a ") +
                                               termKindName(d->kind) + " term");
                if (!d->ret) throw CompileError(at, "expected 'return' before 'vis'");
                if (d->vis) throw CompileError(at, "a term has one 'vis'");
                d->vis = expr();
            } else if (peek().kind == Tok::RBrace) {
                if (!d->ret)
                    throw CompileError(peek().loc, "expected 'return' in term '" + d->name + "'");
                next();
                break;
            } else {
                throw CompileError(peek().loc, "expected 'let', 'return', 'vis' or '}', found " +
                                                   describe(peek()));
            }
        }
        return d;
    }

    Let let() {
        next();  // let
        const Token& n = name("a name after 'let'");
        Let l{n.text, n.loc, nullptr};
        expect(Tok::Assign, "'=' after the name");
        l.value = expr();
        return l;
    }

    double signedNumber(const std::string& what) {
        bool neg = false;
        if (peek().kind == Tok::Minus) {
            next();
            neg = true;
        }
        double v = expect(Tok::Number, what).number;
        return neg ? -v : v;
    }

    std::unique_ptr<ModelDecl> model(const std::string& doc) {
        next();  // model
        auto m = std::make_unique<ModelDecl>();
        m->doc = doc;
        const Token& n = name("the model's name");
        m->name = n.text;
        m->loc = n.loc;
        expect(Tok::LBrace, "'{' to open the model's body");
        for (;;) {
            std::string pdoc = docs();
            std::vector<Annotation> notes = annotations();
            if (!notes.empty() && !isWord("param"))
                throw CompileError(notes.front().loc,
                                   "an annotation in a model stands before a 'param', not before " +
                                       describe(peek()));
            if (isWord("param")) {
                next();
                ModelParam p;
                p.doc = pdoc;
                p.annotations = std::move(notes);
                const Token& pn = name("a parameter name");
                p.name = pn.text;
                p.loc = pn.loc;
                expect(Tok::Colon, "':' and the parameter's type");
                p.type = type();
                if (isWord("in")) {
                    next();
                    p.range_loc = expect(Tok::LBracket, "'[' to open the range").loc;
                    p.has_range = true;
                    p.lo = signedNumber("the range's lower bound (a number)");
                    expect(Tok::Comma, "',' between the range's bounds");
                    p.hi = signedNumber("the range's upper bound (a number)");
                    expect(Tok::RBracket, "']' to close the range");
                    if (!(p.lo <= p.hi))
                        throw CompileError(p.range_loc,
                                           "empty range: the lower bound is above the upper bound");
                }
                expect(Tok::Assign, "'=' and the parameter's default value");
                p.default_value = expr();
                m->params.push_back(std::move(p));
                continue;
            }
            noDoc(pdoc, peek().loc);
            if (isWord("let")) {
                m->lets.push_back(let());
            } else if (isWord("brdf")) {
                Loc at = next().loc;
                if (m->brdf) throw CompileError(at, "a model has one 'brdf'");
                expect(Tok::Assign, "'=' after 'brdf'");
                m->brdf_loc = at;
                m->brdf = expr();
            } else if (peek().kind == Tok::RBrace) {
                if (!m->brdf)
                    throw CompileError(peek().loc,
                                       "expected 'brdf = ...' in model '" + m->name + "'");
                next();
                break;
            } else {
                throw CompileError(peek().loc, "expected 'param', 'let', 'brdf' or '}', found " +
                                                   describe(peek()));
            }
        }
        return m;
    }

    std::unique_ptr<MaterialDecl> material(const std::string& doc) {
        next();
        auto m = std::make_unique<MaterialDecl>();
        m->doc = doc;
        const Token& n = name("the material's name");
        m->name = n.text;
        m->loc = n.loc;
        expect(Tok::Assign, "'=' and a model");
        const Token& mn = name("a model name");
        m->model = mn.text;
        m->model_loc = mn.loc;
        expect(Tok::LParen, "'(' and the parameter values");
        if (peek().kind != Tok::RParen) {
            for (;;) {
                const Token& a = name("a parameter name");
                expect(Tok::Assign, "'=' after the parameter name");
                m->args.push_back({a.text, a.loc, expr(), {0, 0, 0}, -1});
                if (peek().kind == Tok::Comma) {
                    next();
                    continue;
                }
                break;
            }
        }
        expect(Tok::RParen, "',' or ')' after a value");
        return m;
    }

    std::unique_ptr<SceneDecl> scene(const std::string& doc) {
        next();
        auto s = std::make_unique<SceneDecl>();
        s->doc = doc;
        const Token& n = name("the scene's name");
        s->name = n.text;
        s->loc = n.loc;
        expect(Tok::LBrace, "'{' to open the scene's body");
        bool domain_seen = false;
        for (;;) {
            noDoc(docs(), peek().loc);
            if (peek().kind == Tok::RBrace) {
                next();
                break;
            }
            if (isWord("materials")) {
                Loc at = next().loc;
                if (!s->materials.empty()) throw CompileError(at, "'materials' is given twice");
                expect(Tok::Assign, "'=' after 'materials'");
                expect(Tok::LBracket, "'[' to open the list of materials");
                if (peek().kind != Tok::RBracket) {
                    for (;;) {
                        const Token& m = name("a material name");
                        s->materials.push_back({m.text, m.loc});
                        if (peek().kind == Tok::Comma) {
                            next();
                            continue;
                        }
                        break;
                    }
                }
                expect(Tok::RBracket, "',' or ']' after a material");
            } else if (isWord("tolerance")) {
                Loc at = next().loc;
                if (s->has_tolerance) throw CompileError(at, "'tolerance' is given twice");
                expect(Tok::Assign, "'=' after 'tolerance'");
                s->tolerance_loc = peek().loc;
                s->tolerance = signedNumber("a number for the tolerance");
                s->has_tolerance = true;
                if (!(s->tolerance > 0))
                    throw CompileError(s->tolerance_loc, "the tolerance must be a positive number");
            } else if (isWord("floor")) {
                Loc at = next().loc;
                if (s->has_floor) throw CompileError(at, "'floor' is given twice");
                expect(Tok::Assign, "'=' after 'floor'");
                s->floor_loc = peek().loc;
                s->floor = signedNumber("a number for the floor");
                s->has_floor = true;
                if (!(s->floor > 0) || !std::isfinite(s->floor))
                    throw CompileError(s->floor_loc, "the floor must be a positive number");
            } else if (isWord("domain")) {
                Loc at = next().loc;
                if (domain_seen) throw CompileError(at, "'domain' is given twice");
                domain_seen = true;
                sceneDomain(*s);
            } else if (isWord("targets")) {
                Loc at = next().loc;
                if (!s->targets.empty()) throw CompileError(at, "'targets' is given twice");
                expect(Tok::Assign, "'=' after 'targets'");
                expect(Tok::LBracket, "'[' to open the list of targets");
                for (;;) {
                    // Target names may hold '-' (cpp-double): one name is Ident ('-' Ident)*.
                    const Token& t = expect(Tok::Ident, "a target name");
                    std::string text = t.text;
                    while (peek().kind == Tok::Minus && peek(1).kind == Tok::Ident) {
                        next();
                        text += "-" + next().text;
                    }
                    s->targets.push_back({text, t.loc});
                    if (peek().kind == Tok::Comma) {
                        next();
                        continue;
                    }
                    break;
                }
                expect(Tok::RBracket, "',' or ']' after a target");
            } else {
                throw CompileError(peek().loc,
                                   "expected 'materials', 'tolerance', 'floor', 'domain', "
                                   "'targets' or '}', found " +
                                       describe(peek()));
            }
        }
        return s;
    }

    /// `domain { NoV >= c  NoL >= c  name in [lo, hi] ... }` (docs/SCENES.md).
    void sceneDomain(SceneDecl& s) {
        expect(Tok::LBrace, "'{' to open the scene's domain");
        bool nov = false, nol = false;
        for (;;) {
            if (peek().kind == Tok::RBrace) {
                next();
                break;
            }
            if (isWord("NoV") || isWord("NoL")) {
                const Token& w = next();
                const bool is_v = w.text == "NoV";
                if (is_v ? nov : nol)
                    throw CompileError(w.loc, "'" + w.text + "' is bounded twice in the domain");
                (is_v ? nov : nol) = true;
                expect(Tok::GreaterEq, "'>=' after '" + w.text + "' (a least cosine)");
                Loc at = peek().loc;
                double c = signedNumber("a cosine in [0, 1)");
                if (!(c >= 0 && c < 1))
                    throw CompileError(at, "the least " + w.text +
                                               " must lie in [0, 1) (a cosine; 1 leaves no "
                                               "direction), found " +
                                               describe(toks_[pos_ - 1]));
                (is_v ? s.min_nov : s.min_nol) = c;
                (is_v ? s.min_nov_loc : s.min_nol_loc) = at;
                continue;
            }
            const Token& n = name(
                "'NoV >= c', 'NoL >= c', a parameter range 'name in [lo, hi]' "
                "or '}' in the domain");
            for (const SceneRange& r : s.ranges)
                if (r.name == n.text)
                    throw CompileError(n.loc, "'" + n.text + "' is narrowed twice in the domain");
            SceneRange r;
            r.name = n.text;
            r.loc = n.loc;
            expectWord("in", "'in [lo, hi]' after the parameter '" + n.text + "'");
            expect(Tok::LBracket, "'[' to open the range");
            r.lo = signedNumber("the range's lower end");
            expect(Tok::Comma, "',' between the range's ends");
            Loc hi_at = peek().loc;
            r.hi = signedNumber("the range's upper end");
            expect(Tok::RBracket, "']' to close the range");
            if (!(r.lo <= r.hi))
                throw CompileError(hi_at, "the range's upper end is below its lower end");
            s.ranges.push_back(r);
        }
    }

    // ---- expressions -------------------------------------------------------------------
    ExprPtr mk(Expr::Kind k, Loc l) { return std::make_unique<Expr>(k, l); }

    struct DepthGuard {
        Parser& p;
        explicit DepthGuard(Parser& pp, const Loc& at) : p(pp) {
            if (++p.depth_ > kMaxDepth)
                throw CompileError(at, "expression nested too deeply (more than 200 levels)");
        }
        ~DepthGuard() { --p.depth_; }
    };
    // A chain `a + b + c ...` or `x.r.r ...` is built left-deep: each operator is one more level
    // of the tree (the checker, lowering and the emitters recurse on it), counted here until the
    // chain is complete.
    struct ChainGuard {
        Parser& p;
        int levels = 0;
        explicit ChainGuard(Parser& pp) : p(pp) {}
        void add(const Loc& at, const char* what) {
            ++levels;
            if (++p.depth_ > kMaxDepth) throw CompileError(at, what);
        }
        ~ChainGuard() { p.depth_ -= levels; }
    };

    ExprPtr expr() {
        DepthGuard g(*this, peek().loc);
        ExprPtr c = binary(0);
        if (peek().kind == Tok::Question) {
            auto e = mk(Expr::Kind::Ternary, next().loc);
            e->args.push_back(std::move(c));
            e->args.push_back(expr());
            expect(Tok::Colon, "':' in a conditional 'c ? a : b'");
            e->args.push_back(expr());
            return e;
        }
        return c;
    }

    static int precedence(Tok t) {
        switch (t) {
            case Tok::OrOr:
                return 1;
            case Tok::AndAnd:
                return 2;
            case Tok::EqEq:
            case Tok::NotEq:
                return 3;
            case Tok::Less:
            case Tok::LessEq:
            case Tok::Greater:
            case Tok::GreaterEq:
                return 4;
            case Tok::Plus:
            case Tok::Minus:
                return 5;
            case Tok::Star:
            case Tok::Slash:
                return 6;
            default:
                return -1;
        }
    }

    ExprPtr binary(int min_prec) {
        ExprPtr lhs = unary();
        ChainGuard chain(*this);
        for (;;) {
            int p = precedence(peek().kind);
            if (p < 0 || p < min_prec) break;
            chain.add(peek().loc,
                      "expression nested too deeply (more than 200 levels): split it with 'let'");
            const Token& op = next();
            auto e = mk(Expr::Kind::Binary, op.loc);
            e->name = op.text;
            e->args.push_back(std::move(lhs));
            e->args.push_back(binary(p + 1));
            lhs = std::move(e);
        }
        return lhs;
    }

    // Each level of nesting counts once: expr() for parentheses, arguments and '?', unary() for
    // each prefix operator.
    ExprPtr unary() {
        if (peek().kind == Tok::Minus || peek().kind == Tok::Bang) {
            DepthGuard g(*this, peek().loc);
            const Token& op = next();
            auto e = mk(Expr::Kind::Unary, op.loc);
            e->name = op.text;
            e->args.push_back(unary());
            return e;
        }
        if (peek().kind == Tok::Plus) {
            DepthGuard g(*this, peek().loc);
            next();
            return unary();
        }
        return postfix();
    }

    ExprPtr postfix() {
        ExprPtr e = primary();
        ChainGuard chain(*this);
        while (peek().kind == Tok::Dot) {
            chain.add(peek().loc, "expression nested too deeply (more than 200 levels)");
            Loc at = next().loc;
            const Token& c =
                expect(Tok::Ident, "a channel ('r', 'g', 'b' or 'x', 'y', 'z') after '.'");
            auto m = mk(Expr::Kind::Member, at);
            m->name = c.text;
            m->args.push_back(std::move(e));
            e = std::move(m);
        }
        return e;
    }

    ExprPtr primary() {
        const Token& t = peek();
        switch (t.kind) {
            case Tok::Number: {
                auto e = mk(Expr::Kind::Number, t.loc);
                e->number = t.number;
                next();
                return e;
            }
            case Tok::Ident: {
                if (t.text == "true" || t.text == "false") {
                    auto e = mk(Expr::Kind::Bool, t.loc);
                    e->boolean = t.text == "true";
                    next();
                    return e;
                }
                const Token& n = name("an expression");
                if (peek().kind == Tok::LParen) {
                    auto e = mk(Expr::Kind::Call, n.loc);
                    e->name = n.text;
                    next();
                    if (peek().kind != Tok::RParen) {
                        for (;;) {
                            e->args.push_back(expr());
                            if (peek().kind == Tok::Comma) {
                                next();
                                continue;
                            }
                            break;
                        }
                    }
                    expect(Tok::RParen, "',' or ')' after an argument");
                    return e;
                }
                auto e = mk(Expr::Kind::Name, n.loc);
                e->name = n.text;
                return e;
            }
            case Tok::LParen: {
                Loc at = next().loc;
                ExprPtr first = expr();
                if (peek().kind == Tok::Comma) {
                    auto e = mk(Expr::Kind::Tuple, at);
                    e->args.push_back(std::move(first));
                    while (peek().kind == Tok::Comma) {
                        next();
                        e->args.push_back(expr());
                    }
                    expect(Tok::RParen, "')' to close the rgb value");
                    if (e->args.size() != 3)
                        throw CompileError(at, "an rgb value has 3 components, found " +
                                                   std::to_string(e->args.size()));
                    return e;
                }
                expect(Tok::RParen, "')'");
                return first;
            }
            default:
                throw CompileError(t.loc, "expected an expression, found " + describe(t));
        }
    }

    std::vector<Token> toks_;
    size_t pos_ = 0;
    int depth_ = 0;
    Module module_;
};

}  // namespace

Module parse(const SourceFile& file) {
    return Parser(file).run();
}

}  // namespace facet
