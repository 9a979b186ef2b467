#include "facet/lab/render.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "facet/driver.h"
#include "facet/escape.h"
#include "facet/files.h"
#include "facet/lab/stability.h"
#include "facet/program.h"
#include "facet/suggest.h"

namespace facet::lab {

namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

void normalize3(double v[3]) {
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; ++i) v[i] /= l;
}

// The sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
double srgbEncode(double x) {
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
}

constexpr uint8_t kBackground[3] = {64, 64, 64};

// The ramp of a difference: t in [0, 1] from dark red through orange and yellow to white.
void ramp(double t, uint8_t* px) {
    t = std::clamp(t, 0.0, 1.0);
    const double r = std::min(1.0, 0.25 + 2.25 * t), g = std::clamp(2.0 * t - 0.35, 0.0, 1.0),
                 b = std::clamp(3.0 * t - 2.0, 0.0, 1.0);
    px[0] = static_cast<uint8_t>(std::lround(255 * r));
    px[1] = static_cast<uint8_t>(std::lround(255 * g));
    px[2] = static_cast<uint8_t>(std::lround(255 * b));
}

}  // namespace

SphereSamples sphereSamples(const Function& fn, const RenderView& view) {
    SphereSamples out;
    const std::vector<rt::ParamSpec> params = rt::paramSpecs(fn);
    const RecordLayout layout = RecordLayout::of(fn);
    out.samples.stride = layout.floats;
    out.samples.columns = rt::sampleColumns(params);
    const double d = view.camera_distance;
    // The silhouette's half angle is asin(1 / d); the frame leaves 8 % around it.
    const double half = std::tan(std::asin(1 / d) * 1.08);
    const int n = view.size;
    std::vector<float> rec(layout.floats, 0.0f);
    for (size_t p = 0; p < params.size(); ++p)
        for (uint32_t l = 0; l < params[p].lanes(); ++l)
            rec[layout.offset[p] + l] = static_cast<float>(params[p].default_value[l]);
    for (const std::array<double, 3>& lv : view.lights) {
        double light[3] = {lv[0], lv[1], lv[2]};
        normalize3(light);
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                // The ray through the pixel's centre, from the camera at (0, 0, d) toward -z.
                double dir[3] = {((x + 0.5) / n * 2 - 1) * half, (1 - (y + 0.5) / n * 2) * half,
                                 -1};
                normalize3(dir);
                const double b = d * dir[2];  // o · dir
                const double disc = b * b - (d * d - 1);
                if (disc < 0) continue;
                const double s = -b - std::sqrt(disc);
                double nrm[3] = {s * dir[0], s * dir[1], d + s * dir[2]};
                normalize3(nrm);
                // Strands around the vertical axis (brushed along latitudes): T = y × N.
                double t[3] = {nrm[2], 0, -nrm[0]};
                if (t[0] == 0 && t[2] == 0)
                    t[0] = 1;
                else
                    normalize3(t);
                for (int i = 0; i < 3; ++i) {
                    rec[RecordLayout::kN + i] = static_cast<float>(nrm[i]);
                    rec[RecordLayout::kL + i] = static_cast<float>(light[i]);
                    rec[RecordLayout::kV + i] = static_cast<float>(-dir[i]);
                    rec[RecordLayout::kT + i] = static_cast<float>(t[i]);
                }
                out.samples.data.insert(out.samples.data.end(), rec.begin(), rec.end());
                out.samples.region.push_back(static_cast<uint8_t>(rt::Region::User));
                out.pixel.push_back(static_cast<uint32_t>(y * n + x));
            }
    }
    return out;
}

uint8_t toneMap(double radiance, double exposure) {
    if (!(radiance > 0)) return 0;  // NaN and negatives too
    const double x = std::min(1.0, radiance * std::exp2(exposure));
    return static_cast<uint8_t>(std::lround(255 * srgbEncode(x)));
}

bool RenderedImage::pass() const {
    for (const rt::PairReport& p : pairs)
        if (!p.pass()) return false;
    return true;
}

bool RenderReport::pass() const {
    for (const RenderedImage& i : images)
        if (!i.pass()) return false;
    return true;
}

bool renderFunction(rt::Checker& checker, const rt::UnitCode& code, size_t index,
                    const RenderView& view, RenderedImage* out, std::string* error) {
    const Function& fn = code.f32[index];
    const Function& ref = code.f64[index];
    out->name = fn.name;
    out->kind = fn.kind == Function::Kind::Model ? "model" : "material";
    out->doc = fn.doc;
    out->transcendental = rt::usesTranscendentals(fn);
    out->inputs = sphereSamples(fn, view);
    const rt::SampleSet& s = out->inputs.samples;
    const size_t n = s.count();
    out->pixels = n;
    for (const rt::BackendInfo& b : rt::kBackends) {
        if (!checker.available(b.id)) continue;
        if (!checker.eval(code, index, s, b.id, &out->f[static_cast<size_t>(b.id)], error))
            return false;
        out->backends.push_back(b.id);
    }
    // facet check's tolerances on these records: the float backends' running error bounds.
    std::vector<const rt::UlpTable*> tables;
    std::vector<int> table_of(rt::kBackendCount, -1);
    for (rt::Backend b : out->backends)
        if (rt::backendInfo(b).is_float) {
            table_of[static_cast<size_t>(b)] = static_cast<int>(tables.size());
            tables.push_back(&rt::backendUlps(b));
        }
    rt::BoundsBatch bb;
    const RecordLayout ref_layout = RecordLayout::of(ref);
    if (FacetBoundsFn compiled = code.bounds.find(ref))
        rt::evaluateBoundsBatch(compiled, s.data.data(), s.stride, n, tables, &bb, 0,
                                rt::usesTranscendentals(ref));
    else
        rt::interpretBoundsBatch(ref, s.data.data(), s.stride, n, tables, &bb, &ref_layout);
    std::vector<uint8_t> unstable(n * 3);
    for (const rt::CheckPair& p : rt::checkPairs(out->backends)) {
        const bool to_ref = !rt::backendInfo(p.b).is_float;
        std::vector<double> allowed(n * 3);
        rt::pairTolerances(bb, n, static_cast<size_t>(table_of[static_cast<size_t>(p.a)]),
                           to_ref ? -1 : table_of[static_cast<size_t>(p.b)], out->transcendental,
                           allowed.data(), unstable.data());
        const std::vector<double>& a = out->f[static_cast<size_t>(p.a)];
        const std::vector<double>& b = out->f[static_cast<size_t>(p.b)];
        const std::string words =
            to_ref ? "2 x the float backend's first-order running error bound"
            : out->transcendental
                ? "sum of both targets' doubled running error bounds (transcendentals differ)"
                : "0 ulp: only + - * / sqrt, select, min, max, all exactly rounded on both";
        // Only the float pair's own branch flags: exact pairs have none (check.cpp).
        const bool exact_pair = !to_ref && !out->transcendental;
        out->pairs.push_back(
            rt::comparePair(p.a, p.b, a, b, allowed, words, exact_pair ? nullptr : &unstable));
        if (!to_ref) {
            for (size_t i = 0; i < n; ++i) {
                bool differs = false;
                for (int c = 0; c < 3; ++c) {
                    const uint64_t u = rt::ulpDistance(static_cast<float>(a[i * 3 + c]),
                                                       static_cast<float>(b[i * 3 + c]));
                    differs = differs || u != 0;
                    if (u != UINT64_MAX) out->max_ulp_float[c] = std::max(out->max_ulp_float[c], u);
                }
                out->differing_pixels += differs;
            }
            out->allowed_float = std::move(allowed);
            out->over_bound_float = out->pairs.back().over_tolerance;
        } else if (p.a == rt::Backend::Cpu) {
            out->allowed_reference = std::move(allowed);
            out->over_bound_reference = out->pairs.back().over_tolerance;
        }
    }
    return true;
}

std::vector<uint8_t> backendPicture(const RenderedImage& r, const RenderView& view, rt::Backend b) {
    const size_t np = static_cast<size_t>(view.size) * static_cast<size_t>(view.size);
    std::vector<uint8_t> rgb(np * 3);
    for (size_t p = 0; p < np; ++p) std::copy(kBackground, kBackground + 3, &rgb[p * 3]);
    const std::vector<double>& f = r.f[static_cast<size_t>(b)];
    const rt::SampleSet& s = r.inputs.samples;
    std::vector<double> radiance(np * 3, 0.0);
    std::vector<uint8_t> on(np, 0);
    for (size_t i = 0; i < s.count() && i * 3 < f.size(); ++i) {
        const float* rec = s.record(i);
        // N·L in double from the float record: the same factor for every backend.
        double nol = 0;
        for (int k = 0; k < 3; ++k)
            nol += static_cast<double>(rec[RecordLayout::kN + k]) * rec[RecordLayout::kL + k];
        nol = std::max(nol, 0.0);
        const uint32_t p = r.inputs.pixel[i];
        on[p] = 1;
        for (int c = 0; c < 3; ++c) radiance[p * 3 + c] += f[i * 3 + c] * nol * view.intensity;
    }
    for (size_t p = 0; p < np; ++p)
        if (on[p])
            for (int c = 0; c < 3; ++c)
                rgb[p * 3 + c] = toneMap(radiance[p * 3 + c], view.exposure);
    return rgb;
}

std::vector<uint8_t> differencePicture(const RenderedImage& r, const RenderView& view,
                                       rt::Backend a, rt::Backend b) {
    const size_t np = static_cast<size_t>(view.size) * static_cast<size_t>(view.size);
    std::vector<uint8_t> rgb(np * 3);
    for (size_t p = 0; p < np; ++p) std::copy(kBackground, kBackground + 3, &rgb[p * 3]);
    const std::vector<double>& fa = r.f[static_cast<size_t>(a)];
    const std::vector<double>& fb = r.f[static_cast<size_t>(b)];
    const bool to_ref = !rt::backendInfo(b).is_float;
    const std::vector<double>& allowed = to_ref ? r.allowed_reference : r.allowed_float;
    const size_t n = r.inputs.samples.count();
    if (fa.size() < n * 3 || fb.size() < n * 3) return rgb;
    // Per pixel, the worst over its records (one per light).
    std::vector<double> worst(np, -1);  // in ulps; -1: no record
    std::vector<uint8_t> over(np, 0), nonfinite(np, 0);
    for (size_t i = 0; i < n; ++i) {
        const uint32_t p = r.inputs.pixel[i];
        worst[p] = std::max(worst[p], 0.0);
        for (int c = 0; c < 3; ++c) {
            const double x = fa[i * 3 + c], y = fb[i * 3 + c];
            if (std::isfinite(x) != std::isfinite(y)) {
                nonfinite[p] = 1;
                continue;
            }
            if (!std::isfinite(x)) continue;
            const double ulps = to_ref ? std::fabs(x - y) / rt::ulpOf(static_cast<float>(y))
                                       : static_cast<double>(rt::ulpDistance(
                                             static_cast<float>(x), static_cast<float>(y)));
            worst[p] = std::max(worst[p], ulps);
            const double al = allowed.size() > i * 3 + c ? allowed[i * 3 + c] : 0;
            over[p] |=
                al == 0 ? static_cast<float>(x) != static_cast<float>(y) : std::fabs(x - y) > al;
        }
    }
    for (size_t p = 0; p < np; ++p) {
        uint8_t* px = &rgb[p * 3];
        if (worst[p] < 0) continue;
        if (nonfinite[p]) {
            px[0] = 0, px[1] = 255, px[2] = 255;
        } else if (over[p]) {
            px[0] = 255, px[1] = 0, px[2] = 255;
        } else if (worst[p] == 0) {
            px[0] = px[1] = px[2] = 0;
        } else {
            // 1 ulp at the bottom of the ramp, 2^24 ulps (the float's whole mantissa) at the top.
            ramp(std::log2(1 + worst[p]) / 24, px);
        }
    }
    return rgb;
}

namespace {

std::string pairJsonKey(const rt::PairReport& p) {
    return p.key();
}

nlohmann::json imageJson(const RenderedImage& r) {
    nlohmann::json j;
    j["name"] = r.name;
    j["kind"] = r.kind;
    j["transcendental"] = r.transcendental;
    j["pixels"] = r.pixels;
    j["float_pair"] = {{"max_ulp_per_channel", r.max_ulp_float},
                       {"differing_pixels", r.differing_pixels}};
    for (const rt::PairReport& p : r.pairs)
        j["pairs"][pairJsonKey(p)] = {{"max_ulp", p.max_ulp},
                                      {"p99_ulp", p.p99_ulp},
                                      {"max_rel", p.max_rel},
                                      {"over_tolerance", p.over_tolerance},
                                      {"nonfinite_mismatch", p.nonfinite_mismatch},
                                      {"tolerance", p.tolerance},
                                      {"pass", p.pass()}};
    j["pass"] = r.pass();
    return j;
}

std::string statsLine(const RenderedImage& r) {
    std::ostringstream o;
    const rt::PairReport* fp = nullptr;
    for (const rt::PairReport& p : r.pairs)
        if (rt::backendInfo(p.b).is_float) fp = &p;
    if (fp)
        o << "vk–cpu max ulp r/g/b " << r.max_ulp_float[0] << "/" << r.max_ulp_float[1] << "/"
          << r.max_ulp_float[2] << ", " << r.differing_pixels << " of " << r.pixels
          << " pixels differ, " << fp->over_tolerance << " values over the bound";
    for (const rt::PairReport& p : r.pairs)
        if (!rt::backendInfo(p.b).is_float) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "%s%s–ref max rel %.3g, %zu over the bound",
                          o.tellp() > 0 ? "; " : "", rt::backendInfo(p.a).label, p.max_rel,
                          p.over_tolerance);
            o << buf;
        }
    return o.str();
}

}  // namespace

bool runRender(const RenderOptions& o, RenderReport* report, std::string* error) {
    auto say = [&](const std::string& line) {
        if (o.progress) o.progress(line);
    };
    const RenderView& view = o.view;
    if (view.size < 1 || view.size > 4096) return *error = "--size must be 1 to 4096", false;
    if (!(view.camera_distance > 1) || !std::isfinite(view.camera_distance))
        return *error = "--camera-distance must be a finite number above 1 (sphere radii)", false;
    if (view.lights.empty() || view.lights.size() > 16) return *error = "1 to 16 lights", false;
    nlohmann::json lights = nlohmann::json::array();
    std::string light_words;
    for (const std::array<double, 3>& l : view.lights) {
        const double ll = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
        if (!(ll > 0) || !std::isfinite(ll))
            return *error = "--light needs a nonzero finite direction", false;
        lights.push_back({l[0] / ll, l[1] / ll, l[2] / ll});
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s(%.3g, %.3g, %.3g)", light_words.empty() ? "" : ", ",
                      l[0] / ll, l[1] / ll, l[2] / ll);
        light_words += buf;
    }
    if (!std::isfinite(view.intensity) || view.intensity < 0)
        return *error = "--intensity must be a finite number >= 0", false;
    if (!std::isfinite(view.exposure) || std::fabs(view.exposure) > 64)
        return *error = "--exposure must be a number of stops within [-64, 64]", false;
    const double t0 = now();
    auto prog = loadProgram(o.files);
    const bool stdlib = o.files.empty();
    std::vector<Unit> units = unitsOf(*prog, stdlib);

    // What to render: the names asked for, else the file's scenes' materials, else everything.
    std::vector<std::string> names = o.only;
    if (names.empty() && !stdlib)
        for (const SceneDecl* sc : prog->scene_order) {
            for (const auto& [m, loc] : sc->materials)
                if (std::find(names.begin(), names.end(), m) == names.end()) names.push_back(m);
        }
    rt::UnitCode code;
    if (!rt::prepareUnits(units, stdlib, "", &code, error)) return false;
    std::vector<size_t> indices;
    if (names.empty()) {
        for (size_t i = 0; i < code.f32.size(); ++i) indices.push_back(i);
    } else {
        std::vector<std::string> known;
        for (const Function& f : code.f32) known.push_back(f.name);
        for (const std::string& name : names) {
            auto it = std::find(known.begin(), known.end(), name);
            if (it == known.end())
                return *error = "no model or material '" + name + "'" +
                                (stdlib ? " in the standard library" : " in " + o.files[0]) +
                                didYouMean(name, known),
                       false;
            indices.push_back(static_cast<size_t>(it - known.begin()));
        }
    }
    rt::CheckOptions copts;
    copts.use_vulkan = o.use_vulkan;
    copts.vulkan.device = o.device;
    copts.accuracy.enabled = false;
    auto checker = rt::Checker::create(copts, error);
    if (!checker) {
        *error += "\n(run with --no-vulkan to render on the CPU variants alone)";
        return false;
    }
    *report = RenderReport{};
    if (checker->vulkan()) report->device = checker->vulkan()->device().name;

    std::vector<FileContents> files;
    nlohmann::json j;
    j["view"] = {
        {"size", view.size},
        {"camera_distance", view.camera_distance},
        {"lights", lights},
        {"intensity", view.intensity},
        {"exposure", view.exposure},
        {"tone_map",
         "radiance = sum over lights of f * max(N.L, 0) * intensity; x 2^exposure, clipped to "
         "[0, 1], sRGB transfer function, 8 bits"}};
    j["device"] = report->device;
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>facet "
            "render</title>\n<style>body{font-family:sans-serif;background:#222;color:#ddd;"
            "margin:1em}table{border-collapse:collapse}td,th{padding:4px;vertical-align:top;"
            "text-align:center}td.c{text-align:left;max-width:22em;font-size:90%}img{width:"
         << std::min(view.size, 160)
         << "px;image-rendering:pixelated}.fail{color:#f66}</style></head><body>\n"
            "<h1>facet render</h1>\n<p>A unit sphere, camera at distance "
         << view.camera_distance << ", directional lights toward " << light_words
         << ", E = " << view.intensity << ", exposure " << view.exposure
         << " EV. Radiance Σ f·max(N·L, 0)·E, × 2<sup>EV</sup>, clipped to [0, 1], sRGB. "
            "Difference images: black = "
            "identical, dark red to white = log<sub>2</sub> of the ulp distance (1 to "
            "2<sup>24</sup>), magenta = over the derived bound, cyan = NaN/Inf in one only. "
            "Device: "
         << xmlEscape(report->device.empty() ? "none (--no-vulkan)" : report->device)
         << ".</p>\n<table>\n<tr><th>material</th>";
    for (const rt::BackendInfo& b : rt::kBackends)
        if (checker->available(b.id)) html << "<th>" << b.name << "</th>";
    if (checker->available(rt::Backend::Vulkan)) html << "<th>vulkan − cpu</th>";
    html << "<th>cpu − reference</th></tr>\n";
    for (size_t idx : indices) {
        RenderedImage r;
        if (!renderFunction(*checker, code, idx, view, &r, error)) return false;
        try {
            html << "<tr><td class=\"c\"><b>" << xmlEscape(r.name) << "</b> (" << r.kind << ")<br>"
                 << xmlEscape(r.doc) << "<br><span" << (r.pass() ? "" : " class=\"fail\"") << ">"
                 << xmlEscape(statsLine(r)) << "</span></td>";
            for (rt::Backend b : r.backends) {
                const std::string path = r.name + "/" + rt::backendName(b) + ".png";
                files.push_back(
                    {path, rt::encodePng(view.size, view.size, backendPicture(r, view, b))});
                html << "<td><img src=\"" << xmlEscape(path) << "\" alt=\"" << xmlEscape(r.name)
                     << " on " << rt::backendName(b) << "\"></td>";
            }
            for (const rt::PairReport& p : r.pairs) {
                if (p.a == rt::Backend::Vulkan && p.b == rt::Backend::Reference) continue;
                const std::string path = r.name + "/diff_" + p.key() + ".png";
                files.push_back({path, rt::encodePng(view.size, view.size,
                                                     differencePicture(r, view, p.a, p.b))});
                html << "<td><img src=\"" << xmlEscape(path) << "\" alt=\"difference " << p.key()
                     << "\"></td>";
            }
        } catch (const std::exception& e) {
            return *error = e.what(), false;
        }
        html << "</tr>\n";
        j["images"].push_back(imageJson(r));
        say(r.name + ": " + statsLine(r) + (r.pass() ? "" : "  DISAGREE"));
        for (auto& f : r.f) f = {};  // the report keeps statistics only
        r.inputs = {};
        r.allowed_float = r.allowed_reference = {};
        report->images.push_back(std::move(r));
    }
    html << "</table>\n</body></html>\n";
    report->seconds = now() - t0;
    files.push_back({"render.json", j.dump(2) + "\n"});
    files.push_back({"index.html", html.str()});
    return writeFileSetAtomic(o.out_dir, files, error);
}

}  // namespace facet::lab
