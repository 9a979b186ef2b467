#include <gtest/gtest.h>
#include <chrono>
#include <cstdio>
#include "facet/runtime/energy.h"
using namespace facet::energy;
TEST(EnergyProbe, Probe) {
    auto lib = Library::standard();
    QuadratureOptions q;
    auto cases = standardEnergyCases(*lib);
    printf("%zu cases\n", cases.size());
    for (auto& c : cases) { if (getenv("CASE") && c.name.find(getenv("CASE")) == std::string::npos) continue;
        auto t0 = std::chrono::steady_clock::now();
        auto r = runEnergyCase(*lib, c, standardThetas(), q);
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        for (auto& cv : r.curves) for (size_t i = 0; i < cv.E.size(); ++i) if (cv.error[i] > 1e-6) printf("   sweep %g th %g E %.8f err %.2e\n", cv.sweep_value, r.theta_deg[i], cv.E[i], cv.error[i]);
        printf("%-45s %-14s maxE %.6f (sweep %g th %g) minE %.6f err %.2e %s %.2fs\n", r.name.c_str(), claimName(r.claim), r.max_E, r.max_E_sweep, r.max_E_theta, r.min_E, r.max_error, r.conserves ? "ok" : "GAINS", s);
    }
}
TEST(EnergyProbe, Lambert) {
    auto lib = Library::standard();
    for (int m : {4, 8, 16, 32}) {
        QuadratureOptions q; q.points = m;
        Brdf b; b.name = "l"; Factor f; f.fn = lib->find("lambert"); f.params = {1, 1, 1}; b.factors = {f};
        double err; double e = directionalAlbedo(*lib, b, Lobe{Lobe::Centre::Normal, 1}, 0.3, q, &err);
        printf("m %d E-1 %.3e err %.3e\n", m, e - 1, err);
    }
}
