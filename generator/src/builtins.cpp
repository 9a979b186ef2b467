#include "facet/builtins.h"

#include "facet/program.h"

namespace facet {

namespace {
const Builtin kBuiltins[] = {
    {"sqrt", BuiltinKind::Sqrt, 1},
    {"exp", BuiltinKind::Exp, 1},
    {"exp2", BuiltinKind::Exp2, 1},
    {"log", BuiltinKind::Log, 1},
    {"log2", BuiltinKind::Log2, 1},
    {"erf", BuiltinKind::Erf, 1},
    {"abs", BuiltinKind::Abs, 1},
    {"saturate", BuiltinKind::Saturate, 1},
    {"pow", BuiltinKind::Pow, 2},
    {"min", BuiltinKind::Min, 2},
    {"max", BuiltinKind::Max, 2},
    {"clamp", BuiltinKind::Clamp, 3},
    {"mix", BuiltinKind::Mix, 3},
    {"select", BuiltinKind::Select, 3},
    {"dot", BuiltinKind::Dot, 2},
    {"cross", BuiltinKind::Cross, 2},
    {"normalize", BuiltinKind::Normalize, 1},
    {"length", BuiltinKind::Length, 1},
};
}  // namespace

const Builtin* builtins() {
    return kBuiltins;
}
size_t builtinCount() {
    return sizeof kBuiltins / sizeof kBuiltins[0];
}

const Builtin* builtinByName(const std::string& name) {
    for (const Builtin& b : kBuiltins)
        if (name == b.name) return &b;
    return nullptr;
}

int inputByName(const std::string& name) {
    for (int i = 0; i < static_cast<int>(Input::Count); ++i)
        if (name == inputName(static_cast<Input>(i))) return i;
    return -1;
}

}  // namespace facet
