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
    for (auto& c : cases) {
        auto t0 = std::chrono::steady_clock::now();
        auto r = runEnergyCase(*lib, c, standardThetas(), q);
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        printf("%-45s %-14s maxE %.6f (sweep %g th %g) minE %.6f err %.2e %s %.2fs\n", r.name.c_str(), claimName(r.claim), r.max_E, r.max_E_sweep, r.max_E_theta, r.min_E, r.max_error, r.conserves ? "ok" : "GAINS", s);
    }
}
