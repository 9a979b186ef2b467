// facet: the command line over the libraries (thin: parse arguments, call, report).
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "facet/driver.h"
#include "facet/files.h"
#include "facet/program.h"
#include "facet/runtime/scene.h"
#include "facet/runtime/spirv.h"
#include "facet/suggest.h"
#include "facet/target.h"

int cmdEval(const std::vector<std::string>& args);
int cmdCheck(const std::vector<std::string>& args);
int cmdDevices();
int cmdLab(const std::vector<std::string>& args);
int cmdBench(const std::vector<std::string>& args);
int cmdChart(const std::vector<std::string>& args);
int cmdRender(const std::vector<std::string>& args);
int cmdReport(const std::vector<std::string>& args);
int cmdExport(const std::vector<std::string>& args);  // export_command.cpp

namespace {

// Each command's synopsis, as `facet --help` lists them and `facet help CMD` / `facet CMD --help`
// prints one.
const std::vector<std::pair<std::string, std::string>> kCommands = {
    {"list",
     "  list [FILE...] [--all] [--json | --markdown]\n"
     "                                     the terms, models, materials and scenes: the built-in\n"
     "                                     library's (no FILE), or the files' (--all: both);\n"
     "                                     --json: with parameters, defaults, docs and traits;\n"
     "                                     --markdown: the library's term reference\n"},
    {"emit",
     "  emit [FILE...] [--target T[,T...]] -o DIR [--depfile DEP] [--print-outputs]\n"
     "       [--target-env vulkan1.0|vulkan1.1|vulkan1.2|vulkan1.3] [--vn PREFIX]\n"
     "                                     emit every target (no FILE: the standard library);\n"
     "                                     T: glsl | cpp | cpp-double | spirv | all (default);\n"
     "                                     --depfile: a Makefile depfile (outputs: every file\n"
     "                                     read, imports included) for build systems;\n"
     "                                     --print-outputs: list the files, write nothing;\n"
     "                                     --target-env: the SPIR-V's Vulkan (default 1.1);\n"
     "                                     --vn: the SPIR-V arrays' prefix (default\n"
     "                                     facet_spirv_): PREFIX<model>_comp, _frag\n"
     "  emit [FILE] --scene NAME [--scene-shaders per-material|per-model] [--target T] -o DIR\n"
     "                                     only what the scene needs: each material as the\n"
     "                                     cheapest variant inside its budget, and scene.json,\n"
     "                                     scene.md (docs/SCENES.md); per-model: one shader per\n"
     "                                     model, the parameters as inputs\n"},
    {"export",
     "  export [FILE...] --format F -o DIR\n"
     "                                     the models and materials (no FILE: the standard\n"
     "                                     library's) for other tools; F: materialx | gltf | json\n"
     "                                     (docs/EXPORT.md: the glTF mapping, what is reported)\n"},
    {"eval",
     "  eval [FILE] --model NAME --samples IN.csv --backend B -o OUT.csv [--device D]\n"
     "       [--allow-nonfinite] [--renormalize] [--validation]\n"
     "       [--cpu-arch native|portable] [--threads N]\n"
     "                                     evaluate one model; B: vulkan | cpu | reference\n"},
    {"check",
     "  check [FILE] [--model NAME] [--count N] [--samples IN.csv] [--json REPORT] [--chart SVG]\n"
     "        [--device NAME|INDEX] [--no-vulkan] [--validation] [--seed S]\n"
     "        [--sample-stream v1|v2] [--allow-nonfinite] [--renormalize] [--interpreted-bounds]\n"
     "        [--cpu-arch native|portable] [--threads N] [--no-accuracy] [--quiet]\n"
     "        [--scene NAME [--scene-shaders per-material|per-model]]\n"
     "                                     run every backend and compare; exit 1 if they disagree\n"
     "                                     or a float backend has avoidable error against the\n"
     "                                     exact reference (docs/ACCURACY.md); --scene: the\n"
     "                                     scene's chosen variants against the full models,\n"
     "                                     exit 1 outside its budget\n"},
    {"bench",
     "  bench [FILE] [--model NAME | --term NAME] [--backend B[,B...]] [--count N]\n"
     "        [--repetitions R] [--threads N] [--cpu-arch native|portable] [--seed S]\n"
     "        [--device D] [--json OUT] [--chart OUT.svg] [--scene NAME] [--quiet]\n"
     "                                     time each backend: the median of R runs in M eval/s\n"
     "                                     and ns/eval, and the ratio to a hand-written baseline\n"
     "                                     where one exists (bench/hand/)\n"},
    {"chart",
     "  chart [FILE] -o DIR [--family F] [--count N] [--repetitions R] [--threads N]\n"
     "        [--cpu-arch native|portable] [--seed S] [--device D] [--no-vulkan] [--quiet]\n"
     "                                     speed against accuracy: every term and model's cost\n"
     "                                     (ns/eval per backend, SPIR-V instructions) and error\n"
     "                                     against the exact value of what it approximates;\n"
     "                                     chart.json, one SVG and PNG per family, the Pareto\n"
     "                                     front marked (docs/CHART.md)\n"},
    {"lab",
     "  lab [FILE] [--model NAME] -o DIR [--no-vulkan] [--device D] [--samples-per-region N]\n"
     "      [--sweep-count N] [--quiet] [--overlay A,B,... ...]\n"
     "                                     where each method fails: the stability matrix and heat\n"
     "                                     maps, energy, reciprocity, approximation errors; lobe\n"
     "                                     plots (polar, theta_h/theta_d slices, overlays);\n"
     "                                     device sweeps on lavapipe (--sweep-count, 2^20)\n"},
    {"render",
     "  render [FILE] [--model M | --material M ...] -o DIR [--size PX] [--camera-distance D]\n"
     "         [--light X,Y,Z ...] [--intensity E] [--exposure EV] [--no-vulkan] [--device D]\n"
     "                                     a lit sphere per model or material (no name: the\n"
     "                                     file's scenes' materials, else all) on lavapipe, the\n"
     "                                     CPU and the double reference from the same per-pixel\n"
     "                                     inputs, difference images and index.html; exit 1 if\n"
     "                                     a difference is over its bound (docs/PICTURES.md)\n"},
    {"report",
     "  report [FILE] [--model NAME] -o DIR [--render FILE] [--count N]\n"
     "         [--samples-per-region N] [--size PX] [--exposure EV] [--no-vulkan] ...\n"
     "         [--overlay A,B,... ...] [--speed-accuracy CHART_DIR] [--lab LAB_DIR]\n"
     "                                     one folder with index.html linking check's table and\n"
     "                                     chart, the lab, facet chart's charts (from CHART_DIR)\n"
     "                                     and the gallery (the scenes of --render, else of FILE)\n"
     "                                     on each backend; the view options are render's;\n"
     "                                     --lab: copy what facet lab -o LAB_DIR wrote for the\n"
     "                                     same files and options instead of running it again\n"},
    {"devices", "  devices                            the Vulkan devices facet can see\n"},
    {"help", "  help [COMMAND]                     this text, or one command's\n"},
};

const char* kUsageTail =
    "\n"
    "with --samples (eval, check): --allow-nonfinite accepts NaN and infinities, --renormalize\n"
    "normalizes non-unit directions. --cpu-arch: the CPU code's vector ISA (default "
    "$FACET_CPU_ARCH,\n"
    "else the build's); --threads: CPU threads (default: every core).\n"
    "Options take their value as '--opt value' or '--opt=value'. check, bench and chart show\n"
    "progress on stderr when it is a terminal; --quiet: none (lab: only its summary).\n"
    "\n"
    "options:\n"
    "  -h, --help       this text (after a command: that command's)\n"
    "  --version        the version\n"
    "\n"
    "exit status: 0 success, 1 an error in the input, 2 a usage error\n";

std::string usageText() {
    std::string out = "usage: facet <command> [options]\n\ncommands:\n";
    for (const auto& [name, text] : kCommands) out += text;
    return out + kUsageTail;
}

std::vector<std::string> commandNames() {
    std::vector<std::string> names;
    for (const auto& [name, text] : kCommands) names.push_back(name);
    return names;
}

// `facet help CMD`, `facet CMD --help`: the command's synopsis; 2 for an unknown command.
int commandHelp(const std::string& cmd) {
    for (const auto& [name, text] : kCommands)
        if (name == cmd) {
            std::cout << "usage:\n" << text << kUsageTail;
            return 0;
        }
    std::cerr << "facet: unknown command '" << cmd << "'" << facet::didYouMean(cmd, commandNames())
              << "\nrun 'facet --help' for usage\n";
    return 2;
}

int usageError(const std::string& msg) {
    std::cerr << "facet: " << msg << "\n"
              << "run 'facet --help' for usage\n";
    return 2;
}

// A command's options as one table: what it matches and what "did you mean" offers.
struct Flag {
    const char* name;
    bool* value;
};
struct Valued {
    const char* name;
    std::string* value;
};

// Parses `args` against the tables (also --opt=value, split before this); 0 or a usage status.
int parseOptions(const std::vector<std::string>& args, const std::string& cmd,
                 std::initializer_list<Flag> flags, std::initializer_list<Valued> valued,
                 std::vector<std::string>* files) {
    std::vector<std::string> names;
    for (const Flag& f : flags) names.push_back(f.name);
    for (const Valued& v : valued) names.push_back(v.name);
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        bool matched = false;
        for (const Flag& f : flags)
            if (a == f.name) *f.value = matched = true;
        for (const Valued& v : valued)
            if (a == v.name) {
                if (i + 1 >= args.size()) return usageError("'" + a + "' needs a value");
                *v.value = args[++i];
                matched = true;
            }
        if (matched) continue;
        if (a.size() > 1 && a[0] == '-')
            return usageError("unknown option '" + a + "' for '" + cmd + "'" +
                              facet::didYouMean(a, names));
        files->push_back(a);
    }
    return 0;
}

int cmdList(const std::vector<std::string>& args) {
    std::vector<std::string> files;
    bool json = false, markdown = false, all = false;
    if (int rc = parseOptions(args, "list",
                              {{"--json", &json}, {"--markdown", &markdown}, {"--all", &all}}, {},
                              &files))
        return rc;
    if (json && markdown) return usageError("'list' takes one of --json and --markdown");
    auto prog = facet::loadProgram(files);
    const facet::ListScope scope = all             ? facet::ListScope::All
                                   : files.empty() ? facet::ListScope::Library
                                                   : facet::ListScope::User;
    if (markdown)
        std::cout << facet::termReferenceMarkdown(*prog);
    else if (json)
        std::cout << facet::listProgramJson(*prog, scope);
    else
        std::cout << facet::listProgram(*prog, scope);
    return 0;
}

// A path as a Makefile depfile spells it: spaces, '#' and '$' escaped.
std::string depfileEscape(const std::string& path) {
    std::string out;
    for (char c : path) {
        if (c == ' ' || c == '#') out += '\\';
        if (c == '$') out += '$';
        out += c;
    }
    return out;
}

int cmdEmit(const std::vector<std::string>& args) {
    std::vector<std::string> files;
    std::string out_dir, target, depfile, target_env, vn, scene, scene_shaders;
    bool print_outputs = false;
    if (int rc = parseOptions(args, "emit", {{"--print-outputs", &print_outputs}},
                              {{"-o", &out_dir},
                               {"--output", &out_dir},
                               {"--target", &target},
                               {"--depfile", &depfile},
                               {"--target-env", &target_env},
                               {"--vn", &vn},
                               {"--scene", &scene},
                               {"--scene-shaders", &scene_shaders}},
                              &files))
        return rc;
    facet::rt::SpirvEmitSettings spirv;
    if (!target_env.empty() && !facet::rt::parseSpirvEnv(target_env, &spirv.env))
        return usageError(
            "unknown --target-env '" + target_env +
            "' (vulkan1.0, vulkan1.1, vulkan1.2, vulkan1.3)" +
            facet::didYouMean(target_env, {"vulkan1.0", "vulkan1.1", "vulkan1.2", "vulkan1.3"}));
    if (!vn.empty()) {
        bool ok = !std::isdigit(static_cast<unsigned char>(vn[0]));
        for (char c : vn) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
        if (!ok)
            return usageError("--vn needs a C identifier (letters, digits, '_'), found '" + vn +
                              "'");
        spirv.symbol_prefix = vn;
    }
    facet::rt::setSpirvEmitSettings(spirv);
    if (out_dir.empty()) return usageError("'emit' needs an output folder: -o DIR");
    facet::rt::SceneShaders shaders = facet::rt::SceneShaders::PerMaterial;
    if (!scene_shaders.empty()) {
        if (scene.empty()) return usageError("--scene-shaders needs --scene NAME");
        if (!facet::rt::parseSceneShaders(scene_shaders, &shaders))
            return usageError("--scene-shaders takes per-material or per-model, found '" +
                              scene_shaders + "'");
    }
    facet::EmitOptions opts;
    if (!target.empty() && target != "all") {
        // A comma-separated list of registered targets.
        for (size_t b = 0; b <= target.size();) {
            size_t e = std::min(target.find(',', b), target.size());
            std::string name = target.substr(b, e - b);
            if (!facet::findTarget(name)) {
                std::vector<std::string> names = {"all"};
                for (const auto& t : facet::targets()) names.push_back(t.name);
                return usageError("unknown target '" + name + "' (" + facet::targetNames() +
                                  ", or all)" + facet::didYouMean(name, names));
            }
            opts.targets.push_back(name);
            b = e + 1;
        }
    }

    auto prog = facet::loadProgram(files);
    // Everything is generated in memory first: an error leaves no file behind.
    std::string summary;
    std::vector<facet::OutputFile> outs;
    try {
        if (!scene.empty()) {
            // Only what the scene needs: each material as its chosen variant (docs/SCENES.md).
            facet::rt::ScenePlan plan;
            std::string err;
            if (!facet::rt::planScene(*prog, scene, facet::rt::SceneOptions{}, &plan, &err)) {
                std::cerr << "facet: error: " << err << "\n";
                return 1;
            }
            // No --target: the scene's own `targets`, each a registered one.
            if (target.empty())
                for (const auto& [name, loc] : plan.scene->targets) {
                    if (!facet::findTarget(name))
                        throw facet::CompileError(
                            loc, "unknown target '" + name + "' (" + facet::targetNames() + ")");
                    opts.targets.push_back(name);
                }
            facet::UnitFunctions fns(
                facet::Unit{plan.scene->name, {}, {}, {}},
                facet::rt::sceneFunctions(plan, shaders, facet::Precision::F32),
                facet::rt::sceneFunctions(plan, shaders, facet::Precision::F64));
            outs = facet::emitFunctions(fns, opts, &summary);
            outs.push_back({"scene.json", facet::rt::sceneJson(plan, shaders)});
            outs.push_back({"scene.md", facet::rt::sceneMarkdown(plan, shaders)});
            summary +=
                "scene " + plan.scene->name + ": " +
                std::to_string(shaders == facet::rt::SceneShaders::PerMaterial
                                   ? plan.distinct_per_material
                                   : plan.shared.size()) +
                " distinct shaders (" +
                (shaders == facet::rt::SceneShaders::PerMaterial ? "per material" : "per model") +
                ")" + (plan.within() ? "" : "; OVER BUDGET: see scene.md") + "\n";
            if (shaders == facet::rt::SceneShaders::PerMaterial) {
                for (const auto& e : plan.entries)
                    summary += "  " + e.name + ": " + e.candidates[e.chosen].name + "\n";
            } else {
                for (const auto& sh : plan.shared)
                    summary += "  " + sh.model->name + ": " +
                               plan.entries[sh.entries[0]].candidates[sh.chosen].name + "\n";
            }
        } else {
            outs = facet::emitUnits(facet::unitsOf(*prog, files.empty()), opts, &summary);
        }
    } catch (const facet::CompileError&) {
        throw;  // positioned: main prints it as it is
    } catch (const std::runtime_error& e) {
        std::cerr << "facet: error: " << e.what() << "\n";
        return 1;
    }
    std::string dir = out_dir;
    while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
    if (print_outputs) {
        // What a build system needs to know ahead of time; the same list in the same order as
        // the files written (the set's order is deterministic).
        for (const auto& f : outs) std::cout << dir << "/" << f.path << "\n";
        return 0;
    }
    // The whole set appears at once, or not at all (files.h, writeFileSetAtomic).
    size_t bytes = 0;
    std::vector<facet::FileContents> set;
    for (auto& f : outs) {
        bytes += f.contents.size();
        set.push_back({std::move(f.path), std::move(f.contents)});
    }
    std::string err;
    if (!facet::writeFileSetAtomic(out_dir, set, &err)) {
        std::cerr << "facet: error: " << err << "\n";
        return 1;
    }
    if (!depfile.empty()) {
        // Make syntax, as `glslc -MD -MF` writes it: the first output depends on every file the
        // program read (the standard library is built in, so only the user's files and their
        // imports). Written after the outputs, so a build never sees a depfile newer than them.
        std::string text = set.empty() ? "" : depfileEscape(dir + "/" + set.front().path) + ":";
        for (const auto& f : prog->files)
            if (!prog->isStdlib(f.get())) text += " " + depfileEscape(f->path);
        text += "\n";
        if (!facet::writeFileAtomic(depfile, text, &err)) {
            std::cerr << "facet: error: " << err << "\n";
            return 1;
        }
    }
    std::cout << summary << "facet: wrote " << outs.size() << " files (" << bytes << " bytes) to "
              << out_dir << "\n";
    return 0;
}

// A check's large buffers (a chunk's records, bounds and results; lavapipe's device memory) are
// first touched once per run: in 4 KiB pages that is some 40 000 page faults per million samples,
// more time than the work of a one-model `facet check --count 1000000` (1.27 s wall -> 0.43 s
// with huge pages, measured here). glibc (2.35 on) backs malloc's large blocks by transparent
// huge pages under the tunable glibc.malloc.hugetlb=1, which it reads only at process start: so
// facet runs itself again, once, with it added (FACET_HUGEPAGES=0: not). Values do not change.
void reexecWithHugePages(char** argv) {
#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
    const char* off = std::getenv("FACET_HUGEPAGES");
    if (off && std::string(off) == "0") return;
    const char* given = std::getenv("GLIBC_TUNABLES");
    std::string tunables = given ? given : "";
    if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;  // already chosen
    tunables += (tunables.empty() ? "" : ":") + std::string("glibc.malloc.hugetlb=1");
    if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
    execv("/proc/self/exe", argv);  // returns only if it failed: go on as we are
#else
    (void)argv;
#endif
}

}  // namespace

int main(int argc, char** argv) {
    reexecWithHugePages(argv);
    facet::rt::registerSpirvTarget();
    std::vector<std::string> args;
    for (int i = 1; i < argc; ++i) {
        // --option=value is --option value (the GNU convention).
        std::string a = argv[i];
        size_t eq = a.find('=');
        if (a.rfind("--", 0) == 0 && eq != std::string::npos && eq > 2) {
            args.push_back(a.substr(0, eq));
            args.push_back(a.substr(eq + 1));
        } else {
            args.push_back(a);
        }
    }
    if (args.empty()) {
        std::cerr << usageText();
        return 2;
    }
    if (args[0] == "help") {
        if (args.size() == 1) {
            std::cout << usageText();
            return 0;
        }
        return commandHelp(args[1]);
    }
    for (const std::string& a : args) {
        if (a == "-h" || a == "--help") {
            if (args[0][0] != '-') return commandHelp(args[0]);
            std::cout << usageText();
            return 0;
        }
        if (a == "--version") {
            std::cout << "facet " FACET_VERSION "\n";
            return 0;
        }
    }
    std::string cmd = args[0];
    std::vector<std::string> rest(args.begin() + 1, args.end());
    try {
        if (cmd == "list") return cmdList(rest);
        if (cmd == "emit") return cmdEmit(rest);
        if (cmd == "export") return cmdExport(rest);
        if (cmd == "eval") return cmdEval(rest);
        if (cmd == "check") return cmdCheck(rest);
        if (cmd == "devices") return cmdDevices();
        if (cmd == "lab") return cmdLab(rest);
        if (cmd == "bench") return cmdBench(rest);
        if (cmd == "chart") return cmdChart(rest);
        if (cmd == "render") return cmdRender(rest);
        if (cmd == "report") return cmdReport(rest);
        return usageError("unknown command '" + cmd + "'" + facet::didYouMean(cmd, commandNames()));
    } catch (const facet::CompileError& e) {
        std::cerr << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "facet: internal error: " << e.what() << "\n";
        return 3;
    }
}
