// The stability matrix's reports: Markdown, JSON, and the folder they are written to.
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/files.h"
#include "facet/format.h"
#include "facet/lab/stability.h"
#include "facet/source.h"

namespace facet::rt {

namespace {

std::string counts(const StabilityCell& c) {
    if (c.clean()) return "ok";
    std::string s;
    auto add = [&](size_t n, const char* what) {
        if (n == 0) return;
        if (!s.empty()) s += " ";
        s += std::to_string(n) + " " + what;
    };
    add(c.nan, "NaN");
    add(c.inf, "Inf");
    add(c.negative, "neg");
    return s;
}

std::string record(const std::vector<float>& r) {
    std::string s;
    for (size_t i = 0; i < r.size(); ++i) {
        char b[32];
        std::snprintf(b, sizeof b, "%.9g", static_cast<double>(r[i]));
        s += (i ? "," : "") + std::string(b);
    }
    return s;
}

const char* kErrorWords =
    "max_abs = max |backend - reference|, max_rel = max |backend - reference| / |reference| "
    "(1 where the reference is 0 and the backend is not), over the values where both are finite; "
    "NaN, Inf, negative count values (samples x output lanes)";

}  // namespace

std::string stabilityMarkdown(const StabilityMatrix& m) {
    std::ostringstream o;
    o << "# Stability matrix\n\n";
    o << m.samples_per_region << " samples per region, seed " << m.seed << "; backends:";
    for (const std::string& b : m.backends)
        o << " " << b << (b == "vulkan" && !m.device.empty() ? " (" + m.device + ")" : "");
    o << "; " << sigDigits(m.seconds, 2) << " s.\n\n";
    o << "Errors: " << kErrorWords << ".\n\n";
    o << "## Regions\n\n| region | samples |\n|---|---|\n";
    for (const std::string& r : stabilityRegionNames())
        o << "| `" << r << "` | " << stabilityRegionDescription(r) << " |\n";
    o << "\n## Heat maps\n\n" << heatMapLegend() << "\n\n";

    std::vector<const StabilityCell*> fails = m.failures();
    o << "## Failures (" << fails.size() << " cells)\n\n";
    if (fails.empty()) {
        o << "None: no NaN, Inf or negative value anywhere.\n";
    } else {
        o << "| function | kind | region | backend | what | of values | first failing record (N L "
             "V T params) | value |\n"
          << "|---|---|---|---|---|---|---|---|\n";
        for (const StabilityCell* c : fails)
            o << "| `" << c->function << "` | " << c->kind << " | " << c->region << " | "
              << c->backend << " | " << counts(*c) << " | " << c->values << " | `"
              << record(c->first_failure) << "` | " << c->first_failure_value << " |\n";
    }

    std::vector<const StabilityCell*> outside = m.outsideDomain();
    if (!outside.empty()) {
        o << "\n## Outside a declared domain (" << outside.size() << " cells)\n\n"
          << "The region sets a parameter outside the range its declaration gives it; these are "
             "not failures of the function.\n\n"
          << "| function | kind | region | backend | what | of values | first failing record (N L "
             "V T params) | value |\n"
          << "|---|---|---|---|---|---|---|---|\n";
        for (const StabilityCell* c : outside)
            o << "| `" << c->function << "` | " << c->kind << " | " << c->region << " | "
              << c->backend << " | " << counts(*c) << " | " << c->values << " | `"
              << record(c->first_failure) << "` | " << c->first_failure_value << " |\n";
    }
    // The whole matrix: one row per (function, region), a column pair per backend.
    o << "\n## Matrix\n\n| function | kind | region |";
    for (const std::string& b : m.backends) o << " " << b << " | " << b << " max rel |";
    o << "\n|---|---|---|";
    for (size_t i = 0; i < m.backends.size(); ++i) o << "---|---|";
    o << "\n";
    for (size_t i = 0; i < m.cells.size(); i += m.backends.size()) {
        const StabilityCell& first = m.cells[i];
        o << "| `" << first.function << "` | " << first.kind << " | " << first.region << " |";
        for (size_t b = 0; b < m.backends.size() && i + b < m.cells.size(); ++b) {
            const StabilityCell& c = m.cells[i + b];
            o << " " << counts(c) << (c.outside_domain && !c.clean() ? " (outside domain)" : "")
              << " | " << (c.backend == "reference" ? "-" : sigDigits(c.max_rel, 2)) << " |";
        }
        o << "\n";
    }
    return o.str();
}

std::string stabilityJson(const StabilityMatrix& m) {
    nlohmann::ordered_json j;
    j["samples_per_region"] = m.samples_per_region;
    j["seed"] = m.seed;
    j["backends"] = m.backends;
    j["vulkan_device"] = m.device;
    j["seconds"] = m.seconds;
    nlohmann::ordered_json legend;
    legend["errors"] = kErrorWords;
    nlohmann::ordered_json regions = nlohmann::ordered_json::object();
    for (const std::string& r : stabilityRegionNames()) regions[r] = stabilityRegionDescription(r);
    legend["regions"] = regions;
    legend["heat_maps"] = heatMapLegend();
    j["legend"] = legend;
    size_t nan = 0, inf = 0, neg = 0;
    nlohmann::ordered_json cells = nlohmann::ordered_json::array();
    for (const StabilityCell& c : m.cells) {
        nlohmann::ordered_json e;
        e["function"] = c.function;
        e["kind"] = c.kind;
        e["region"] = c.region;
        e["backend"] = c.backend;
        e["samples"] = c.samples;
        e["values"] = c.values;
        e["nan"] = c.nan;
        e["inf"] = c.inf;
        e["negative"] = c.negative;
        e["compared"] = c.compared;
        e["max_abs"] = c.max_abs;
        e["max_rel"] = c.max_rel;
        if (c.outside_domain) e["outside_domain"] = true;
        if (!c.first_failure.empty()) {
            e["first_failure"] = c.first_failure;
            double v = c.first_failure_value;
            if (std::isfinite(v))
                e["first_failure_value"] = v;
            else
                e["first_failure_value"] = std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
        }
        nan += c.nan, inf += c.inf, neg += c.negative;
        cells.push_back(e);
    }
    j["totals"] = {{"nan", nan},
                   {"inf", inf},
                   {"negative", neg},
                   {"failing_cells", m.failures().size()},
                   {"outside_domain_cells", m.outsideDomain().size()}};
    j["cells"] = cells;
    return j.dump(1) + "\n";
}

bool writeStabilityReport(const std::string& dir, const StabilityMatrix& m,
                          const std::vector<HeatMap>& maps, std::string* error) {
    std::string md = stabilityMarkdown(m);
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(stabilityJson(m));
    nlohmann::ordered_json hm = nlohmann::ordered_json::array();
    if (!maps.empty()) {
        md +=
            "\n## Heat maps\n\n| term | kind | x | y | NaN | Inf | neg | max rel "
            "|\n|---|---|---|---|---|---|---|---|\n";
        for (const HeatMap& h : maps) {
            md += "| [`" + h.function + "`](heatmaps/" + h.function + ".svg) | " + h.kind + " | " +
                  h.x_axis + " | " + h.y_axis + " | " + std::to_string(h.nan) + " | " +
                  std::to_string(h.inf) + " | " + std::to_string(h.negative) + " | " +
                  sigDigits(h.max_rel, 2) + " |\n";
            hm.push_back({{"function", h.function},
                          {"kind", h.kind},
                          {"file", "heatmaps/" + h.function + ".png"},
                          {"svg", "heatmaps/" + h.function + ".svg"},
                          {"x_axis", h.x_axis},
                          {"y_axis", h.y_axis},
                          {"width", h.width},
                          {"height", h.height},
                          {"nan", h.nan},
                          {"inf", h.inf},
                          {"negative", h.negative},
                          {"max_rel", h.max_rel}});
            if (!writeFileAtomic(dir + "/heatmaps/" + h.function + ".png",
                                 encodePng(h.width, h.height, h.rgb), error) ||
                !writeFileAtomic(dir + "/heatmaps/" + h.function + ".svg", heatMapSvg(h), error))
                return false;
        }
    }
    j["heat_maps"] = hm;
    return writeFileAtomic(dir + "/stability.json", j.dump(1) + "\n", error) &&
           writeFileAtomic(dir + "/stability.md", md, error);
}

}  // namespace facet::rt
