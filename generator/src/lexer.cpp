#include "facet/lexer.h"

#include <cctype>
#include <cstdio>
#include <cstdlib>

namespace facet {

const char* tokName(Tok t) {
    switch (t) {
        case Tok::End:
            return "end of file";
        case Tok::Ident:
            return "a name";
        case Tok::Number:
            return "a number";
        case Tok::DocComment:
            return "a doc comment";
        case Tok::LParen:
            return "'('";
        case Tok::RParen:
            return "')'";
        case Tok::LBrace:
            return "'{'";
        case Tok::RBrace:
            return "'}'";
        case Tok::LBracket:
            return "'['";
        case Tok::RBracket:
            return "']'";
        case Tok::Comma:
            return "','";
        case Tok::Colon:
            return "':'";
        case Tok::Dot:
            return "'.'";
        case Tok::Question:
            return "'?'";
        case Tok::Assign:
            return "'='";
        case Tok::Plus:
            return "'+'";
        case Tok::Minus:
            return "'-'";
        case Tok::Star:
            return "'*'";
        case Tok::Slash:
            return "'/'";
        case Tok::Bang:
            return "'!'";
        case Tok::Less:
            return "'<'";
        case Tok::LessEq:
            return "'<='";
        case Tok::Greater:
            return "'>'";
        case Tok::GreaterEq:
            return "'>='";
        case Tok::EqEq:
            return "'=='";
        case Tok::NotEq:
            return "'!='";
        case Tok::AndAnd:
            return "'&&'";
        case Tok::OrOr:
            return "'||'";
        case Tok::String:
            return "a string";
        case Tok::At:
            return "'@'";
    }
    return "?";
}

namespace {

class Lexer {
  public:
    explicit Lexer(const SourceFile& f) : file_(f), s_(f.text) {}

    std::vector<Token> run() {
        std::vector<Token> out;
        // A UTF-8 byte order mark is skipped; columns of line 1 count from after it.
        if (s_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
        for (;;) {
            skipSpaceAndComments(out);
            Loc loc = here();
            if (pos_ >= s_.size()) {
                out.push_back({Tok::End, loc, "", 0});
                return out;
            }
            char c = s_[pos_];
            if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
                size_t b = pos_;
                while (pos_ < s_.size() &&
                       (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_'))
                    advance();
                out.push_back({Tok::Ident, loc, s_.substr(b, pos_ - b), 0});
            } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                       (c == '.' && pos_ + 1 < s_.size() &&
                        std::isdigit(static_cast<unsigned char>(s_[pos_ + 1])))) {
                out.push_back(number(loc));
            } else if (c == '"') {
                out.push_back(string(loc));
            } else {
                out.push_back(punct(loc));
            }
        }
    }

  private:
    Loc here() const {
        Loc l;
        l.file = &file_;
        l.line = line_;
        l.col = col_;
        return l;
    }
    void advance() {
        if (s_[pos_] == '\n') {
            ++line_;
            col_ = 1;
        } else {
            ++col_;
        }
        ++pos_;
    }
    bool at(const char* lit) const {
        return s_.compare(pos_, std::char_traits<char>::length(lit), lit) == 0;
    }

    void skipSpaceAndComments(std::vector<Token>& out) {
        while (pos_ < s_.size()) {
            char c = s_[pos_];
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ';') {
                advance();
            } else if (at("///") && !at("////")) {
                Loc loc = here();
                for (int i = 0; i < 3; ++i) advance();
                size_t b = pos_;
                while (pos_ < s_.size() && s_[pos_] != '\n') advance();
                std::string text = s_.substr(b, pos_ - b);
                if (!text.empty() && text.back() == '\r') text.pop_back();
                if (!text.empty() && text[0] == ' ') text.erase(0, 1);
                out.push_back({Tok::DocComment, loc, text, 0});
            } else if (at("//")) {
                while (pos_ < s_.size() && s_[pos_] != '\n') advance();
            } else if (at("/*")) {
                Loc loc = here();
                advance();
                advance();
                while (pos_ < s_.size() && !at("*/")) advance();
                if (pos_ >= s_.size())
                    throw CompileError(loc,
                                       "unterminated comment: expected '*/' before end of file");
                advance();
                advance();
            } else {
                return;
            }
        }
    }

    Token number(Loc loc) {
        size_t b = pos_;
        auto digits = [&] {
            size_t n = 0;
            while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) {
                advance();
                ++n;
            }
            return n;
        };
        digits();  // the whole part (may be empty: ".5")
        if (pos_ < s_.size() && s_[pos_] == '.') {
            advance();
            if (digits() == 0) invalid(loc, b, "expected a digit after '.'");
        }
        if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
            advance();
            if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) advance();
            if (digits() == 0) invalid(loc, b, "expected a digit in the exponent");
        }
        if (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                 s_[pos_] == '_' || s_[pos_] == '.'))
            invalid(loc, b, std::string("unexpected '") + s_[pos_] + "' in a number");
        std::string text = s_.substr(b, pos_ - b);
        double v = std::strtod(text.c_str(), nullptr);
        if (!(v <= 1.7976931348623157e308))
            throw CompileError(loc, "invalid number '" + text + "': out of range");
        return {Tok::Number, loc, text, v};
    }

    [[noreturn]] void invalid(Loc loc, size_t b, const std::string& why) {
        size_t e = pos_;
        while (e < s_.size() &&
               (std::isalnum(static_cast<unsigned char>(s_[e])) || s_[e] == '.' || s_[e] == '_'))
            ++e;
        throw CompileError(loc, "invalid number '" + s_.substr(b, e - b) + "': " + why);
    }

    Token string(Loc loc) {
        advance();
        size_t b = pos_;
        while (pos_ < s_.size() && s_[pos_] != '"' && s_[pos_] != '\n') advance();
        if (pos_ >= s_.size() || s_[pos_] != '"')
            throw CompileError(loc, "unterminated string: expected '\"' before end of line");
        std::string text = s_.substr(b, pos_ - b);
        advance();
        return {Tok::String, loc, text, 0};
    }

    Token punct(Loc loc) {
        struct P {
            const char* s;
            Tok t;
        };
        static const P two[] = {{"<=", Tok::LessEq}, {">=", Tok::GreaterEq}, {"==", Tok::EqEq},
                                {"!=", Tok::NotEq},  {"&&", Tok::AndAnd},    {"||", Tok::OrOr}};
        for (const P& p : two)
            if (at(p.s)) {
                advance();
                advance();
                return {p.t, loc, p.s, 0};
            }
        static const P one[] = {{"(", Tok::LParen},   {")", Tok::RParen},   {"{", Tok::LBrace},
                                {"}", Tok::RBrace},   {"[", Tok::LBracket}, {"]", Tok::RBracket},
                                {",", Tok::Comma},    {":", Tok::Colon},    {".", Tok::Dot},
                                {"?", Tok::Question}, {"=", Tok::Assign},   {"+", Tok::Plus},
                                {"-", Tok::Minus},    {"*", Tok::Star},     {"/", Tok::Slash},
                                {"!", Tok::Bang},     {"<", Tok::Less},     {">", Tok::Greater}, {"@", Tok::At}};
        for (const P& p : one)
            if (at(p.s)) {
                advance();
                return {p.t, loc, p.s, 0};
            }
        unsigned char c = static_cast<unsigned char>(s_[pos_]);
        if (c == '^')
            throw CompileError(loc,
                               "stray character '^': there is no power operator, write pow(x, y)");
        if (c == '&' || c == '|')
            throw CompileError(loc, std::string("stray character '") + char(c) + "': expected '" +
                                        char(c) + char(c) + "'");
        char buf[64];
        if (c >= 0x21 && c < 0x7f)
            std::snprintf(buf, sizeof buf, "stray character '%c'", c);
        else
            std::snprintf(buf, sizeof buf, "stray character (byte 0x%02x)", c);
        throw CompileError(loc, std::string(buf) + ": expected a name, a number or an operator");
    }

    const SourceFile& file_;
    const std::string& s_;
    size_t pos_ = 0;
    uint32_t line_ = 1, col_ = 1;
};

}  // namespace

std::vector<Token> lex(const SourceFile& file) {
    return Lexer(file).run();
}

}  // namespace facet
