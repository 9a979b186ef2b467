// The built-in functions of the description language and their shared semantics.
#pragma once

#include <cstddef>
#include <string>

namespace facet {

enum class BuiltinKind : uint8_t {
    Sqrt,
    Exp,
    Exp2,
    Log,
    Log2,
    Erf,
    Abs,
    Saturate,  // componentwise, one argument
    Pow,
    Min,
    Max,  // componentwise, two arguments
    Clamp,
    Mix,     // componentwise, three arguments
    Select,  // select(bool, a, b)
    Dot,
    Cross,
    Normalize,
    Length,  // vector functions
};

struct Builtin {
    const char* name;
    BuiltinKind kind;
    size_t arity;
};

/// The table of built-ins, and a lookup by name (nullptr if none).
const Builtin* builtins();
size_t builtinCount();
const Builtin* builtinByName(const std::string& name);

/// The id of a built-in input (program.h's Input) by name, or -1.
int inputByName(const std::string& name);

}  // namespace facet
