#include "facet/lab/report.h"

#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "facet/driver.h"
#include "facet/escape.h"
#include "facet/files.h"
#include "facet/lab/lab.h"
#include "facet/lab/stability.h"
#include "facet/program.h"
#include "facet/runtime/check.h"

namespace facet::lab {

namespace fs = std::filesystem;

namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

// A file the report copies or shows (listed just before: "" only if it vanished).
std::string slurp(const fs::path& p) {
    std::string s;
    readFileText(p.string(), &s);
    return s;
}

// The files anywhere under `dir` (paths relative to `root`) named `*ext` (or exactly `name`
// when ext is empty), sorted: a user's file puts its unit's folder in between
// (lab/stability/<unit>/...).
std::vector<std::string> filesIn(const fs::path& root, const std::string& dir,
                                 const std::string& ext, const std::string& name = "") {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(root / dir, ec))
        if (e.is_regular_file() &&
            (ext.empty() ? e.path().filename() == name : e.path().extension() == ext))
            out.push_back(fs::relative(e.path(), root).string());
    std::sort(out.begin(), out.end());
    return out;
}

// A Markdown file as preformatted text, folded (a link to the file above it).
std::string mdBlock(const fs::path& root, const std::string& rel, const std::string& title,
                    bool open) {
    if (!fs::exists(root / rel)) return "";
    return "<details" + std::string(open ? " open" : "") + "><summary><a href=\"" + xmlEscape(rel) +
           "\">" + xmlEscape(title) + "</a></summary><pre>" + xmlEscape(slurp(root / rel)) +
           "</pre></details>\n";
}

std::string figure(const std::string& src, const std::string& caption, const char* cls = "") {
    return "<figure class=\"" + std::string(cls) + "\"><a href=\"" + xmlEscape(src) +
           "\"><img src=\"" + xmlEscape(src) + "\" alt=\"" + xmlEscape(caption) +
           "\"></a><figcaption>" + xmlEscape(caption) + "</figcaption></figure>\n";
}

std::string stem(const std::string& path) {
    return fs::path(path).stem().string();
}

}  // namespace

bool runReport(const ReportOptions& o, ReportSummary* summary, std::string* error) {
    auto say = [&](const std::string& line) {
        if (o.progress) o.progress(line);
    };
    const double t0 = now();
    *summary = ReportSummary{};
    // The lab's options, as step 2 runs it or as a given lab folder must have had them.
    LabOptions lo;
    lo.files = o.files;
    lo.model = o.model;
    lo.use_vulkan = o.use_vulkan;
    lo.device = o.device;
    lo.samples_per_region = o.samples_per_region;
    lo.overlays = o.overlays;
    lo.progress = o.progress;
    // The files, loaded once: the check below and --lab's test of what the lab read.
    const std::unique_ptr<Program> prog = loadProgram(o.files);
    LabReport given_lab;  // --lab's figures, checked before anything runs
    if (!o.lab_dir.empty() && !readLabJson(o.lab_dir, lo, labSources(*prog), &given_lab, error))
        return *error = "--lab " + o.lab_dir + ": " + *error, false;
    std::string tmpl = (fs::temp_directory_path() / "facet-report.XXXXXX").string();
    if (!mkdtemp(tmpl.data())) return *error = "cannot create a temporary folder", false;
    const fs::path stage = tmpl;
    struct Cleanup {
        fs::path p;
        ~Cleanup() { removeTree(p.string()); }
    } cleanup{stage};

    // 1. Agreement: facet check over every model, with the table, chart and JSON report.
    std::string check_table;
    {
        const bool stdlib = o.files.empty();
        rt::CheckOptions copts;
        copts.count = o.count;
        copts.chunk = std::min<size_t>(copts.chunk, o.count);
        copts.use_vulkan = o.use_vulkan;
        copts.vulkan.device = o.device;
        auto checker = rt::Checker::create(copts, error);
        if (!checker) return false;
        rt::UnitCode code;
        if (!rt::prepareUnits(unitsOf(*prog, stdlib), stdlib, "", &code, error, false, o.model))
            return false;
        std::vector<rt::ModelCheck> checks;
        checker->compileShaders(code);  // every shader at once, on every core
        for (size_t i = 0; i < code.f32.size(); ++i) {
            rt::ModelCheck c;
            if (!checker->check(code, i, &c, error)) return *error = c.name + ": " + *error, false;
            summary->models_disagreeing += !c.pass();
            checks.push_back(std::move(c));
        }
        summary->models_checked = checks.size();
        check_table = rt::formatCheckTable(checks) + rt::formatAccuracyTable(checks);
        for (const rt::ModelCheck& c : checks) check_table += rt::formatWorstSamples(c);
        const std::string dir = (stage / "check").string();
        if (!writeFileAtomic(dir + "/check.txt", check_table, error) ||
            !writeFileAtomic(dir + "/chart.svg", rt::checkChartSvg(checks), error) ||
            !writeFileAtomic(dir + "/report.json",
                             rt::checkReportJson(checks, *checker, code.compile.command), error))
            return false;
        say("check: " + std::to_string(checks.size()) + " models, " +
            std::to_string(summary->models_disagreeing) + " disagreeing");
    }

    // 2. The lab.
    {
        lo.out_dir = (stage / "lab").string();
        LabReport lr;
        if (o.lab_dir.empty()) {
            if (!runLab(lo, &lr, error)) return false;
        } else {
            // The lab this report would run, already written (checked before the check ran):
            // copied, so that the folder stays self-contained; its verdict from its lab.json.
            lr = given_lab;
            std::error_code ec;
            const fs::path from(o.lab_dir);
            for (const auto& e : fs::recursive_directory_iterator(from, ec)) {
                if (!e.is_regular_file()) continue;
                const fs::path rel = fs::relative(e.path(), from);
                if (rel.string().find(".tmp.") != std::string::npos) continue;
                if (!writeFileAtomic((stage / "lab" / rel).string(), slurp(e.path()), error))
                    return false;
            }
            if (ec) return *error = "reading " + from.string() + ": " + ec.message(), false;
            say("lab: copied from " + o.lab_dir + " (" + std::to_string(lr.cells) +
                " stability cells, " + (lr.pass() ? "passing" : "failing") + ")");
        }
        summary->lab_pass = lr.pass();
    }

    // 3. The gallery.
    RenderReport rr;
    {
        RenderOptions ro;
        ro.files = o.render_files.empty() ? o.files : o.render_files;
        if (o.render_files.empty() && !o.model.empty()) ro.only = {o.model};
        ro.out_dir = (stage / "gallery").string();
        ro.view = o.view;
        ro.use_vulkan = o.use_vulkan;
        ro.device = o.device;
        ro.progress = o.progress;
        if (!runRender(ro, &rr, error)) return false;
        summary->render_pass = rr.pass();
    }

    // 4. Speed against accuracy, as `facet chart` measured it (copied: the folder stays
    // self-contained).
    if (!o.speed_accuracy_dir.empty()) {
        std::error_code ec;
        const fs::path from(o.speed_accuracy_dir);
        if (!fs::is_regular_file(from / "chart.json", ec))
            return *error = "--speed-accuracy " + o.speed_accuracy_dir +
                            ": no chart.json there (write it with facet chart -o DIR)",
                   false;
        for (const auto& e : fs::directory_iterator(from, ec))
            if (e.is_regular_file() &&
                (e.path().extension() == ".svg" || e.path().filename() == "chart.json") &&
                !writeFileAtomic((stage / "speed-accuracy" / e.path().filename()).string(),
                                 slurp(e.path()), error))
                return false;
        if (ec) return *error = "reading " + from.string() + ": " + ec.message(), false;
    }

    // 5. The index.
    std::ostringstream h;
    std::string what = o.files.empty() ? "the standard library" : o.files[0];
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>facet report: "
      << xmlEscape(what)
      << "</title>\n<style>\nbody{font-family:sans-serif;margin:1.5em;max-width:90em;color:#222}\n"
         "pre{background:#f4f4f4;padding:.6em;overflow-x:auto;font-size:80%}\n"
         "figure{display:inline-block;margin:.3em;text-align:center;vertical-align:top}\n"
         "figure img{max-width:420px;border:1px solid #ccc}\nfigure.wide "
         "img{max-width:100%}\nfigure.small img{width:128px;"
         "image-rendering:pixelated}\nfigcaption{font-size:80%;max-width:420px}\n"
         "table.g td{padding:2px;text-align:center;vertical-align:top;font-size:80%}\n"
         "table.g td.c{text-align:left;max-width:24em}\ntable.g img{width:128px}\n"
         ".ok{color:#070}.bad{color:#b00;font-weight:bold}\n</style></head><body>\n"
         "<h1>facet report: "
      << xmlEscape(what) << "</h1>\n<p>Generated by <code>facet report</code> (docs/PICTURES.md). "
      << "Vulkan device: " << xmlEscape(rr.device.empty() ? "none (--no-vulkan)" : rr.device)
      << ". <a href=\"#check\">Agreement</a> · <a href=\"#stability\">Stability</a> · "
         "<a href=\"#accuracy\">Accuracy</a> · <a href=\"#sweep\">Sweeps</a> · "
         "<a href=\"#energy\">Energy</a> · "
         "<a href=\"#lobes\">Lobes</a> · "
      << (o.speed_accuracy_dir.empty() ? "" : "<a href=\"#speed\">Speed against accuracy</a> · ")
      << "<a href=\"#gallery\">Gallery</a></p>\n";
    auto verdict = [](bool ok, const std::string& good, const std::string& bad) {
        return std::string("<p class=\"") + (ok ? "ok\">" : "bad\">") + (ok ? good : bad) +
               "</p>\n";
    };
    h << "<h2 id=\"check\">Agreement: lavapipe, the CPU and the double reference</h2>\n"
      << verdict(summary->models_disagreeing == 0,
                 "All " + std::to_string(summary->models_checked) +
                     " models agree within their "
                     "derived bounds (" +
                     std::to_string(o.count) + " samples each).",
                 std::to_string(summary->models_disagreeing) + " of " +
                     std::to_string(summary->models_checked) + " models DISAGREE.")
      << figure("check/chart.svg",
                "Each float backend's largest relative error against the double reference", "wide")
      << "<details open><summary><a href=\"check/check.txt\">check.txt</a> (the table; "
         "<a href=\"check/report.json\">report.json</a>)</summary><pre>"
      << xmlEscape(check_table) << "</pre></details>\n";

    h << "<h2 id=\"stability\">Stability: where each method fails</h2>\n"
      << verdict(summary->lab_pass, "No NaN, Inf or negative value in a guarded function.",
                 "A guarded function fails (see the matrix).");
    for (const std::string& md : filesIn(stage, "lab/stability", "", "stability.md"))
        h << mdBlock(stage, md, md + " (the matrix)", false);
    h << "<p>" << xmlEscape(rt::heatMapLegend()) << "</p>\n";
    for (const std::string& svg : filesIn(stage, "lab/stability", ".svg"))
        h << figure(svg, stem(svg));
    h << "<h2 id=\"accuracy\">Accuracy against the exact reference</h2>\n"
      << mdBlock(stage, "lab/accuracy/accuracy.md", "accuracy.md", true);
    h << "<h2 id=\"sweep\">Device sweeps: every function on lavapipe against the CPU</h2>\n"
      << mdBlock(stage, "lab/sweep/sweep.md", "sweep.md", false);
    h << "<h2 id=\"energy\">Energy: E(θ), reciprocity, approximations</h2>\n"
      << mdBlock(stage, "lab/energy/energy.md", "energy.md", false);
    for (const std::string& svg : filesIn(stage, "lab/energy", ".svg")) h << figure(svg, stem(svg));
    h << "<h2 id=\"lobes\">Lobes: f in the plane of incidence, θh and θd slices</h2>\n<p>Each "
         "model and material at its defaults, in double: a polar plot per incidence angle (the "
         "dashed ray its light), and slices in Rusinkiewicz's half/difference angles (φd = "
         "90°, as BRDF Explorer draws them); luminance of f by Rec. 709's weights.</p>\n";
    for (const std::string& svg : filesIn(stage, "lab/lobes", ".svg")) h << figure(svg, stem(svg));
    if (!o.speed_accuracy_dir.empty()) {
        h << "<h2 id=\"speed\">Speed against accuracy</h2>\n<p>From <code>facet chart</code> "
             "(docs/CHART.md): per family, each variant's cost against its error, the Pareto "
             "front marked; <a href=\"speed-accuracy/chart.json\">chart.json</a>.</p>\n";
        for (const std::string& svg : filesIn(stage, "speed-accuracy", ".svg"))
            h << figure(svg, stem(svg), "wide");
    }

    h << "<h2 id=\"gallery\">Gallery on each backend</h2>\n"
      << verdict(summary->render_pass,
                 "Every difference is within its derived bound (black: identical floats).",
                 "A difference is over its bound (magenta pixels).")
      << "<p><a href=\"gallery/index.html\">The contact sheet</a> and "
         "<a href=\"gallery/render.json\">its statistics</a>. Columns: each backend, then the "
         "differences vulkan − cpu and cpu − reference.</p>\n<table class=\"g\">\n";
    for (const RenderedImage& r : rr.images) {
        h << "<tr><td class=\"c\"><b>" << xmlEscape(r.name) << "</b><br>" << xmlEscape(r.doc)
          << "<br>" << (r.pass() ? "" : "<span class=\"bad\">over the bound</span>");
        if (r.backends.size() > 1 && rt::backendInfo(r.backends[1]).is_float)
            h << "vk–cpu max ulp " << r.max_ulp_float[0] << "/" << r.max_ulp_float[1] << "/"
              << r.max_ulp_float[2];
        h << "</td>";
        std::vector<std::string> imgs;
        for (rt::Backend b : r.backends)
            imgs.push_back("gallery/" + r.name + "/" + rt::backendName(b) + ".png");
        for (const rt::PairReport& p : r.pairs)
            if (!(p.a == rt::Backend::Vulkan && p.b == rt::Backend::Reference))
                imgs.push_back("gallery/" + r.name + "/diff_" + p.key() + ".png");
        for (const std::string& src : imgs)
            h << "<td><img src=\"" << xmlEscape(src) << "\" alt=\"" << xmlEscape(stem(src))
              << "\"><br>" << xmlEscape(stem(src)) << "</td>";
        h << "</tr>\n";
    }
    h << "</table>\n";
    // A self-check a browser runs: every picture loaded (the HTML test reads the marker).
    h << "<p id=\"facet-images\">pictures: not checked (scripts off)</p>\n<script>\n"
         "window.addEventListener('load', function () {\n"
         "  var imgs = Array.prototype.slice.call(document.images);\n"
         "  var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });\n"
         "  document.getElementById('facet-images').textContent = bad.length ?\n"
         "    'FACET-IMAGES-FAILED ' + bad.length + ' of ' + imgs.length + ': ' +\n"
         "      bad.map(function (i) { return i.getAttribute('src'); }).join(' ') :\n"
         "    'FACET-IMAGES-OK ' + imgs.length + ' pictures loaded';\n"
         "});\n</script>\n</body></html>\n";
    if (!writeFileAtomic((stage / "index.html").string(), h.str(), error)) return false;

    // The whole folder as one set.
    std::vector<FileContents> set;
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(stage, ec)) {
        if (!e.is_regular_file()) continue;
        const std::string rel = fs::relative(e.path(), stage).string();
        if (rel.find(".tmp.") != std::string::npos) continue;
        if (e.path().extension() == ".png" || e.path().extension() == ".svg") ++summary->pictures;
        set.push_back({rel, slurp(e.path())});
    }
    if (ec) return *error = "reading " + stage.string() + ": " + ec.message(), false;
    std::sort(set.begin(), set.end(),
              [](const FileContents& a, const FileContents& b) { return a.path < b.path; });
    if (!writeFileSetAtomic(o.out_dir, set, error)) return false;
    summary->seconds = now() - t0;
    return true;
}

}  // namespace facet::lab
