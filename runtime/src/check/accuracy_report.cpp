// The accuracy table `facet check` prints (check.h, formatAccuracyTable).
#include <cstdio>

#include "facet/runtime/check.h"
#include "facet/runtime/exact.h"

namespace facet::rt {

std::string formatAccuracyTable(const std::vector<ModelCheck>& checks) {
    std::string out;
    bool any = false;
    for (const ModelCheck& c : checks) any = any || c.accuracy.ran;
    if (!any) return out;
    const AccuracyReport* first = nullptr;
    for (const ModelCheck& c : checks)
        if (c.accuracy.ran && !first) first = &c.accuracy;
    char line[512];
    std::snprintf(line, sizeof line,
                  "accuracy against the exact reference (%s, directions renormalized): "
                  "avoidable = error > %g * max(kappa, 1) * 2^-24; a model fails on an avoidable "
                  "error above %g\n",
                  first->arithmetic == ExactArithmetic::Mpfr
                      ? "MPFR, 128 bits"
                      : "double-double; MPFR, 128 bits, for transcendentals and tiny values",
                  first->k, first->fail_above);
    out += line;
    std::snprintf(line, sizeof line, "%-34s %-7s %7s %10s %10s %10s %9s %10s %7s  %s\n", "model",
                  "backend", "values", "max rel", "p99 rel", "max k*u", "avoidable", "(max rel)",
                  "failing", "worst region");
    out += line;
    for (const ModelCheck& c : checks) {
        if (!c.accuracy.ran) continue;
        for (const AccuracyCell& cell : c.accuracy.cells) {
            if (cell.region != "all") continue;
            // The region of the worst value: the cell of that region with the same worst sample.
            std::string region;
            for (const AccuracyCell& r : c.accuracy.cells)
                if (r.backend == cell.backend && r.region != "all" &&
                    r.worst.sample == cell.worst.sample)
                    region = r.region;
            std::snprintf(
                line, sizeof line, "%-34s %-7s %7zu %10.3g %10.3g %10.3g %9zu %10.3g %7zu  %s\n",
                c.name.c_str(), backendName(cell.backend), cell.values, cell.max_rel, cell.p99_rel,
                cell.max_kappa_u, cell.avoidable, cell.max_avoidable, cell.failing, region.c_str());
            out += line;
        }
        // No time here: the table is part of check's deterministic output (the JSON has it).
        std::snprintf(line, sizeof line, "  (%zu samples judged against the exact reference)\n",
                      c.accuracy.samples);
        out += line;
    }
    return out;
}

}  // namespace facet::rt
