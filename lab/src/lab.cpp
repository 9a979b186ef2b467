#include "facet/lab/lab.h"

#include <chrono>
#include <sstream>

#include "facet/driver.h"
#include "facet/lab/energy.h"
#include "facet/lab/stability.h"
#include "facet/program.h"
#include "facet/runtime/check.h"

namespace facet::lab {

namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

}  // namespace

bool runLab(const LabOptions& o, LabReport* report, std::string* error) {
    auto say = [&](const std::string& line) {
        if (o.progress) o.progress(line);
    };
    rt::StabilityOptions sopts;
    if (o.samples_per_region) sopts.samples_per_region = o.samples_per_region;
    if (!o.model.empty()) sopts.only = {o.model};
    rt::CheckOptions copts;
    copts.use_vulkan = o.use_vulkan;
    copts.vulkan.device = o.device;
    const double t0 = now();
    auto prog = loadProgram(o.files);
    const bool stdlib = o.files.empty();
    auto checker = rt::Checker::create(copts, error);
    if (!checker) {
        *error += "\n(run with --no-vulkan to study the CPU variants alone)";
        return false;
    }
    if (!checker->vulkan()) sopts.backends = {"cpu", "reference"};

    // 1. The stability matrix and the heat maps of the terms.
    *report = LabReport{};
    for (const Unit& u : unitsOf(*prog, stdlib)) {
        rt::UnitCode code;
        if (!rt::prepareUnit(u, stdlib, "", &code, error, /*with_terms=*/true)) return false;
        rt::StabilityMatrix m;
        if (!rt::runStability(*checker, code, sopts, &m, error)) return false;
        std::vector<rt::HeatMap> maps;
        for (size_t i = 0; i < code.f32.size(); ++i) {
            const Function& fn = code.f32[i];
            if (fn.kind != Function::Kind::Term && fn.kind != Function::Kind::TermVis) continue;
            if (!o.model.empty() && fn.name != o.model) continue;
            rt::HeatMap h;
            if (!rt::stabilityHeatMap(code, i, &h, error)) return false;
            maps.push_back(std::move(h));
        }
        const std::string dir = o.out_dir + "/stability" + (stdlib ? "" : "/" + u.name);
        if (!rt::writeStabilityReport(dir, m, maps, error)) return false;
        report->cells += m.cells.size();
        // Failures of an @unguarded form are its purpose; only guarded functions fail the lab.
        for (const rt::StabilityCell* c : m.failures()) {
            if (c->unguarded) continue;
            ++report->failing;
            std::ostringstream line;
            line << "  unstable: " << c->function << " [" << c->region << "] on " << c->backend
                 << ": " << c->nan << " NaN, " << c->inf << " Inf, " << c->negative << " negative";
            say(line.str());
        }
        std::ostringstream line;
        line << "stability: " << m.cells.size() << " cells (" << m.failures().size()
             << " with NaN, Inf or negative values, " << report->failing
             << " of them in guarded functions; " << m.outsideDomain().size()
             << " outside a declared domain), " << maps.size() << " heat maps -> " << dir;
        say(line.str());
    }

    // 2. Energy, reciprocity, non-negativity and the approximations against their physical
    // references, in double. The stability pass is done with the program: the energy library
    // takes it over.
    auto lib = energy::Library::fromProgram(std::move(prog), stdlib);
    energy::EnergyLabOptions eopts;
    eopts.only = o.model;
    energy::EnergyReport er = energy::runEnergyLab(*lib, eopts);
    if (!energy::writeEnergyReport(er, o.out_dir + "/energy", error)) return false;
    report->energy_cases = er.energy.size();
    report->approximations = er.approximations.size();
    std::ostringstream line;
    line << "energy: " << er.energy.size() << " cases, " << er.approximations.size()
         << " approximations against their references (" << er.seconds << " s) -> " << o.out_dir
         << "/energy";
    say(line.str());
    report->seconds = now() - t0;
    return true;
}

}  // namespace facet::lab
