// The energy lab: white-furnace directional albedo by deterministic quadrature (with its error
// stated), the seed's normalization factors against the integral, D normalization,
// reciprocity and non-negativity, and the approximation error of every approximate term
// against its physical reference (exact Fresnel, exact Smith Lambda, exact normalization).
// Everything here is double against double; the rounding error of a float variant is reported
// beside the approximation error, never mixed into it.
//
// Frame: N = (0, 0, 1), T = (1, 0, 0), B = cross(N, T) = (0, 1, 0); the view direction V lies
// in the N-T plane, V = (sin theta_v, 0, cos theta_v).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "facet/ir.h"
#include "facet/program.h"

namespace facet::energy {

// ---------------------------------------------------------------------------------------------
// Evaluating functions in double

struct Vec3 {
    double x = 0, y = 0, z = 0;
};

/// The F64 lowering of every function of one unit (terms, G terms' `<name>_vis`, models,
/// materials), each with the standard library's compiled double batch when it has one (the
/// same IR printed as C++; found by name, kind and record size) and the IR interpreter
/// (facet::rt::evaluateF64) otherwise.
class Library {
  public:
    /// The standard library (templates/terms/*.facet).
    static std::unique_ptr<Library> standard();
    /// The user's files of `prog` (unitsOf(prog, false)[unit]) or, with stdlib, the library.
    static std::unique_ptr<Library> fromProgram(std::unique_ptr<Program> prog, bool stdlib,
                                                size_t unit = 0);

    const std::vector<Function>& functions() const { return fns_; }
    /// The checked program the functions were lowered from (their declarations, traits).
    const Program& program() const { return *prog_; }
    /// Null when the unit has no function of that name.
    const Function* find(const std::string& name) const;
    /// The function's record size: 12 geometry floats plus its parameters' lanes.
    static size_t recordSize(const Function& fn);
    /// Evaluates `fn` on `count` records given as columns (recordSize(fn) pointers, each to
    /// `count` doubles); out gets count * 3 values (r, g, b per record). Models apply the
    /// horizon rule; terms return their raw value (a float term repeated in 3 lanes).
    void evaluate(const Function& fn, size_t count, const double* const* columns,
                  double* out) const;
    /// evaluate's values as three columns (out[0..2], `count` each): r, g, b.
    void evaluateColumns(const Function& fn, size_t count, const double* const* columns,
                         double* const out[3]) const;
    /// True if `fn` runs compiled (the standard library's double batch), false if interpreted.
    bool compiled(const Function& fn) const;
    /// Forces the interpreter (to cross-check the compiled path).
    void setInterpretOnly(bool v) { interpret_only_ = v; }

  private:
    std::unique_ptr<Program> prog_;
    std::vector<Function> fns_;
    std::vector<const void*> batch_;  // per function: the compiled FacetBatchF64, or null
    bool interpret_only_ = false;
};

/// Parameter values of one function, lanes flattened in declared order (an rgb parameter has
/// three). defaultsOf gives the declared defaults; setParam sets every lane of one parameter
/// (false if the function has no parameter of that name).
std::vector<double> defaultsOf(const Function& fn);
bool setParam(const Function& fn, std::vector<double>& values, const std::string& name, double v);

/// One factor of a BRDF: a function with its parameter values.
struct Factor {
    const Function* fn = nullptr;
    std::vector<double> params;
};

/// f_r(L, V) = scale * prod(factors) [/ (4 NoL NoV)], and 0 where NoL <= 0 or NoV <= 0 (the
/// horizon rule, applied here to terms as well). A model or a lobe is one factor; a
/// microfacet combination is D * Vis * F, or D * G * F / (4 NoL NoV) where G has no closed
/// visibility form.
struct Brdf {
    std::string name;
    std::vector<Factor> factors;
    bool divide_by_4_nol_nov = false;
    double scale = 1;
};

/// Evaluates `brdf` for count pairs (L[i], V[i]) in the lab's frame; out gets count * 3.
void evaluateBrdf(const Library& lib, const Brdf& brdf, size_t count, const Vec3* L, const Vec3* V,
                  double* out);

/// evaluateBrdf over batches held as columns, for a caller that evaluates one BRDF many times
/// (the quadrature): every factor's record columns are kept from batch to batch, so a batch
/// writes only what changes (L, and V where it does); N, T and the parameters are written once.
/// evaluateBrdf is this class; the values are the same bits.
class BrdfColumns {
  public:
    BrdfColumns(const Library& lib, const Brdf& brdf);
    /// Room for `n` pairs; the columns below hold n values each (L and V zero until written).
    void resize(size_t n);
    size_t size() const { return n_; }
    /// L's and V's components (axis 0, 1, 2: x, y, z), to write before evaluate.
    double* l(int axis) { return geo_[3 + axis].data(); }
    double* v(int axis) { return geo_[6 + axis].data(); }
    /// f_r for the first `count` pairs (count <= size()): out(lane) gets count values.
    void evaluate(size_t count);
    const double* out(int lane) const { return out_[lane].data(); }

  private:
    const Library& lib_;
    const Brdf& brdf_;
    size_t n_ = 0;
    std::vector<std::vector<double>> geo_;                  // the 12 geometry columns
    std::vector<std::vector<std::vector<double>>> params_;  // per factor, a column per lane
    std::vector<std::vector<const double*>> cols_;          // per factor, its record's columns
    std::vector<double> out_[3], tmp_[3];
};

// ---------------------------------------------------------------------------------------------
// Quadrature

/// Where a BRDF's lobe is and how wide it is: the quadrature integrates in polar coordinates
/// around the lobe's centre (in L, or in the half vector h with dw_l = 4 VoH dw_h), on theta
/// panels that grow geometrically (ratio 2) from width/8 away from the peak and toward the
/// ends of the support, broken at the integrand's kinks and where the horizon starts and stops
/// clipping the rings; the arc length has a square-root behaviour there, removed by a
/// quadratic map on the adjacent panel, and no panel is longer than its distance to such a
/// point. Each ring is integrated exactly over its unclipped arc (Gauss-Legendre, split at
/// multiples of pi/2, at `phi_kinks`, and graded toward the horizon at the arc's ends).
struct Lobe {
    enum class Centre;
    Lobe() = default;
    Lobe(Centre c, double w) : centre(c), width(w) {}
    enum class Centre {
        Normal,       // L around N (diffuse lobes)
        Mirror,       // L around the mirror direction of V, 2 NoV N - V (Phong lobes)
        HalfVector,   // h around N (Blinn-Phong, microfacet D)
        TangentCone,  // L around T at the angle pi - angle(V, T) (Heidrich-Seidel strands)
    } centre = Centre::HalfVector;
    double width = 1;  // radians: the lobe's angular scale (1/sqrt(n), alpha, ...)
    /// Kinks of the integrand across rings (a min or max of two smooth expressions), as
    /// cos(phi) on the ring at polar angle theta for view angle theta_v, one value per kink
    /// curve (NaN where the curve does not exist). The rule splits each ring there, and the
    /// theta panels where a curve enters or leaves a ring. Empty: none.
    std::function<std::vector<double>(double theta, double theta_v)> phi_kinks;
};
/// The kink curves of the furnace integrand in half-vector coordinates for a G declaring
/// `@kinks(kind)` (a min, max or clamp): v_cavity (2 NoH NoV = VoH, 2 NoH NoL = VoH,
/// NoL = NoV), min_nol_nov (NoL = NoV), clamped_lambda (NoL where Walter's rational fit of the
/// Beckmann Lambda, clamped at 0, reaches 0, for its `alpha`). Empty for any other kind.
std::function<std::vector<double>(double, double)> halfVectorKinks(const std::string& kind,
                                                                   double alpha = 0);

struct QuadratureOptions {
    int points = 8;           // Gauss-Legendre points per theta panel and per phi sub-arc
    double tolerance = 1e-6;  // the stated quadrature error must stay below this (absolute)
};

/// The directional albedo E(theta_v) = integral of f_r(L, V) NoL dw_l over the upper
/// hemisphere. `error` (may be null) gets the quadrature error estimate |E_2m - E_m|: the same
/// rule with the points doubled in theta and in phi; the value returned is the refined E_2m.
double directionalAlbedo(const Library& lib, const Brdf& brdf, const Lobe& lobe, double theta_v,
                         const QuadratureOptions& q, double* error);

/// integral of D(h) NoH dw_h over the upper hemisphere, with L = V = h (so that H = h).
double integrateD(const Library& lib, const Factor& d, double width, const QuadratureOptions& q,
                  double* error);

// ---------------------------------------------------------------------------------------------
// Energy

enum class Claim {
    Conserves,      // claims E <= 1: asserted
    Approximation,  // approximates a conserving form: reported (gains or loses)
    None,           // no claim (unnormalized lobes, uncoupled sums of lobes): reported
};
const char* claimName(Claim c);

struct EnergyCase {
    std::string name;   // e.g. "ggx + smith_ggx_correlated", "model standard (metal)"
    std::string group;  // "model", "model defaults", "diffuse", "lobe", "microfacet"
    std::string sweep;  // the parameter swept ("n", "alpha", "roughness", "sigma"); "" = none
    std::vector<double> sweep_values;  // one curve each ({0} when there is no sweep)
    Claim claim = Claim::None;
    std::string why;                   // the reason for the claim, or what is known about it
    std::function<Brdf(double)> make;  // the BRDF at one sweep value
    std::function<Lobe(double)> lobe;  // its lobe at that value
};

struct EnergyCurve {
    double sweep_value = 0;
    std::vector<double> E;      // per view angle
    std::vector<double> error;  // quadrature error estimate per view angle
    double max_E = 0, min_E = 0, max_error = 0;
};

struct EnergyResult {
    std::string name, group, sweep, why;
    Claim claim = Claim::None;
    std::vector<double> theta_deg;
    std::vector<EnergyCurve> curves;
    double max_E = 0;  // over all curves and angles
    double max_E_sweep = 0, max_E_theta = 0;
    double min_E = 0;
    double max_error = 0;    // the largest stated quadrature error
    double eps = 0;          // bound used in E <= 1 + eps: 4 x max_error + 1e-12
    bool conserves = false;  // max_E <= 1 + eps
    bool error_ok = false;   // max_error <= tolerance
};

/// Standard view angles: 0 to 85 degrees by 5, then 87 and 89.
std::vector<double> standardThetas();
/// The standard library's cases: every model in a white-furnace configuration (its specular
/// lobe alone with colour 1, or its diffuse lobe with albedo 1) and at its defaults, every
/// diffuse term and lobe term alone, and every D x G combination (F = 1).
std::vector<EnergyCase> standardEnergyCases(const Library& lib);
EnergyResult runEnergyCase(const Library& lib, const EnergyCase& c,
                           const std::vector<double>& theta_deg, const QuadratureOptions& q);
/// runEnergyCase of each case, every integral (a case's sweep value at a view angle) computed
/// alone on whichever core is free: the same results as one case at a time.
std::vector<EnergyResult> runEnergyCases(const Library& lib, const std::vector<EnergyCase>& cases,
                                         const std::vector<double>& theta_deg,
                                         const QuadratureOptions& q);

/// Each term's stated albedo at normal incidence, `@albedo(E0, "convention")` (the seed's
/// normalization factors: Phong's (n + 1)/(2 pi) normalizes the lobe without the cosine,
/// Blinn-Phong's exact factor with the cosine, the approximations (n + k)/(8 pi) against it),
/// against the integral at V = N.
struct NormalizationCheck {
    std::string lobe;        // "phong_normalized", "blinn_phong_normalized_approx k=8", ...
    std::string convention;  // in words
    double n = 0;
    double integral = 0;  // the quadrature value
    double error = 0;     // its stated quadrature error
    double expected = 1;  // the term's @albedo at these parameters
    double max_E = 0;     // max over view angles of E(theta_v) (the lobe away from normal)
};
/// max_E is taken over `theta_deg`.
std::vector<NormalizationCheck> normalizationChecks(
    const Library& lib, const std::vector<double>& exponents, const QuadratureOptions& q,
    const std::vector<double>& theta_deg = standardThetas());

struct DNormalization {
    std::string d, param;
    double value = 0;     // the parameter (alpha or n)
    double integral = 0;  // integral of D NoH dw_h
    double error = 0;
};
std::vector<DNormalization> dNormalizationChecks(const Library& lib, const QuadratureOptions& q);

// ---------------------------------------------------------------------------------------------
// Reciprocity and non-negativity

struct FunctionProperties {
    std::string name;
    std::string kind;              // "model", "material", "term", "term vis"
    size_t samples = 0;            // (L, V, parameter) samples evaluated both ways
    double max_rel_asymmetry = 0;  // max |f(L,V) - f(V,L)| / max(|f(L,V)|, |f(V,L)|, floor)
    bool reciprocal = false;       // max_rel_asymmetry <= 1e-9
    Vec3 worst_l, worst_v;         // where the asymmetry is largest
    size_t negative = 0, nan = 0, inf = 0;  // over all samples and lanes
    double min_value = 0;
};
/// Deterministic samples: L and V on a grid in (cos theta, phi) over the upper hemisphere
/// (cos theta from 1e-3 to 1), each parameter at points of its declared domain (see the .cpp).
std::vector<FunctionProperties> functionProperties(const Library& lib);

// ---------------------------------------------------------------------------------------------
// Physical references

struct ApproximationError {
    std::string approximation;  // e.g. "schlick(f0)"
    std::string reference;      // e.g. "dielectric(ior)"
    std::string domain;         // in words, e.g. "ior = 1.5, LoH in (0, 1]"
    std::string measure;        // "abs F", "abs G", "rel factor"
    size_t samples = 0;
    double max_abs = 0, rms_abs = 0;  // approximation error: double vs double
    double max_rel = 0;               // |approx - ref| / |ref| where |ref| > 1e-6
    std::string worst;                // the input where max_abs occurs
    // Rounding error of the approximation itself: its float variant (the standard library's
    // compiled F32) against its double on the same float inputs; -1 when not measured.
    double rounding_max_abs = -1;
};
/// Metals' complex index n + ik at R, G, B (see references.cpp for the source).
struct Metal {
    const char* name;
    double n[3], k[3];
};
const std::vector<Metal>& metals();
/// Exact Fresnel in double, independent of the library (for checks): unpolarized dielectric
/// (from Snell's law and the Fresnel equations) and conductor (complex arithmetic).
double fresnelDielectricExact(double cos_i, double ior);
double fresnelConductorExact(double cos_i, double n, double k);

/// The approximations of `lib` against their references: `lib`'s own and, for a user's file,
/// those of `refs` (the standard library), so that a user's Schlick is compared with the
/// library's exact dielectric and conductor as the library's Schlick is.
std::vector<ApproximationError> approximationErrors(const Library& lib,
                                                    const Library* refs = nullptr);

// ---------------------------------------------------------------------------------------------
// The whole lab and its report

struct EnergyLabOptions {
    QuadratureOptions quadrature;
    std::vector<double> theta_deg = standardThetas();
    std::vector<double> exponents = {1, 2, 5, 10, 20, 50, 100, 1000, 10000};
    /// Only the energy cases whose name starts with this ("" = all), e.g. `facet lab --model`.
    std::string only;
    /// For a user's file: the standard library, whose exact terms its approximations are
    /// compared with (approximationErrors).
    const Library* references = nullptr;
};
struct EnergyReport {
    std::vector<EnergyResult> energy;
    std::vector<NormalizationCheck> normalization;
    std::vector<DNormalization> d_normalization;
    std::vector<FunctionProperties> properties;
    std::vector<ApproximationError> approximations;
    QuadratureOptions quadrature;
    double seconds = 0;
};
EnergyReport runEnergyLab(const Library& lib, const EnergyLabOptions& opts);

/// Writes DIR/energy.md, DIR/energy.json and DIR/energy/<case>.svg (E(theta) for every
/// normalized lobe and every case with a claim, one curve per sweep value) atomically.
bool writeEnergyReport(const EnergyReport& r, const std::string& dir, std::string* error);

// ---------------------------------------------------------------------------------------------
// SVG charts

struct SvgSeries {
    std::string label;
    std::vector<double> x, y;
};
struct SvgChart {
    std::string title, x_label, y_label;
    std::vector<SvgSeries> series;
    double x_min = 0, x_max = 1;
    bool auto_y = true;
    double y_min = 0, y_max = 1;
    double reference_y = 1;  // a dashed horizontal line (E = 1); NaN for none
    /// A logarithmic y axis (decades labelled 1e-2, 1e-1, ...): values <= 0 are left out, the
    /// automatic range is whole decades.
    bool log_y = false;
};
/// A line chart: axes, ticks and tick labels, axis labels, title, one polyline per series and
/// a legend.
std::string svgLineChart(const SvgChart& c);

}  // namespace facet::energy
