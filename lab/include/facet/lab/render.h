// `facet render` as a library: a lit sphere per model or material, shaded on lavapipe (the
// emitted compute shader over one sample record per pixel), by the CPU float variant and by the
// double reference from the same per-pixel inputs, with difference images and statistics.
//
// The scene (docs/PICTURES.md): a unit sphere at the origin, a pinhole camera on +z at
// `camera_distance` looking at the origin, the sphere filling the frame; directional lights (one by
// default). Per pixel the CPU ray-casts the sphere in double and rounds N, L, V, T to float once:
// every backend evaluates the model on that one record. Radiance = f · max(N·L, 0) · E (linear; E
// the light's irradiance at normal incidence), then the tone map: × 2^exposure, clipped to [0, 1],
// encoded with the sRGB transfer function (IEC 61966-2-1), rounded to 8 bits.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "facet/runtime/check.h"

namespace facet::lab {

struct RenderView {
    int size = 256;              // pixels per side (square)
    double camera_distance = 4;  // from the sphere's centre, in radii (> 1)
    /// Directional lights, each the direction toward the light (normalized before use), each
    /// of irradiance `intensity` at normal incidence: the radiance is the sum over them.
    std::vector<std::array<double, 3>> lights = {{1, 1, 2}};
    double intensity = 3.14159265358979323846;  // E: irradiance at normal incidence (W/m²)
    double exposure = 0;                        // stops: radiance × 2^exposure before the clip
};

/// One sample record (N, L, V, T, then the parameters' defaults) per sphere pixel and light
/// (light by light), and where each record's pixel is (index y * size + x); pixels off the
/// sphere have no record.
struct SphereSamples {
    rt::SampleSet samples;
    std::vector<uint32_t> pixel;  // per record
};
/// The sphere's records for `fn` (its parameters at their defaults).
SphereSamples sphereSamples(const Function& fn, const RenderView& view);

/// The tone map of one linear radiance value: clip(x · 2^exposure) to [0, 1], sRGB-encoded,
/// rounded to 8 bits. NaN gives 0.
uint8_t toneMap(double radiance, double exposure);

/// One model's or material's rendering.
struct RenderedImage {
    std::string name, kind, doc;
    bool transcendental = false;
    std::vector<rt::Backend> backends;  // those that ran
    std::vector<rt::PairReport> pairs;  // facet check's judge on the sphere's pixels
    /// Per channel: the largest ulp distance between the two float backends (0 when either
    /// did not run), and the pixels where they differ at all.
    std::array<uint64_t, 3> max_ulp_float{};
    size_t pixels = 0, differing_pixels = 0;
    /// Per backend (Backend order; empty where it did not run): f per record, 3 per record.
    std::vector<double> f[rt::kBackendCount];
    /// The records every backend ran (one per sphere pixel).
    SphereSamples inputs;
    /// Per value (3 per record): the derived bound of |a - b| of the float pair (0: identical
    /// floats required, the model has no transcendental) and of the CPU float variant against
    /// the reference (facet check's tolerances, runtime/src/check/check.cpp).
    std::vector<double> allowed_float, allowed_reference;
    /// Values over their bound: the float pair, the CPU against the reference.
    size_t over_bound_float = 0, over_bound_reference = 0;
    bool pass() const;
};

struct RenderOptions {
    std::vector<std::string> files;  // none: the standard library
    /// Models or materials to render, in this order; none: the file's scenes' materials (in
    /// scene order, each once), else every model and material of the file.
    std::vector<std::string> only;
    std::string out_dir;
    RenderView view;
    bool use_vulkan = true;
    std::string device;
    std::function<void(const std::string&)> progress;
};

struct RenderReport {
    std::vector<RenderedImage> images;
    std::string device;  // the Vulkan device ("" without it)
    double seconds = 0;
    bool pass() const;
};

/// Renders one function of a prepared unit on every backend the checker has.
bool renderFunction(rt::Checker& checker, const rt::UnitCode& code, size_t index,
                    const RenderView& view, RenderedImage* out, std::string* error);

/// The images of one rendering: a backend's sRGB picture, or the difference image of a pair
/// (rt::Backend a, b): black where equal, a ramp by log2 of the ulp distance (float pair) or of
/// the error in units of the reference's float ulp, magenta over the derived bound, cyan where
/// one value is NaN or Inf and the other not. The background is grey. size * size * 3 bytes.
std::vector<uint8_t> backendPicture(const RenderedImage& r, const RenderView& view, rt::Backend b);
/// `b` is the other float backend or the reference; `a` a float backend.
std::vector<uint8_t> differencePicture(const RenderedImage& r, const RenderView& view,
                                       rt::Backend a, rt::Backend b);

/// Loads the files (throws CompileError on an error in them), renders and writes under
/// out_dir, as one set (files.h writeFileSetAtomic): <name>/<backend>.png,
/// <name>/diff_<a>_<b>.png, render.json, index.html (the contact sheet). False with *error
/// when a name is unknown, a backend or an output fails.
bool runRender(const RenderOptions& options, RenderReport* report, std::string* error);

}  // namespace facet::lab
