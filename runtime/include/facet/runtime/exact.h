// The exact reference: the IR evaluated in multiple precision (GNU MPFR, 128 bits by default),
// with the ops' meanings of facet/semantics_generic.h (the same template evalOp instantiates in
// float and double), and the per-sample condition number that says how much error the inputs'
// own float rounding forces (docs/ACCURACY.md).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "facet/ir.h"
#include "facet/layout.h"
#include "facet_abi.h"

namespace facet::rt {

/// How the record's floats are read.
enum class ExactMode : uint8_t {
    /// The float inputs exactly as stored: a float "unit" vector is unit only to ~6e-8, and the
    /// result is the exact value of the model at those (slightly non-unit) inputs.
    AsGiven,
    /// N, L, V and T are renormalized in multiple precision first: the value the inputs meant.
    /// Every error facet reports against "exact" is against this one.
    Intended,
};

/// The unit roundoff of float, 2^-24: the relative error of rounding a real to float.
inline constexpr double kFloatUnitRoundoff = 0x1p-24;
/// The default working precision in bits (double has 53).
inline constexpr int kExactBits = 128;

/// One record's exact values, per output lane (lanes beyond the function's outputs repeat its
/// last): the value rounded to double, and the componentwise relative condition number of the
/// Intended function over every record float (directions and parameters; bools excluded),
/// kappa = sum_i max_± |f(x_i (1 ± h)) − f(x)| / (|f(x)| h), h = 8 u, u = 2^-24: perturbations
/// of the size of float's own rounding (several components' roundings at once), so kappa · u is
/// the relative error that rounding the intended inputs to float forces on any evaluation (the
/// derivative's kappa where f is smooth; ~1 / (8 u) where a branch flips within the rounding).
/// +Inf where f is 0 but a perturbed f is not. The perturbed values are evaluated in double
/// where double can (a sample whose double value is within 2^-46 of the exact one, nothing
/// near underflow), else in the evaluator's arithmetic: ExactEvaluator::setKappaInDouble.
struct ExactSample {
    double value[3] = {0, 0, 0};
    double as_given[3] = {0, 0, 0};  // the AsGiven value
    double kappa[3] = {0, 0, 0};
};

/// The arithmetic of an ExactEvaluator. Mpfr: GNU MPFR at the given precision (the oracle).
/// DoubleDouble: pairs of doubles, about 106 bits (runtime/src/judge/double_double.h): + - * /
/// sqrt exp log, and exp2 log2 pow from them; erf in MPFR at 128 bits on the pair's value; a
/// sample whose value is not finite or below 2^-900 (where a pair underflows and MPFR does
/// not), or 0 for a reason not exact in every arithmetic (a cancellation, an underflow; a 0
/// below the horizon or from a factor 0 is exact: exact.cpp's Doubt), is evaluated in MPFR
/// instead. Values and kappa agree with MPFR's (doubles within 4 ulps, kappa within 1e-9:
/// Exact.DoubleDoubleAgreesWithMpfrOnEveryStandardModel), and a vouched-for 0 is MPFR's to the
/// bit (Exact.ExactZerosNeedNoMpfr).
enum class ExactArithmetic : uint8_t { Mpfr, DoubleDouble };

/// Evaluates one function (use its F64 lowering: its constants are not rounded to float; a
/// constant such as PI is then exact to double, 1e-16, far below float's rounding). Not thread
/// safe (it reuses its buffers); cheap to construct. About 100 ns per op at 128 bits: a model
/// of 200 ops costs ~20 µs per value and ~30 values per ExactSample.
class ExactEvaluator {
  public:
    explicit ExactEvaluator(const Function& fn, int bits = kExactBits,
                            ExactArithmetic arith = ExactArithmetic::Mpfr);
    ~ExactEvaluator();
    ExactEvaluator(const ExactEvaluator&) = delete;
    ExactEvaluator& operator=(const ExactEvaluator&) = delete;

    const RecordLayout& layout() const;
    /// The exact value of each lane on `record` (layout().floats values), rounded to double.
    void value(const double* record, ExactMode mode, double out[3]);
    void value(const float* record, ExactMode mode, double out[3]);
    /// Value, AsGiven value and kappa.
    ExactSample sample(const float* record);
    ExactSample sample(const double* record);
    /// Whether kappa's perturbed values are taken in double where double can (the default;
    /// about six times faster) or always in the evaluator's own arithmetic (the oracle of the
    /// first: Exact.KappaInDoubleAgreesWithKappaInTheExactArithmetic).
    void setKappaInDouble(bool on);
    /// kappa's perturbed values in double by `batch`, the same function compiled (its CPU
    /// library's double batch over columns of layout().floats), all of a sample's records in one
    /// call, instead of by the IR interpreter; the same doubles where the compiled code is the
    /// function's (the caller's to know: check uses it where the reference's cross-check agreed).
    /// Null: the interpreter (the default).
    void setCompiledDouble(FacetBatchF64 batch);
    /// How many of sample()'s calls a DoubleDouble evaluator left to MPFR (0 for Mpfr's).
    size_t oracleSamples() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The float value of each lane of `fn` (an F32 lowering) on one record by the IR interpreter:
/// the operations the float backends perform, in the same order (evalOp in float), so for a
/// function without transcendentals it is bit for bit the CPU's and lavapipe's result.
void evaluateF32(const Function& fn, const float* record, float out[3]);

}  // namespace facet::rt
