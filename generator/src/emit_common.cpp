#include "emit_common.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "facet/program.h"
#include "facet/target.h"

namespace facet {

std::string floatLiteral(double v, Precision p, const char* f32_suffix) {
    char buf[64];
    for (int prec = 1; prec <= 17; ++prec) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        bool same = p == Precision::F32 ? std::strtof(buf, nullptr) == static_cast<float>(v)
                                        : std::strtod(buf, nullptr) == v;
        if (same) break;
    }
    std::string s = buf;
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    if (s.find('e') != std::string::npos && s.find('.') == std::string::npos) {
        size_t e = s.find('e');
        s.insert(e, ".0");
    }
    if (p == Precision::F32) s += f32_suffix;
    if (v < 0 || (v == 0 && std::signbit(v))) s = "(" + s + ")";
    return s;
}

Namer::Namer(const std::vector<std::string>& taken) : used_(taken) {}

std::string Namer::sanitize(const std::string& s) {
    std::string out;
    for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
    // Double underscores and a leading underscore are reserved in C++, "gl_" in GLSL.
    std::string collapsed;
    for (char c : out)
        if (!(c == '_' && !collapsed.empty() && collapsed.back() == '_')) collapsed += c;
    while (!collapsed.empty() && collapsed.front() == '_') collapsed.erase(0, 1);
    while (!collapsed.empty() && collapsed.back() == '_') collapsed.pop_back();
    if (collapsed.empty() || std::isdigit(static_cast<unsigned char>(collapsed[0])))
        collapsed = "v_" + collapsed;
    if (collapsed.compare(0, 3, "gl_") == 0 || collapsed.compare(0, 6, "facet_") == 0)
        collapsed = "u_" + collapsed;
    for (const Target& t : targets())
        for (const std::string& r : t.reserved)
            if (collapsed == r) return collapsed + "_v";
    return collapsed;
}

std::string Namer::unique(const std::string& wanted) {
    std::string base = sanitize(wanted), name = base;
    for (int k = 2;; ++k) {
        bool clash = false;
        for (const std::string& u : used_)
            if (u == name) clash = true;
        if (!clash) break;
        name = base + "_" + std::to_string(k);
    }
    used_.push_back(name);
    return name;
}

BodyPrinter::BodyPrinter(const Function& fn, const Syntax& syn,
                         const std::vector<std::string>& taken)
    : fn_(fn),
      syn_(syn),
      namer_(taken),
      uses_(fn.nodes.size(), 0),
      names_(fn.nodes.size()),
      temp_(fn.nodes.size(), false),
      done_(fn.nodes.size(), false) {
    for (const Node& n : fn.nodes)
        for (uint32_t o : {n.a, n.b, n.c})
            if (o != kNone) ++uses_[o];
    for (uint32_t o : fn.outputs) ++uses_[o];
    if (fn.guard != kNone) ++uses_[fn.guard];
    for (size_t i = 0; i < fn.nodes.size(); ++i) {
        const Node& n = fn.nodes[i];
        bool leaf = n.op == Op::Const || n.op == Op::Param || n.op == Op::Input;
        temp_[i] = !leaf && (!n.name.empty() || uses_[i] > 1);
    }
}

std::string BodyPrinter::statements(const std::vector<uint32_t>& roots) {
    // Everything the roots reach, in node order (operands precede users).
    std::vector<bool> need(fn_.nodes.size(), false);
    for (uint32_t r : roots)
        if (r != kNone) need[r] = true;
    for (size_t i = fn_.nodes.size(); i-- > 0;) {
        if (!need[i] || done_[i]) continue;
        const Node& n = fn_.nodes[i];
        for (uint32_t o : {n.a, n.b, n.c})
            if (o != kNone) need[o] = true;
    }
    std::string out;
    for (size_t i = 0; i < fn_.nodes.size(); ++i) {
        if (!need[i] || done_[i] || !temp_[i]) continue;
        const Node& n = fn_.nodes[i];
        if (n.origin != last_origin_) {
            last_origin_ = n.origin;
            for (const Origin& o : fn_.origins)
                if (o.term == n.origin)
                    out += syn_.indent + "// " + o.kind + " " + o.term +
                           (o.doc.empty() ? "" : ": " + o.doc) + "\n";
            if (n.origin == "microfacet")
                out += syn_.indent + "// microfacet: F * G * D / (4 NoL NoV), or F * Vis * D\n";
            if (n.origin == "geometry")
                out +=
                    syn_.indent + "// geometry: H = normalize(L + V), R = 2 NoL N - L, cosines\n";
            if (n.origin.empty()) out += syn_.indent + "// " + fn_.name + "\n";
        }
        std::string expr = inlineExpr(static_cast<uint32_t>(i));
        std::string name = namer_.unique(n.name.empty() ? "t" + std::to_string(i) : n.name);
        std::string type = n.is_bool ? "bool" : syn_.float_type;
        out += syn_.indent + syn_.spelling->declare(n.is_bool, syn_.float_type) + name + " = " +
               expr + ";\n";
        names_[i] = name;
        done_[i] = true;
    }
    return out;
}

std::string BodyPrinter::ref(uint32_t i) {
    if (done_[i]) return names_[i];
    return inlineExpr(i);
}

static std::string stripParens(const std::string& s) {
    if (s.size() < 2 || s.front() != '(' || s.back() != ')') return s;
    int depth = 0;
    for (size_t k = 0; k < s.size(); ++k) {
        if (s[k] == '(') ++depth;
        if (s[k] == ')') --depth;
        if (depth == 0 && k + 1 < s.size()) return s;
    }
    return s.substr(1, s.size() - 2);
}

std::string BodyPrinter::inlineExpr(uint32_t i) {
    const Node& n = fn_.nodes[i];
    auto r = [&](uint32_t k) { return ref(k); };
    const char* call = syn_.spelling->call[static_cast<int>(n.op)];
    auto fn1 = [&] { return std::string(call) + "(" + stripParens(r(n.a)) + ")"; };
    auto fn2 = [&] {
        return std::string(call) + "(" + stripParens(r(n.a)) + ", " + stripParens(r(n.b)) + ")";
    };
    auto bin = [&](const char* op) { return "(" + r(n.a) + " " + op + " " + r(n.b) + ")"; };
    switch (n.op) {
        case Op::Const:
            if (n.is_bool) return n.value != 0 ? "true" : "false";
            return floatLiteral(n.value, syn_.precision, syn_.spelling->f32_suffix);
        case Op::Param:
            return syn_.param(n.index / 3, n.index % 3);
        case Op::Input:
            return syn_.input(n.index);
        case Op::Add:
            return bin("+");
        case Op::Sub:
            return bin("-");
        case Op::Mul:
            return bin("*");
        case Op::Div:
            return bin("/");
        case Op::Neg:
            return "(-" + r(n.a) + ")";
        case Op::Sqrt:
            return fn1();
        case Op::Exp:
            return fn1();
        case Op::Exp2:
            return fn1();
        case Op::Log:
            return fn1();
        case Op::Log2:
            return fn1();
        case Op::Pow:
            return fn2();
        case Op::Erf:
            return fn1();
        case Op::Abs:
            return fn1();
        case Op::Min:
            return fn2();
        case Op::Max:
            return fn2();
        case Op::Lt:
            return bin("<");
        case Op::Le:
            return bin("<=");
        case Op::Gt:
            return bin(">");
        case Op::Ge:
            return bin(">=");
        case Op::Eq:
            return bin("==");
        case Op::Ne:
            return bin("!=");
        case Op::And:
            return bin("&&");
        case Op::Or:
            return bin("||");
        case Op::Not:
            return "(!" + r(n.a) + ")";
        case Op::Select:
            return "(" + r(n.a) + " ? " + r(n.b) + " : " + r(n.c) + ")";
    }
    return "0";
}

std::string fillTemplate(std::string text,
                         const std::vector<std::pair<std::string, std::string>>& subst) {
    for (const auto& [key, value] : subst) {
        std::string k = "{{" + key + "}}";
        for (size_t pos = text.find(k); pos != std::string::npos;
             pos = text.find(k, pos + value.size()))
            text.replace(pos, k.size(), value);
    }
    return text;
}

std::string indentLines(const std::string& text, const std::string& indent) {
    std::string out;
    size_t b = 0;
    while (b < text.size()) {
        size_t e = text.find('\n', b);
        if (e == std::string::npos) e = text.size();
        std::string line = text.substr(b, e - b);
        out += (line.empty() ? "" : indent + line) + "\n";
        b = e + 1;
    }
    return out;
}

std::string docComment(const std::string& doc, const std::string& indent) {
    if (doc.empty()) return "";
    std::string out;
    size_t b = 0;
    while (b <= doc.size()) {
        size_t e = doc.find('\n', b);
        if (e == std::string::npos) e = doc.size();
        std::string line = doc.substr(b, e - b);
        out += indent + "///" + (line.empty() ? "" : " " + line) + "\n";
        b = e + 1;
    }
    return out;
}

std::string paramDocComment(const IrParam& p, const std::string& indent) {
    std::string extra;
    if (p.has_range) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "Range [%.9g, %.9g]", p.lo, p.hi);
        extra = buf;
    }
    if (p.role != Role::None)
        extra += std::string(extra.empty() ? "" : "; ") + "@role(" +
                 roleText(p.role, p.reflectance_at) + ")";
    if (!extra.empty()) extra += ".";
    std::string doc = p.doc;
    if (!extra.empty()) doc += (doc.empty() ? "" : "\n") + extra;
    return docComment(doc, indent);
}

}  // namespace facet
