// BRDF lobe plots, as a person reads a BRDF: polar plots of f in the plane of incidence at
// several incidence angles, slices in Rusinkiewicz's half/difference angles (theta_h at fixed
// theta_d and theta_d at fixed theta_h, as BRDF Explorer draws them), and several models
// overlaid at one incidence angle. Values in double, from the energy lab's evaluator (the
// standard library compiled, a user's file interpreted), in the lab's frame: N = z, T = x, the
// plane of incidence is N-T.
#pragma once

#include <string>
#include <vector>

#include "facet/lab/energy.h"

namespace facet::lobes {

using energy::Brdf;
using energy::Library;
using energy::Vec3;

/// The in-plane directions of a polar plot: L at theta_i (degrees) on the -T side, V at
/// theta_o (degrees, signed: positive on the +T side, where the mirror direction of L is).
Vec3 inPlaneLight(double theta_i_deg);
Vec3 inPlaneView(double theta_o_deg);

/// Rusinkiewicz's (1998) half/difference parametrization with phi_h = 0: the half vector
/// H = (sin theta_h, 0, cos theta_h), and L, V the difference direction (theta_d, phi_d) and its
/// opposite about H, rotated from the pole to H. Angles in degrees.
void halfDiffDirections(double theta_h_deg, double theta_d_deg, double phi_d_deg, Vec3* L, Vec3* V);

/// The luminance of f's (r, g, b) by Rec. 709's weights (0.2126, 0.7152, 0.0722): what the
/// plots draw, one number per direction pair.
double luminance(const double* rgb);

/// f's luminance (sr^-1) for each pair (L[i], V[i]); 0 below the horizon (the lab's rule).
std::vector<double> lobeValues(const Library& lib, const Brdf& brdf, const std::vector<Vec3>& L,
                               const std::vector<Vec3>& V);

/// A function of the unit at its defaults (a material's own bound values), as a BRDF.
Brdf brdfOf(const Library& lib, const std::string& name);

struct LobePlotOptions {
    std::string only;  // one function ("" = every model and material of the unit)
    /// Overlays: each a list of model or material names drawn in one polar plot.
    std::vector<std::vector<std::string>> overlays;
    std::vector<double> incidence = {0, 30, 60, 80};    // degrees, one curve each
    double overlay_incidence = 45;                      // degrees
    std::vector<double> theta_d = {0, 20, 40, 60, 80};  // the theta_h slices' theta_d
    std::vector<double> theta_h = {0, 5, 15, 30, 60};   // the theta_d slices' theta_h
};

struct LobePlots {
    std::vector<std::string> files;  // relative to the folder, in writing order
};

/// Writes DIR/<name>.svg (polar), DIR/<name>_theta_h.svg and DIR/<name>_theta_d.svg per model
/// and material, and DIR/overlay_<a>_<b>....svg per overlay. False with *error when an
/// overlay names no function of the unit or a file cannot be written.
bool writeLobePlots(const Library& lib, const LobePlotOptions& options, const std::string& dir,
                    LobePlots* out, std::string* error);

}  // namespace facet::lobes
