// facet render (lab/src/render.cpp): a lit sphere per model on lavapipe, the CPU float variant
// and the double reference, from the same per-pixel records.
//
// Expected values are derived here, not by the renderer: Lambert's f = albedo / π (Lambert 1760;
// TERMS.md), the sRGB transfer function from IEC 61966-2-1 (written out again below), the
// sphere's silhouette from the pinhole geometry (a circle of radius tan(asin(1/d)) on the image
// plane at distance 1), and the bit-for-bit agreement of models without transcendentals from
// facet's rounding rules (README, "How the targets agree"). The per-pixel bound of the
// transcendental models is facet check's (runtime/src/judge), evaluated on the same records.
#include "facet/lab/render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "facet/driver.h"
#include "facet/program.h"
#include "facet/runtime/check.h"

namespace {

using facet::lab::RenderedImage;
using facet::lab::RenderView;
using facet::rt::Backend;

struct Library {
    std::unique_ptr<facet::Program> prog = facet::loadProgram({});
    facet::rt::UnitCode code;
    std::unique_ptr<facet::rt::Checker> checker;
    Library() {
        std::string err;
        if (!facet::rt::prepareUnits(facet::unitsOf(*prog, true), true, "", &code, &err))
            throw std::runtime_error(err);
        facet::rt::CheckOptions o;
        o.accuracy.enabled = false;
        checker = facet::rt::Checker::create(o, &err);
        if (!checker) throw std::runtime_error(err);
    }
    size_t index(const std::string& name) const {
        for (size_t i = 0; i < code.f32.size(); ++i)
            if (code.f32[i].name == name) return i;
        throw std::runtime_error("no " + name);
    }
    RenderedImage render(const std::string& name, const RenderView& v) {
        RenderedImage r;
        std::string err;
        if (!facet::lab::renderFunction(*checker, code, index(name), v, &r, &err))
            throw std::runtime_error(err);
        return r;
    }
};

Library& lib() {
    static Library l;
    return l;
}

const std::vector<double>& values(const RenderedImage& r, Backend b) {
    return r.f[static_cast<size_t>(b)];
}

TEST(Render, ModelsWithoutTranscendentalsAreIdenticalOnLavapipeAndTheCpu) {
    RenderView v;
    v.size = 48;
    for (const char* name : {"lambert_diffuse", "standard", "oren_nayar_diffuse", "moon"}) {
        SCOPED_TRACE(name);
        RenderedImage r = lib().render(name, v);
        ASSERT_FALSE(r.transcendental);
        ASSERT_EQ(values(r, Backend::Vulkan).size(), r.pixels * 3);
        ASSERT_GT(r.pixels, 1000u);
        const std::vector<double>& vk = values(r, Backend::Vulkan);
        const std::vector<double>& cpu = values(r, Backend::Cpu);
        size_t lit = 0;
        for (size_t i = 0; i < vk.size(); ++i) {
            const float a = static_cast<float>(vk[i]), b = static_cast<float>(cpu[i]);
            ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "value " << i << ": " << a << " " << b;
            lit += a > 0;
        }
        EXPECT_GT(lit, r.pixels);  // not a black picture: most values lit
        EXPECT_EQ(r.max_ulp_float[0] + r.max_ulp_float[1] + r.max_ulp_float[2], 0u);
        EXPECT_EQ(r.differing_pixels, 0u);
        EXPECT_TRUE(r.pass());
        EXPECT_EQ(facet::lab::backendPicture(r, v, Backend::Vulkan),
                  facet::lab::backendPicture(r, v, Backend::Cpu));
        // The difference image is black on the whole sphere.
        const std::vector<uint8_t> d =
            facet::lab::differencePicture(r, v, Backend::Vulkan, Backend::Cpu);
        for (uint32_t p : r.inputs.pixel)
            ASSERT_EQ(d[p * 3] + d[p * 3 + 1] + d[p * 3 + 2], 0) << "pixel " << p;
    }
}

TEST(Render, TranscendentalModelsDifferWithinTheDerivedBoundPerPixel) {
    RenderView v;
    v.size = 48;
    for (const char* name :
         {"lambert_blinn_phong_normalized", "cook_torrance_beckmann", "heidrich_seidel_aniso"}) {
        SCOPED_TRACE(name);
        RenderedImage r = lib().render(name, v);
        ASSERT_TRUE(r.transcendental);
        const std::vector<double>& vk = values(r, Backend::Vulkan);
        const std::vector<double>& cpu = values(r, Backend::Cpu);
        const std::vector<double>& ref = values(r, Backend::Reference);
        ASSERT_EQ(r.allowed_float.size(), vk.size());
        size_t differ = 0;
        for (size_t i = 0; i < vk.size(); ++i) {
            ASSERT_TRUE(std::isfinite(vk[i]) && std::isfinite(cpu[i]));
            ASSERT_LE(std::fabs(vk[i] - cpu[i]), r.allowed_float[i]) << "value " << i;
            ASSERT_LE(std::fabs(cpu[i] - ref[i]), r.allowed_reference[i]) << "value " << i;
            differ += vk[i] != cpu[i];
        }
        // lavapipe's pow differs from glibc's: the bound is exercised, not vacuous.
        EXPECT_GT(differ, 0u);
        EXPECT_GT(r.differing_pixels, 0u);
        EXPECT_EQ(r.over_bound_float, 0u);
        EXPECT_TRUE(r.pass());
    }
}

// IEC 61966-2-1's encoding, written out independently of the renderer.
double srgb(double x) {
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
}

TEST(Render, LambertAtTheCentreWithTheLightAtTheCameraIsAlbedoOverPiTimesE) {
    RenderView v;
    v.size = 33;  // odd: the centre pixel's ray is the optical axis
    v.lights = {{0, 0, 1}};
    v.intensity = 2;
    for (double exposure : {0.0, -1.0}) {
        v.exposure = exposure;
        RenderedImage r = lib().render("lambert_diffuse", v);
        const uint32_t centre = 16 * 33 + 16;
        size_t i = 0;
        while (i < r.inputs.pixel.size() && r.inputs.pixel[i] != centre) ++i;
        ASSERT_LT(i, r.inputs.pixel.size());
        const float* rec = r.inputs.samples.record(i);
        // N = V = L = +z there: N·L = 1.
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(rec[facet::RecordLayout::kN + k], k == 2 ? 1.0f : 0.0f);
            EXPECT_EQ(rec[facet::RecordLayout::kV + k], k == 2 ? 1.0f : 0.0f);
        }
        const double f = 0.8 / M_PI;  // the default albedo 0.8 (models.facet)
        for (Backend b : {Backend::Vulkan, Backend::Cpu, Backend::Reference})
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(values(r, b)[i * 3 + c], f, 2e-7 * f) << facet::rt::backendName(b);
        const double radiance = f * 1.0 * v.intensity * std::exp2(exposure);
        const int expect = static_cast<int>(std::lround(255 * srgb(radiance)));
        const std::vector<uint8_t> pic = facet::lab::backendPicture(r, v, Backend::Vulkan);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(pic[centre * 3 + c], expect) << exposure;
        // 0.8 · 2 / π = 0.509: sRGB 0.742, 189; at −1 EV 0.255: sRGB 0.542, 138.
        EXPECT_EQ(expect, exposure == 0 ? 189 : 138);
    }
}

TEST(Render, TheSphereFillsTheCircleThePinholeGeometryGives) {
    RenderView v;
    v.size = 200;
    v.camera_distance = 3;
    RenderedImage r = lib().render("lambert_diffuse", v);
    // Image plane at 1: the silhouette's radius is tan(asin(1/d)); the frame's half width is
    // tan(1.08 asin(1/d)) (render.h: 8 % margin). Area in pixels, ± the perimeter.
    const double a = std::asin(1 / v.camera_distance);
    const double rpx = 100 * std::tan(a) / std::tan(1.08 * a);
    const double area = M_PI * rpx * rpx;
    EXPECT_NEAR(static_cast<double>(r.pixels), area, 2 * M_PI * rpx);
    // Off the sphere: the background; on it, the default light's lit side is to the upper right.
    const std::vector<uint8_t> pic = facet::lab::backendPicture(r, v, Backend::Cpu);
    EXPECT_EQ(pic[0], 64);
    const int lit = pic[(70 * 200 + 130) * 3], dark = pic[(130 * 200 + 70) * 3];
    EXPECT_GT(lit, dark);
}

TEST(Render, ToneMapClipsAndEncodes) {
    EXPECT_EQ(facet::lab::toneMap(0, 0), 0);
    EXPECT_EQ(facet::lab::toneMap(std::nan(""), 0), 0);
    EXPECT_EQ(facet::lab::toneMap(-1, 0), 0);
    EXPECT_EQ(facet::lab::toneMap(1, 0), 255);
    EXPECT_EQ(facet::lab::toneMap(50, 0), 255);
    // 0.5 → 1.055 · 0.5^(1/2.4) − 0.055 = 0.7354 → 188; 0.5 at +1 EV is 1.0.
    EXPECT_EQ(facet::lab::toneMap(0.5, 0), 188);
    EXPECT_EQ(facet::lab::toneMap(0.5, 1), 255);
    // Below the linear segment's end: 12.92 · 0.001 = 0.01292 → 3.
    EXPECT_EQ(facet::lab::toneMap(0.001, 0), 3);
}

// facet check's chart (runtime/src/check/chart.cpp): a relative error above 1 (Cook-Torrance's
// 26.4 in the README's table) is drawn to its value, on an axis that reaches the decade above.
TEST(CheckChart, ErrorsAboveOneAreNotClipped) {
    facet::rt::ModelCheck c;
    c.name = "m";
    facet::rt::PairReport p;
    p.a = Backend::Cpu;
    p.b = Backend::Reference;
    p.max_rel = 26.4;
    c.pairs = {p};
    const std::string svg = facet::rt::checkChartSvg({c});
    EXPECT_NE(svg.find(">26.4<"), std::string::npos);
    EXPECT_NE(svg.find(">1e2<"), std::string::npos);
    // The bar ends at log10(26.4) on an axis from 1e-9 to 1e2 over 560 px from x = 290.
    const double end = 290 + (std::log10(26.4) + 9) / 11 * 560;
    const std::string at = "width='" + std::to_string(end - 290).substr(0, 5);
    EXPECT_NE(svg.find(at), std::string::npos) << at;
}

// The chart's second panel: each pair's worst error against its derived bound, on an axis from
// 1e-6 that always holds the tolerance line at 1; a 0-ulp pair is marked "=" instead.
TEST(CheckChart, ErrorAgainstBoundWithTheToleranceLine) {
    facet::rt::ModelCheck c;
    c.name = "m";
    facet::rt::PairReport ref, floats;
    ref.a = Backend::Cpu;
    ref.b = Backend::Reference;
    ref.bounded = true;
    ref.max_over_bound = 0.031;
    floats.a = Backend::Vulkan;
    floats.b = Backend::Cpu;
    c.pairs = {ref, floats};
    std::string svg = facet::rt::checkChartSvg({c});
    EXPECT_NE(svg.find(">tolerance<"), std::string::npos);
    EXPECT_NE(svg.find(">0.031<"), std::string::npos);
    EXPECT_NE(svg.find(">= vulkan–cpu<"), std::string::npos);
    // From 1e-6 to 1e1 (the decade above 1, the smallest top) over 300 px from x = 1040: the
    // tolerance line at 1040 + 6/7 * 300, the bar to log10(0.031).
    auto has = [&](double x, const std::string& before) {
        const std::string at = before + std::to_string(x).substr(0, 6);
        return svg.find(at) != std::string::npos;
    };
    EXPECT_TRUE(has(1040 + 6.0 / 7 * 300, "<line x1='")) << svg;
    EXPECT_TRUE(has((std::log10(0.031) + 6) / 7 * 300, "width='"));
    // A pair over its bound: the axis reaches the decade above it, the value is drawn in bold.
    c.pairs[0].max_over_bound = 240;
    c.pairs[0].over_tolerance = 3;
    svg = facet::rt::checkChartSvg({c});
    EXPECT_NE(svg.find(">1e3<"), std::string::npos);
    EXPECT_NE(svg.find("font-weight='bold'>240<"), std::string::npos);
}

}  // namespace
