// The lobe plots' numbers (issue 12): the directions of the in-plane and half/difference
// parametrizations against their definitions, and the plotted values of two seed models against
// their closed forms (docs/terms.md: lambert = albedo / PI, phong = max(0, VoR)^n / NoL,
// blinn_phong = max(0, NoH)^n; the models add ks times the lobe to Lambert).
#include "facet/lab/lobes.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace facet::lobes;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

const Library& lib() {
    static std::unique_ptr<Library> l = Library::standard();
    return *l;
}

double dot(const Vec3& a, const Vec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
Vec3 normalized(Vec3 v) {
    const double l = std::sqrt(dot(v, v));
    return {v.x / l, v.y / l, v.z / l};
}

}  // namespace

TEST(Lobes, HalfDifferenceDirectionsMatchTheirDefinition) {
    // Rusinkiewicz 1998: H = normalize(L + V) at (theta_h, phi_h = 0); theta_d is the angle
    // between L and H; phi_d the azimuth of L about H, from the rotated T axis.
    for (double th : {0.0, 10.0, 35.0, 70.0})
        for (double td : {0.0, 15.0, 45.0, 80.0})
            for (double pd : {0.0, 90.0, 200.0}) {
                Vec3 L, V;
                halfDiffDirections(th, td, pd, &L, &V);
                EXPECT_NEAR(dot(L, L), 1, 1e-15);
                EXPECT_NEAR(dot(V, V), 1, 1e-15);
                const Vec3 H = normalized({L.x + V.x, L.y + V.y, L.z + V.z});
                EXPECT_NEAR(H.x, std::sin(th * kDeg), 1e-14) << th << " " << td << " " << pd;
                EXPECT_NEAR(H.y, 0, 1e-14);
                EXPECT_NEAR(H.z, std::cos(th * kDeg), 1e-14);
                EXPECT_NEAR(dot(L, H), std::cos(td * kDeg), 1e-14);
                // The component of L along B (y) is sin(theta_d) sin(phi_d): the rotation is
                // about B, so it keeps the difference vector's y.
                EXPECT_NEAR(L.y, std::sin(td * kDeg) * std::sin(pd * kDeg), 1e-14);
            }
}

TEST(Lobes, InPlaneDirectionsAreMirrorImagesAtEqualAngles) {
    for (double t : {0.0, 30.0, 60.0, 89.0}) {
        const Vec3 L = inPlaneLight(t), V = inPlaneView(t);
        // The mirror of L about N = z is (-Lx, -Ly, Lz).
        EXPECT_NEAR(V.x, -L.x, 1e-15);
        EXPECT_EQ(V.y, 0);
        EXPECT_NEAR(V.z, L.z, 1e-15);
        EXPECT_NEAR(L.z, std::cos(t * kDeg), 1e-15);
    }
}

TEST(Lobes, PhongInThePlaneOfIncidenceIsItsClosedForm) {
    // lambert_phong at its defaults: albedo 0.8 (grey), ks 1, n 32. In the plane VoR =
    // cos(theta_o - theta_i), so f = 0.8 / PI + max(0, cos(theta_o - theta_i))^32 / cos(theta_i).
    const Brdf b = brdfOf(lib(), "lambert_phong");
    ASSERT_EQ(b.factors.size(), 1u);
    for (double ti : {0.0, 30.0, 60.0}) {
        std::vector<Vec3> L, V;
        std::vector<double> to;
        for (double t = -89; t <= 89; t += 0.5) {
            to.push_back(t);
            L.push_back(inPlaneLight(ti));
            V.push_back(inPlaneView(t));
        }
        const std::vector<double> f = lobeValues(lib(), b, L, V);
        for (size_t k = 0; k < to.size(); ++k) {
            const double c = std::cos((to[k] - ti) * kDeg);
            const double want = 0.8 / kPi + std::pow(std::max(0.0, c), 32) / std::cos(ti * kDeg);
            EXPECT_NEAR(f[k], want, 1e-12 * want) << "theta_i " << ti << " theta_o " << to[k];
        }
    }
}

TEST(Lobes, BlinnPhongAlongThetaHIsCosToTheNAtEveryThetaD) {
    // lambert_blinn_phong at its defaults: f = 0.8 / PI + cos(theta_h)^32 wherever L and V are
    // above the horizon, whatever theta_d (NoH = cos theta_h by construction); 0 elsewhere.
    const Brdf b = brdfOf(lib(), "lambert_blinn_phong");
    for (double td : {0.0, 20.0, 60.0}) {
        std::vector<Vec3> L, V;
        std::vector<double> th;
        for (double t = 0; t < 90; t += 1.5) {
            th.push_back(t);
            Vec3 l, v;
            halfDiffDirections(t, td, 90, &l, &v);
            L.push_back(l);
            V.push_back(v);
        }
        const std::vector<double> f = lobeValues(lib(), b, L, V);
        for (size_t k = 0; k < th.size(); ++k) {
            const bool lit = L[k].z > 0 && V[k].z > 0;
            const double want = lit ? 0.8 / kPi + std::pow(std::cos(th[k] * kDeg), 32) : 0;
            EXPECT_NEAR(f[k], want, 1e-12 * (want + 1e-300))
                << "theta_d " << td << " theta_h " << th[k];
        }
    }
}

TEST(Lobes, PlotsPerModelAndOverlaysAreWrittenAndAnUnknownNameIsRefused) {
    const std::string dir =
        (std::filesystem::temp_directory_path() / ("facet-lobes-" + std::to_string(getpid())))
            .string();
    LobePlotOptions o;
    o.only = "lambert_blinn_phong";
    o.overlays = {{"lambert_phong", "lambert_blinn_phong"}};
    LobePlots plots;
    std::string error;
    ASSERT_TRUE(writeLobePlots(lib(), o, dir, &plots, &error)) << error;
    const std::vector<std::string> want = {
        "lambert_blinn_phong.svg", "lambert_blinn_phong_theta_h.svg",
        "lambert_blinn_phong_theta_d.svg", "overlay_lambert_phong_lambert_blinn_phong.svg"};
    EXPECT_EQ(plots.files, want);
    for (const std::string& f : want) {
        std::ifstream in(dir + "/" + f);
        std::stringstream s;
        s << in.rdbuf();
        EXPECT_NE(s.str().find("<polyline fill=\"none\""), std::string::npos) << f;
        EXPECT_NE(s.str().find("</svg>"), std::string::npos) << f;
    }
    // The slices' axis is logarithmic: decade labels.
    std::ifstream in(dir + "/lambert_blinn_phong_theta_h.svg");
    std::stringstream s;
    s << in.rdbuf();
    EXPECT_NE(s.str().find(">1e-1<"), std::string::npos);
    o.overlays = {{"lambert_phong", "lambert_blinn_phongg"}};
    EXPECT_FALSE(writeLobePlots(lib(), o, dir, &plots, &error));
    EXPECT_NE(error.find("did you mean 'lambert_blinn_phong'"), std::string::npos) << error;
    std::filesystem::remove_all(dir);
}
