#include "facet/lab/lab.h"

#include <gnu/libc-version.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/driver.h"
#include "facet/files.h"
#include "facet/hash.h"
#include "facet/lab/energy.h"
#include "facet/lab/lobes.h"
#include "facet/lab/stability.h"
#include "facet/lab/sweep.h"
#include "facet/program.h"
#include "facet/runtime/check.h"
#include "facet/runtime/transcendentals.h"
#include "facet/runtime/vulkan.h"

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
    const std::vector<LabSource> sources = labSources(*prog);
    const bool stdlib = o.files.empty();
    auto checker = rt::Checker::create(copts, error);
    if (!checker) {
        *error += "\n(run with --no-vulkan to study the CPU variants alone)";
        return false;
    }
    if (!checker->vulkan()) sopts.backends = {"cpu", "reference"};
    // Every unit lowered, with its terms, and its CPU code found or built once for the stages.
    const std::vector<Unit> units = unitsOf(*prog, stdlib);
    std::vector<rt::UnitCode> codes(units.size());
    for (size_t k = 0; k < units.size(); ++k)
        if (!rt::prepareUnit(units[k], stdlib, "", &codes[k], error, /*with_terms=*/true))
            return false;

    // 1. The stability matrix and the heat maps of the terms.
    *report = LabReport{};
    for (size_t k = 0; k < units.size(); ++k) {
        const Unit& u = units[k];
        const rt::UnitCode& code = codes[k];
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

    // 2. Accuracy: every term and model on each float backend against the exact reference
    // (runtime accuracy.h), per region; the table in Markdown and JSON.
    {
        // The same checker (one Vulkan device for the whole lab), with the stage's counts.
        checker->setCount(o.accuracy_count, o.accuracy_count);
        std::vector<std::pair<std::string, rt::AccuracyReport>> table;
        std::vector<rt::TranscendentalEffect> effects;
        double ta = now();
        for (const rt::UnitCode& code : codes) {
            for (size_t i = 0; i < code.f32.size(); ++i) {
                const Function& fn = code.f32[i];
                if (fn.kind == Function::Kind::TermVis) continue;  // its G term is judged
                if (!o.model.empty() && fn.name != o.model) continue;
                rt::ModelCheck mc;
                if (!checker->check(code, i, &mc, error)) return false;
                const bool exempt =
                    !fn.traits.unguarded_of.empty() || !fn.traits.unrewritten_of.empty();
                if (mc.accuracy.fails() && !exempt) {
                    ++report->accuracy_failing;
                    say("  avoidable error: " + fn.name);
                }
                const rt::AccuracyCell *vk = mc.accuracy.total(rt::Backend::Vulkan),
                                       *cpu = mc.accuracy.total(rt::Backend::Cpu);
                if (mc.transcendental && vk && cpu)
                    effects.push_back({fn.name, vk->max_rel_conditioned, cpu->max_rel_conditioned,
                                       vk->p99_rel, cpu->p99_rel});
                table.push_back({fn.name, std::move(mc.accuracy)});
            }
        }
        // Each float backend's own exp, log and pow against correctly rounded results, and
        // what they cost the models that call them.
        std::vector<rt::TranscendentalErrors> measured;
        const std::vector<float> ab = rt::transcendentalInputs(1 << 20, 12345);
        std::vector<float> got;
        if (rt::VulkanContext* vk = checker->vulkan()) {
            if (!rt::runTranscendentalsOnVulkan(*vk, ab, &got, error)) return false;
            measured.push_back(rt::measureTranscendentals(rt::Backend::Vulkan, vk->device().name,
                                                          rt::lavapipeUlps(), ab, got));
        }
        rt::runTranscendentalsOnCpu(ab, &got);
        measured.push_back(rt::measureTranscendentals(
            rt::Backend::Cpu, std::string("glibc ") + gnu_get_libc_version(), rt::glibcUlps(), ab,
            got));
        for (const rt::TranscendentalErrors& m : measured) {
            std::ostringstream line;
            line << "transcendentals on " << rt::backendName(m.backend) << ": exp " << m.max_ulp[0]
                 << ", exp2 " << m.max_ulp[1] << ", log " << m.max_ulp[2] << ", log2 "
                 << m.max_ulp[3] << ", pow " << m.max_ulp[4] << " ulp; "
                 << (m.withinTable() ? "within" : "OUTSIDE") << " the table the bounds assume";
            say(line.str());
        }
        const std::string dir = o.out_dir + "/accuracy";
        const std::string trans = rt::transcendentalMarkdown(measured, effects);
        const std::string md =
            "# Accuracy against the exact reference\n\nEach float backend's relative error "
            "against the exact value (double-double, MPFR for transcendentals and tiny values; "
            "directions renormalized), per region, beside "
            "κ·u, the error the inputs' own float rounding forces. Avoidable: error > k · "
            "max(κ, 1) · 2^-24, k = 64. Generated by `facet lab`; docs/ACCURACY.md explains "
            "it.\n\n" +
            rt::accuracyMarkdown(table) + "\n" + trans;
        if (!writeFileAtomic(dir + "/accuracy.md", md, error) ||
            !writeFileAtomic(dir + "/accuracy.json", rt::accuracyJson(table), error) ||
            !writeFileAtomic(dir + "/transcendentals.md",
                             "# Each backend's transcendentals\n\nGenerated by `facet lab`; "
                             "docs/ACCURACY.md explains it.\n\n" +
                                 trans.substr(trans.find("\n\n") + 2),
                             error) ||
            !writeFileAtomic(dir + "/transcendentals.json",
                             rt::transcendentalJson(measured, effects), error))
            return false;
        std::ostringstream line;
        line << "accuracy: " << table.size() << " functions against the exact reference, "
             << report->accuracy_failing << " with avoidable error above the limit (" << now() - ta
             << " s) -> " << dir;
        say(line.str());
    }

    // 2b. Device sweeps: every function over many samples made and reduced on lavapipe
    // (lab/sweep.h), against the CPU's results on the same samples.
    if (rt::VulkanContext* vk = o.sweep_count > 0 ? checker->vulkan() : nullptr) {
        std::vector<SweepRow> rows;
        double ts = now();
        for (const rt::UnitCode& code : codes)
            if (!runDeviceSweeps(*vk, code, o.model, o.sweep_count, copts.seed, &rows, error))
                return false;
        report->swept = rows.size();
        for (const SweepRow& r : rows) {
            if (!r.unstable() || r.unguarded) continue;
            ++report->sweep_unstable;
            say("  unstable in the sweep: " + r.function + ": " + std::to_string(r.device.nan) +
                " NaN, " + std::to_string(r.device.inf) + " Inf, " +
                std::to_string(r.device.negative) + " negative on lavapipe");
        }
        const std::string dir = o.out_dir + "/sweep";
        if (!writeFileAtomic(dir + "/sweep.md", sweepMarkdown(rows, o.sweep_count, copts.seed),
                             error) ||
            !writeFileAtomic(dir + "/sweep.json", sweepJson(rows, o.sweep_count, copts.seed),
                             error))
            return false;
        std::ostringstream line;
        line << "sweep: " << rows.size() << " functions x " << o.sweep_count
             << " samples on the device, " << report->sweep_unstable
             << " guarded ones with NaN, Inf or negative values (" << now() - ts << " s) -> "
             << dir;
        say(line.str());
    }

    // 3. Energy, reciprocity, non-negativity and the approximations against their physical
    // references, in double. The stability pass is done with the program: the energy library
    // takes it over.
    auto lib = energy::Library::fromProgram(std::move(prog), stdlib);
    energy::EnergyLabOptions eopts;
    eopts.only = o.model;
    // A user's file: its approximations against the library's exact terms too.
    const std::unique_ptr<energy::Library> references =
        stdlib ? nullptr : energy::Library::standard();
    eopts.references = references.get();
    energy::EnergyReport er = energy::runEnergyLab(*lib, eopts);
    if (!energy::writeEnergyReport(er, o.out_dir + "/energy", error)) return false;
    report->energy_cases = er.energy.size();
    report->approximations = er.approximations.size();
    std::ostringstream line;
    line << "energy: " << er.energy.size() << " cases, " << er.approximations.size()
         << " approximations against their references (" << er.seconds << " s) -> " << o.out_dir
         << "/energy";
    say(line.str());

    // 4. The lobes: polar plots in the plane of incidence and theta_h / theta_d slices of every
    // model and material, and the overlays asked for.
    lobes::LobePlotOptions lopts;
    lopts.only = o.model;
    lopts.overlays = o.overlays;
    lobes::LobePlots plots;
    if (!lobes::writeLobePlots(*lib, lopts, o.out_dir + "/lobes", &plots, error)) return false;
    report->lobe_plots = plots.files.size();
    say("lobes: " + std::to_string(plots.files.size()) + " plots -> " + o.out_dir + "/lobes");
    report->seconds = now() - t0;
    // Last: a folder with lab.json is a whole lab (report --lab reads it back).
    return writeFileAtomic(o.out_dir + "/lab.json", labJson(o, sources, *report), error);
}

namespace {

// LabReport's counts as lab.json names them: labJson writes and readLabJson reads this list.
const std::pair<const char*, size_t LabReport::*> kCounts[] = {
    {"cells", &LabReport::cells},
    {"failing", &LabReport::failing},
    {"accuracy_failing", &LabReport::accuracy_failing},
    {"energy_cases", &LabReport::energy_cases},
    {"approximations", &LabReport::approximations},
    {"swept", &LabReport::swept},
    {"sweep_unstable", &LabReport::sweep_unstable},
    {"lobe_plots", &LabReport::lobe_plots}};

// The options of LabOptions that decide what the lab writes (not out_dir or progress).
nlohmann::json optionsJson(const LabOptions& o) {
    return {{"model", o.model},
            {"vulkan", o.use_vulkan},
            {"device", o.device},
            {"samples_per_region", o.samples_per_region},
            {"accuracy_count", o.accuracy_count},
            {"sweep_count", o.sweep_count},
            {"overlays", o.overlays}};
}

}  // namespace

std::vector<LabSource> labSources(const Program& prog) {
    std::vector<LabSource> out;
    for (const auto& f : prog.files) out.push_back({f->path, hex64(fnv1a(f->text))});
    return out;
}

std::string labJson(const LabOptions& o, const std::vector<LabSource>& sources,
                    const LabReport& r) {
    nlohmann::json files = nlohmann::json::array();
    for (const LabSource& s : sources) files.push_back({{"path", s.path}, {"fnv1a", s.digest}});
    nlohmann::json j = {{"tool", "facet " FACET_VERSION},
                        {"files", files},
                        {"options", optionsJson(o)},
                        {"seconds", r.seconds},
                        {"pass", r.pass()}};
    for (const auto& [key, count] : kCounts) j[key] = r.*count;
    return j.dump(2) + "\n";
}

bool readLabJson(const std::string& dir, const LabOptions& want,
                 const std::vector<LabSource>& sources, LabReport* report, std::string* error) {
    const std::string path = dir + "/lab.json";
    std::string text;
    if (!readFileText(path, &text))
        return *error = path + ": no lab here (write it with facet lab -o " + dir + ")", false;
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        const std::string tool = j.at("tool").get<std::string>();
        if (tool != "facet " FACET_VERSION)
            return *error = path + ": written by " + tool + ", not by facet " FACET_VERSION, false;
        const nlohmann::json& files = j.at("files");
        for (size_t i = 0; i < std::max(files.size(), sources.size()); ++i) {
            if (i >= sources.size())
                return *error = path + ": the lab read " + files[i].at("path").get<std::string>() +
                                ", which this does not",
                       false;
            if (i >= files.size())
                return *error =
                           path + ": this reads " + sources[i].path + ", which the lab did not",
                       false;
            if (files[i].at("fnv1a").get<std::string>() != sources[i].digest)
                return *error = path + ": the text of " + sources[i].path +
                                " is not the one the lab read",
                       false;
        }
        const nlohmann::json have = j.at("options"), need = optionsJson(want);
        for (const auto& [key, value] : need.items())
            if (!have.contains(key) || have.at(key) != value)
                return *error = path + ": the lab ran with " + key + " " +
                                (have.contains(key) ? have.at(key).dump() : "unset") +
                                ", this needs " + value.dump(),
                       false;
        LabReport r;
        for (const auto& [key, count] : kCounts) r.*count = j.at(key).get<size_t>();
        r.seconds = j.at("seconds").get<double>();
        *report = r;
        return true;
    } catch (const nlohmann::json::exception& e) {
        return *error = path + ": not a lab's lab.json (" + e.what() + ")", false;
    }
}

}  // namespace facet::lab
