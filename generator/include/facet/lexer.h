// Tokens of the description language.
#pragma once

#include <string>
#include <vector>

#include "facet/source.h"

namespace facet {

enum class Tok : uint8_t {
    End,
    Ident,
    Number,
    DocComment,  // `/// text` (text without the slashes)
    LParen,
    RParen,
    LBrace,
    RBrace,
    LBracket,
    RBracket,
    Comma,
    Colon,
    Dot,
    Question,
    Assign,
    Plus,
    Minus,
    Star,
    Slash,
    Bang,
    Less,
    LessEq,
    Greater,
    GreaterEq,
    EqEq,
    NotEq,
    AndAnd,
    OrOr,
    String,
    At,  // `@` before an annotation
};

const char* tokName(Tok t);

struct Token {
    Tok kind;
    Loc loc;
    std::string text;  // identifier, number spelling, string contents, doc text
    double number = 0;
};

/// Splits `file` into tokens; throws CompileError on a stray character, an invalid number, an
/// unterminated comment or string.
std::vector<Token> lex(const SourceFile& file);

}  // namespace facet
