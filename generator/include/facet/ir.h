// The IR: one typed SSA DAG per generated function, scalar.
//
// rgb values are split into three lanes when the syntax tree is lowered, so every node is a
// float or a bool. A lane-uniform computation (a D or G term) appears once and feeds all three
// channels; every emitter prints the same scalar operations in the same order, which is what
// lets lavapipe and the CPU agree bit for bit. Nodes are stored in topological order: operands
// always precede their users.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "facet/ast.h"

namespace facet {

enum class Op : uint8_t {
    Const,  // value
    Param,  // index = param * 3 + lane
    Input,  // index = vector * 3 + lane, vectors N L V T
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    Sqrt,
    Exp,
    Exp2,
    Log,
    Log2,
    Pow,
    Erf,
    Abs,
    Min,
    Max,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,  // float x float -> bool
    And,
    Or,
    Not,     // bool
    Select,  // a ? b : c
};
const char* opName(Op op);
int opArity(Op op);
bool opIsBool(Op op);  // result is bool
/// exp, exp2, log, log2, pow, erf: the operations each backend computes to its own accuracy
/// (a library call, not an IEEE basic operation), whose errors the bounds read from a table.
bool opIsTranscendental(Op op);

enum class Precision : uint8_t { F32, F64 };

constexpr uint32_t kNone = 0xffffffffu;

struct Node {
    Op op = Op::Const;
    uint32_t a = kNone, b = kNone, c = kNone;
    double value = 0;  // Const (already rounded to float for F32 functions)
    /// Const of an F64 function folded from operations on constants: a bound on the absolute
    /// error of the float value the F32 function folds the same operations to (each step
    /// rounded to float, the operands' own errors propagated). -1 for a literal, whose float
    /// error is its one rounding. The error analysis (runtime/src/judge) reads it.
    double fold_err = -1;
    uint32_t index = 0;    // Param, Input
    std::string name;      // a readable name for the emitted temporary, if any
    std::string origin;    // the term this node came from ("" = the model itself)
    bool is_bool = false;  // set by the Builder: the node's value is a bool
};

/// Geometry vectors the generated functions receive (the rest is derived).
enum class GeomVector : uint8_t { N, L, V, T };
constexpr uint32_t kGeomFloats = 12;

struct IrParam {
    std::string name;
    Type type = Type::Float;
    std::string doc;
    bool has_range = false;
    double lo = 0, hi = 0;
    double default_value[3] = {0, 0, 0};
    Role role = Role::None;  // its declared @role (docs/LANGUAGE.md, "Traits")
    /// A reflectance's cosine: the value is F at LoH = reflectance_at (1: normal incidence,
    /// f0; `@role(reflectance, at = c)`).
    double reflectance_at = 1;
    uint32_t lanes() const { return type == Type::Rgb ? 3 : 1; }
};

/// Which term a block of nodes came from, for comments in the output.
struct Origin {
    std::string term;          // name
    std::string kind;          // "D", "G", ...
    std::string doc;           // first line of the doc comment
    bool unrewritten = false;  // @unrewritten or @unguarded: rewriteForAccuracy leaves its nodes
};

struct Function {
    std::string name;  // model, material or term name
    enum class Kind : uint8_t { Model, Material, Term, TermVis } kind = Kind::Model;
    std::string doc;
    std::string model;  // for a material: its model
    Precision precision = Precision::F32;
    std::vector<IrParam> params;
    std::vector<Node> nodes;
    std::vector<uint32_t> outputs;  // 1 lane (float) or 3 (rgb)
    uint32_t guard = kNone;         // bool node; when false the result is 0 (the horizon rule)
    std::vector<Origin> origins;
    std::string term_kind;  // a term's (or visibility form's) kind: "D", "G", ...; "" otherwise
    Traits traits;          // the declared traits of the term or model
    std::vector<bool> input_used() const;  // which of the 12 geometry floats are read
};

/// Appends nodes; with `cse` it returns an existing identical node instead of a new one,
/// with `fold` it evaluates operations on constants (in the function's precision).
class Builder {
  public:
    Builder(Function& fn, bool cse, bool fold);
    uint32_t add(Node n);
    uint32_t constant(double v);
    uint32_t op(Op o, uint32_t a, uint32_t b = kNone, uint32_t c = kNone);
    Function& fn() { return fn_; }
    std::string origin;  // stamped on new nodes
    std::string name;    // stamped on the next new node only

  private:
    bool tryFold(Node& n);
    Function& fn_;
    bool cse_, fold_;
    std::vector<std::pair<uint64_t, uint32_t>> table_;  // hash -> node (open addressing)
    size_t used_ = 0;
};

/// Rounds a value to the precision (F32: to the nearest float).
double roundTo(Precision p, double v);

/// A readable dump of the IR, one node a line (snapshot tests, --emit-ir).
std::string printIr(const Function& fn);

}  // namespace facet
