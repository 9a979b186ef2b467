// `facet export [FILE...] --format materialx|gltf|json -o DIR`: the library (no FILE: the
// standard library) in another tool's format, written all or nothing.
#include <iostream>
#include <string>
#include <vector>

#include "facet/export.h"
#include "facet/files.h"
#include "facet/program.h"
#include "facet/suggest.h"

int cmdExport(const std::vector<std::string>& args) {
    auto usage = [](const std::string& msg) {
        std::cerr << "facet: " << msg << "\nrun 'facet help export' for usage\n";
        return 2;
    };
    std::vector<std::string> files;
    std::string out_dir, format;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "-o" || a == "--output" || a == "--format") {
            if (i + 1 >= args.size()) return usage("'" + a + "' needs a value");
            (a == "--format" ? format : out_dir) = args[++i];
        } else if (a.size() > 1 && a[0] == '-') {
            return usage("unknown option '" + a + "' for 'export'" +
                         facet::didYouMean(a, {"-o", "--output", "--format"}));
        } else {
            files.push_back(a);
        }
    }
    if (format.empty()) return usage("'export' needs --format materialx|gltf|json");
    facet::ExportFormat fmt;
    if (!facet::parseExportFormat(format, &fmt))
        return usage("unknown format '" + format + "' (materialx, gltf or json)" +
                     facet::didYouMean(format, facet::exportFormatNames()));
    if (out_dir.empty()) return usage("'export' needs an output folder: -o DIR");

    auto prog = facet::loadProgram(files);
    std::string base = "facet_stdlib";
    if (!files.empty()) {
        // The first file's stem names the export (as `facet emit` names a unit).
        base = files.front();
        const size_t s = base.rfind('/');
        if (s != std::string::npos) base = base.substr(s + 1);
        const size_t dot = base.rfind('.');
        if (dot != std::string::npos && dot > 0) base = base.substr(0, dot);
    }
    facet::ExportResult r = facet::exportLibrary(*prog, fmt, files.empty(), base);
    std::string err;
    if (!facet::writeFileSetAtomic(out_dir, r.files, &err)) {
        std::cerr << "facet: error: " << err << "\n";
        return 1;
    }
    for (const std::string& u : r.unmapped) std::cout << "facet: not mapped: " << u << "\n";
    std::cout << "facet: wrote";
    for (const auto& f : r.files) std::cout << " " << out_dir << "/" << f.path;
    std::cout << "\n";
    return 0;
}
