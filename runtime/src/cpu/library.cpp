#include <dlfcn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "facet/runtime/cpu.h"

extern "C" const FacetAbiEntry* facet_abi_facet_stdlib(std::size_t* count);

namespace facet::rt {

namespace {

std::vector<CpuModel> fromTable(const FacetAbiEntry* e, size_t n) {
    std::vector<CpuModel> out;
    for (size_t i = 0; i < n; ++i)
        out.push_back({e[i].name, e[i].kind, e[i].record_floats, e[i].f32, e[i].f64});
    return out;
}

uint64_t fnv1a(uint64_t h, const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return (h ^ 0xff) * 1099511628211ull;  // separator, so ("ab","c") != ("a","bc")
}

bool mkdirs(const std::string& path, std::string* error) {
    for (size_t pos = 1; pos <= path.size(); ++pos) {
        if (pos != path.size() && path[pos] != '/') continue;
        std::string d = path.substr(0, pos);
        if (mkdir(d.c_str(), 0777) != 0 && errno != EEXIST) {
            *error = "cannot create '" + d + "': " + std::strerror(errno);
            return false;
        }
    }
    return true;
}

bool writeFile(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    return static_cast<bool>(out);
}

}  // namespace

const CpuLibrary& CpuLibrary::builtin() {
    static const CpuLibrary* lib = [] {
        auto* l = new CpuLibrary();
        size_t n = 0;
        const FacetAbiEntry* e = facet_abi_facet_stdlib(&n);
        l->models_ = fromTable(e, n);
        return l;
    }();
    return *lib;
}

std::unique_ptr<CpuLibrary> CpuLibrary::load(const std::string& so_path, const std::string& sym,
                                             std::string* error) {
    void* h = dlopen(so_path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        *error = std::string("cannot load '") + so_path + "': " + dlerror();
        return nullptr;
    }
    using TableFn = const FacetAbiEntry* (*)(std::size_t*);
    auto fn = reinterpret_cast<TableFn>(dlsym(h, sym.c_str()));
    if (!fn) {
        *error = "'" + so_path + "' has no symbol " + sym;
        dlclose(h);
        return nullptr;
    }
    std::unique_ptr<CpuLibrary> lib(new CpuLibrary());
    lib->handle_ = h;
    size_t n = 0;
    const FacetAbiEntry* e = fn(&n);
    lib->models_ = fromTable(e, n);
    return lib;
}

CpuLibrary::~CpuLibrary() {
    if (handle_) dlclose(handle_);
}

const CpuModel* CpuLibrary::find(const std::string& name) const {
    for (const CpuModel& m : models_)
        if (m.name == name) return &m;
    return nullptr;
}

std::string cpuCompileCommand() {
    const char* cxx = std::getenv("CXX");
    std::string compiler = cxx && *cxx ? cxx : "c++";
    return compiler + " -std=c++17 -O2 -ffp-contract=off -fno-math-errno -fPIC -shared -w";
}

std::string defaultCacheDir() {
    if (const char* c = std::getenv("FACET_CACHE"); c && *c) return c;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/facet";
    if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/facet";
    return "/tmp/facet-cache";
}

std::unique_ptr<CpuLibrary> compileCpuLibrary(const CpuSources& src, const std::string& cache_dir,
                                              CpuCompileInfo* info, std::string* error) {
    std::string cmd = cpuCompileCommand();
    uint64_t h = fnv1a(1469598103934665603ull, cmd);
    h = fnv1a(fnv1a(h, src.unit), src.symbol);
    for (const auto& [path, text] : src.files) h = fnv1a(fnv1a(h, path), text);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    std::string dir = cache_dir + "/" + hex;
    std::string so = dir + "/libfacet_unit.so";
    info->so_path = so;
    info->command = cmd;
    struct stat st {};
    if (stat(so.c_str(), &st) == 0) {
        info->cache_hit = true;
        return CpuLibrary::load(so, src.symbol, error);
    }
    if (!mkdirs(dir, error)) return nullptr;
    std::string abi;
    for (const auto& [path, text] : src.files) {
        std::string p = dir + "/" + path;
        if (!mkdirs(p.substr(0, p.rfind('/')), error)) return nullptr;
        if (!writeFile(p, text)) {
            *error = "cannot write '" + p + "'";
            return nullptr;
        }
        if (path.size() > 8 && path.substr(path.size() - 8) == "_abi.cpp") abi = p;
    }
    if (abi.empty()) {
        *error = "no ABI source (cpp/" + src.unit + "_abi.cpp) to compile";
        return nullptr;
    }
    // Compile to a temporary name, then rename: a concurrent or interrupted run never leaves a
    // half-written library where the cache looks.
    std::string tmp = so + ".tmp." + std::to_string(getpid());
    std::string log = dir + "/compile.log";
    std::string full = cmd + " -I'" + dir + "/cpp' -I'" + dir + "/cpp-double' '" + abi + "' -o '" +
                       tmp + "' > '" + log + "' 2>&1";
    auto t0 = std::chrono::steady_clock::now();
    int rc = std::system(full.c_str());
    info->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rc != 0 || std::rename(tmp.c_str(), so.c_str()) != 0) {
        std::ifstream in(log);
        std::stringstream ss;
        ss << in.rdbuf();
        *error = "the C++ compiler failed (" + cmd + "):\n" + ss.str().substr(0, 4000);
        std::remove(tmp.c_str());
        return nullptr;
    }
    return CpuLibrary::load(so, src.symbol, error);
}

}  // namespace facet::rt
