// Accuracy: each float backend's error against the exact reference (exact.h), beside the error
// the inputs' own rounding forces (kappa · u), per backend and region; an error more than
// k · max(kappa, 1) · u is avoidable (docs/ACCURACY.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "facet/ir.h"
#include "facet/runtime/backend.h"
#include "facet/runtime/exact.h"
#include "facet/runtime/samples.h"
#include "facet_abi.h"

namespace facet::rt {

struct AccuracyOptions {
    bool enabled = true;
    /// The exact reference costs ~20 µs a value and ~20 values a sample (kappa): it runs on a
    /// bounded, deterministic subset: the first `subset` samples of the stream, the worst
    /// samples of the float-vs-reference comparisons, and `near_mirror` samples of the near-
    /// mirror region (nearMirrorSamples).
    size_t subset = 512;
    size_t near_mirror = 256;
    /// An error e (relative to the exact value) is avoidable when e > k · max(kappa, 1) · u,
    /// u = 2^-24: more than k roundings of the inputs' own error (the floor kappa >= 1: one
    /// rounding of the result is always allowed).
    double k = 64;
    /// A check fails on an avoidable error above this relative error: 1e-4 (it was 1 %, the size
    /// of the losses the rewrites removed, then 1e-3 while kelemen's G lost 3.4e-4 at grazing
    /// L ≈ −V). Not issue 9's 1e-5: kappa counts the inputs' rounding, not a driver's library
    /// calls, and lavapipe's pow (168 ulp plus log2's absolute 1.1e-6 times the exponent)
    /// reaches 4.4e-5 in heidrich_seidel_aniso's worst samples (`facet check --count 100000`).
    double fail_above = 1e-4;
    /// The exact reference's arithmetic (exact.h): double-double, MPFR where a sample's value
    /// leaves a pair's range; ExactArithmetic::Mpfr for MPFR throughout (the oracle).
    ExactArithmetic arithmetic = ExactArithmetic::DoubleDouble;
};

/// One float backend over one region of samples ("all": every sample).
struct AccuracyCell {
    Backend backend = Backend::Cpu;
    std::string region;
    size_t values = 0;     // samples × lanes judged (values whose exact result is finite)
    size_t avoidable = 0;  // values with an avoidable error
    size_t failing = 0;    // avoidable and above AccuracyOptions::fail_above
    double max_rel = 0, p99_rel = 0;  // relative error against the exact (Intended) value
    double max_kappa_u = 0;           // the largest finite kappa · u among the values
    /// The largest relative error over the values whose inputs allow float accuracy, kappa · u
    /// <= 1e-6 (issue 9's goal: within 1e-5 there): what evaluation lost, not the inputs.
    double max_rel_conditioned = 0;
    double max_avoidable = 0;  // the largest relative error among the avoidable values
    /// A value and its sample's record.
    struct Worst {
        size_t sample = 0;
        int channel = 0;
        double got = 0, exact = 0, as_given = 0, rel = 0, kappa_u = 0;
        std::vector<float> inputs;
    };
    /// The value with the largest error over its allowance (e / (k · max(kappa, 1) · u)).
    Worst worst;
    /// The value of max_rel_conditioned (its sample's record empty if no value had kappa · u
    /// <= 1e-6): where the goal's measure is worst.
    Worst worst_conditioned;
};

struct AccuracyReport {
    bool ran = false;
    size_t samples = 0;  // the subset's size
    double seconds = 0;  // the exact reference's time
    double k = 64, fail_above = 1e-4;
    ExactArithmetic arithmetic = ExactArithmetic::DoubleDouble;  // the reference's
    std::vector<AccuracyCell> cells;  // per backend: "all" first, then each region present
    bool fails() const;
    /// The "all" cell of a backend; null if it did not run.
    const AccuracyCell* total(Backend b) const;
};

/// `n` samples near the mirror direction at small widths, deterministic for a seed: parameters
/// with @role(width) log-uniform in [1e-4, 1e-1] (roughness: its square root), the others as
/// sampleParamLane; H tilted from N by up to 3 widths, L and V mirrored about H at up to 80°.
SampleSet nearMirrorSamples(const std::vector<ParamSpec>& params, size_t n, uint64_t seed);

/// Judges each float backend's values (samples × 3, as from a runner) against the exact values
/// of `f64` (the model's F64 lowering) on `samples`; `region_names` names each sample's region.
/// `compiled`: f64 compiled (its CPU library's double batch), for kappa's perturbed values
/// (ExactEvaluator::setCompiledDouble); null: the IR interpreter.
AccuracyReport judgeAccuracy(const Function& f64, const SampleSet& samples,
                             const std::vector<std::string>& region_names,
                             const std::vector<std::pair<Backend, std::vector<double>>>& values,
                             const AccuracyOptions& options, FacetBatchF64 compiled = nullptr);

/// The accuracy table of reports keyed by model (or term) name, in Markdown and JSON: per name,
/// backend and region the max and p99 relative error against the exact value, the largest
/// kappa · u, the avoidable count and the worst sample (its record as floats).
std::string accuracyMarkdown(const std::vector<std::pair<std::string, AccuracyReport>>& reports);
std::string accuracyJson(const std::vector<std::pair<std::string, AccuracyReport>>& reports);

}  // namespace facet::rt
