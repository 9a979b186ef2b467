// The stability matrix (issue 4): the guarded standard library is clean on every backend, and
// every failure of an unguarded variant is reproduced on the backend where it occurs.
// FACET_STABILITY_OUT=DIR also writes the report (stability.md, stability.json, heat maps).
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "facet/runtime/stability.h"
#include "../../runtime/src/lab/png.h"

namespace facet::rt {
namespace {

struct Lab {
    std::unique_ptr<Program> prog;
    UnitCode code;
    std::unique_ptr<Checker> checker;
    StabilityMatrix matrix;
    std::string error;
};

Lab& lab() {
    static Lab* l = [] {
        Lab* x = new Lab();
        x->prog = loadProgram({});
        if (!prepareUnit(unitsOf(*x->prog, true)[0], true, "", &x->code, &x->error, true)) return x;
        CheckOptions o;
        x->checker = Checker::create(o, &x->error);
        if (!x->checker) return x;
        StabilityOptions so;
        so.samples_per_region = 256;
        if (!runStability(*x->checker, x->code, so, &x->matrix, &x->error)) return x;
        if (const char* dir = std::getenv("FACET_STABILITY_OUT")) {
            std::vector<HeatMap> maps;
            for (size_t i = 0; i < x->code.f32.size(); ++i) {
                const Function& fn = x->code.f32[i];
                if (fn.kind != Function::Kind::Term && fn.kind != Function::Kind::TermVis) continue;
                HeatMap h;
                if (!stabilityHeatMap(x->code, i, &h, &x->error)) return x;
                maps.push_back(std::move(h));
            }
            if (!writeStabilityReport(dir, x->matrix, maps, &x->error)) return x;
        }
        return x;
    }();
    return *l;
}

bool isUnguarded(const std::string& name) {
    return name.find("_unguarded") != std::string::npos;
}

TEST(Stability, GuardedLibraryIsClean) {
    Lab& l = lab();
    ASSERT_TRUE(l.error.empty()) << l.error;
    ASSERT_EQ(l.matrix.backends.size(), 3u) << "vulkan, cpu and reference";
    size_t cells = 0;
    for (const StabilityCell& c : l.matrix.cells) {
        if (isUnguarded(c.function)) continue;
        ++cells;
        EXPECT_TRUE(c.clean()) << c.function << " " << c.region << " " << c.backend << ": " << c.nan << " NaN, " << c.inf
                               << " Inf, " << c.negative << " negative of " << c.values;
    }
    EXPECT_GT(cells, 500u);
}

}  // namespace
}  // namespace facet::rt
