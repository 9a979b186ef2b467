#include <dirent.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "facet/files.h"
#include "facet/hash.h"
#include "facet/runtime/cpu.h"

extern "C" const FacetAbiEntry* facet_abi_facet_stdlib(std::size_t* count);

namespace facet::rt {

namespace {

std::vector<CpuModel> fromTable(const FacetAbiEntry* e, size_t n) {
    std::vector<CpuModel> out;
    for (size_t i = 0; i < n; ++i)
        out.push_back({e[i].name, e[i].kind, e[i].record_floats, e[i].f32, e[i].f64,
                       e[i].f32_records, e[i].f64_records});
    return out;
}

// One field of a key: its bytes, then a separator, so that ("ab", "c") != ("a", "bc").
uint64_t mixField(uint64_t h, const std::string& s) {
    return (fnv1a(s, h) ^ 0xff) * kFnv1aPrime;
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

void* CpuLibrary::symbol(const std::string& name) const {
    return handle_ ? dlsym(handle_, name.c_str()) : nullptr;
}

const CpuModel* CpuLibrary::find(const std::string& name) const {
    for (const CpuModel& m : models_)
        if (m.name == name) return &m;
    return nullptr;
}

const char* cpuArchName(CpuArch a) {
    return a == CpuArch::Native ? "native" : "portable";
}

bool parseCpuArch(const std::string& name, CpuArch* out) {
    if (name == "native") return *out = CpuArch::Native, true;
    if (name == "portable") return *out = CpuArch::Portable, true;
    return false;
}

CpuArch defaultCpuArch() {
    CpuArch a = builtinCpuArch();
    if (const char* e = std::getenv("FACET_CPU_ARCH"); e && *e) parseCpuArch(e, &a);
    return a;
}

CpuArch builtinCpuArch() {
    CpuArch a = CpuArch::Native;
    parseCpuArch(FACET_BUILTIN_CPU_ARCH, &a);
    return a;
}

std::string builtinCpuFlags() {
    return FACET_BUILTIN_CPU_FLAGS;
}

std::string cpuCompileCommand(CpuArch arch) {
    const char* cxx = std::getenv("CXX");
    std::string compiler = cxx && *cxx ? cxx : "c++";
    return compiler + " -std=c++17 -O3" + (arch == CpuArch::Native ? " -march=native" : "") +
           " -ffp-contract=off -fno-math-errno -fno-trapping-math -fPIC -shared -w";
}

std::string hostCpuFingerprint() {
    static const std::string fp = [] {
        std::ifstream in("/proc/cpuinfo");
        std::string line, model, flags;
        while (std::getline(in, line) && (model.empty() || flags.empty())) {
            if (model.empty() && line.compare(0, 10, "model name") == 0) model = line;
            // "flags" on x86, "Features" on ARM.
            if (flags.empty() &&
                (line.compare(0, 5, "flags") == 0 || line.compare(0, 8, "Features") == 0))
                flags = line;
        }
        if (model.empty() && flags.empty()) return std::string();
        return hex64(mixField(mixField(kFnv1aOffset, model), flags));
    }();
    return fp;
}

std::string defaultCacheDir() {
    if (const char* c = std::getenv("FACET_CACHE"); c && *c) return c;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/facet";
    if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/facet";
    return "/tmp/facet-cache";
}

// The cache. An entry is a folder <cache>/<hash>/ holding the sources, libfacet_unit.so, the
// compiler's log and a manifest (the .so's size and FNV-1a hash), written last. The entry is
// built in <cache>/<hash>.tmp.<pid>/ and renamed into place, so it appears whole or not at all.
// Builders of one entry take an flock on <cache>/<hash>.lock: the second waits and then finds
// the first's entry. An entry is verified against its manifest before dlopen; a damaged one is
// reported on stderr, removed and rebuilt (a truncated .so would otherwise be mapped and kill
// the process with SIGBUS). A temporary folder whose lock nobody holds is left from a killed
// run and removed by the next one.
namespace {

constexpr const char* kSoName = "libfacet_unit.so";
constexpr const char* kManifestName = "manifest";
constexpr const char* kManifestMagic = "facet-cpu-cache 1";

std::string quoteShell(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string manifestFor(const std::string& so_bytes) {
    return std::string(kManifestMagic) + "\n" + kSoName + " " + std::to_string(so_bytes.size()) +
           " " + hex64(fnv1a(so_bytes)) + "\n";
}

bool removeTree(const std::string& path) {
    struct stat st {};
    if (lstat(path.c_str(), &st) != 0) return errno == ENOENT;
    if (S_ISDIR(st.st_mode)) {
        if (DIR* d = opendir(path.c_str())) {
            while (dirent* e = readdir(d)) {
                std::string n = e->d_name;
                if (n != "." && n != "..") removeTree(path + "/" + n);
            }
            closedir(d);
        }
        return rmdir(path.c_str()) == 0;
    }
    return unlink(path.c_str()) == 0;
}

enum class Entry { Absent, Good, Damaged };

// Checks the entry at `dir` against its manifest; *why says what is wrong with a damaged one.
Entry verifyEntry(const std::string& dir, std::string* why) {
    struct stat st {};
    if (stat(dir.c_str(), &st) != 0) return Entry::Absent;
    std::string manifest, so;
    if (!readFileText(dir + "/" + kManifestName, &manifest)) {
        *why = "it has no manifest";
        return Entry::Damaged;
    }
    if (!readFileText(dir + "/" + kSoName, &so)) {
        *why = "its shared object is missing";
        return Entry::Damaged;
    }
    if (manifest != manifestFor(so)) {
        std::istringstream in(manifest.substr(manifest.find('\n') + 1));
        std::string name;
        size_t size = 0;
        in >> name >> size;
        *why = size != so.size() ? "its shared object has " + std::to_string(so.size()) +
                                       " bytes, the manifest says " + std::to_string(size)
                                 : "its shared object's content hash differs from the manifest";
        return Entry::Damaged;
    }
    return Entry::Good;
}

// An exclusive flock on `path` (created if needed), held until the Lock is destroyed.
class Lock {
  public:
    Lock(const std::string& path, bool wait) {
        fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
        if (fd_ < 0) return;
        int rc;
        while ((rc = flock(fd_, LOCK_EX | (wait ? 0 : LOCK_NB))) != 0 && errno == EINTR) {
        }
        if (rc != 0) {
            close(fd_);
            fd_ = -1;
        }
    }
    ~Lock() {
        if (fd_ >= 0) close(fd_);  // releases the lock
    }
    Lock(const Lock&) = delete;
    Lock& operator=(const Lock&) = delete;
    bool held() const { return fd_ >= 0; }

  private:
    int fd_ = -1;
};

// Removes <cache>/<hash>.tmp.<pid> folders nobody is building (their entry's lock is free: the
// builder was killed), and the <entry>/libfacet_unit.so.tmp.<pid> files older versions left.
void removeStaleTemporaries(const std::string& cache_dir) {
    DIR* d = opendir(cache_dir.c_str());
    if (!d) return;
    std::vector<std::string> names;
    while (dirent* e = readdir(d)) names.push_back(e->d_name);
    closedir(d);
    for (const std::string& n : names) {
        const size_t at = n.find(".tmp.");
        if (at == std::string::npos || at == 0) {
            // An entry: look for an old-style temporary shared object of a dead process.
            const std::string prefix = std::string(kSoName) + ".tmp.";
            if (DIR* e = opendir((cache_dir + "/" + n).c_str())) {
                std::vector<std::string> inner;
                while (dirent* f = readdir(e)) inner.push_back(f->d_name);
                closedir(e);
                for (const std::string& f : inner) {
                    if (f.compare(0, prefix.size(), prefix) != 0) continue;
                    const long pid = std::atol(f.c_str() + prefix.size());
                    if (pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
                        std::remove((cache_dir + "/" + n + "/" + f).c_str());
                }
            }
            continue;
        }
        Lock lock(cache_dir + "/" + n.substr(0, at) + ".lock", /*wait=*/false);
        if (lock.held()) removeTree(cache_dir + "/" + n);
    }
}

// The cache key: the command (flags and ISA), the host's CPU for native code, the sources.
std::string hexOf(const CpuSources& src, const std::string& cmd, CpuArch arch) {
    uint64_t h = mixField(kFnv1aOffset, cmd);
    if (arch == CpuArch::Native) h = mixField(h, "host " + hostCpuFingerprint());
    h = mixField(mixField(h, src.unit), src.symbol);
    for (const auto& [path, text] : src.files) h = mixField(mixField(h, path), text);
    return hex64(h);
}

}  // namespace

// Runs `sh -c shell_command` so that the compiler dies with facet; returns the exit status.
static int runGuarded(const std::string& shell_command) {
    // Everything the children need is made before fork: the parent may have other threads, so
    // the children call async-signal-safe functions only.
    const char* argv[] = {"/bin/sh", "-c", shell_command.c_str(), nullptr};
    const pid_t parent = getpid();
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    const pid_t guard = fork();
    if (guard == 0) {
        // The guard: leader of a new process group holding the shell and everything the
        // compiler starts. When facet dies (even by SIGKILL) the kernel sends the guard SIGTERM,
        // and the guard kills its whole group.
        setpgid(0, 0);
        struct sigaction sa {};
        sa.sa_handler = [](int) { kill(0, SIGKILL); };
        sigemptyset(&sa.sa_mask);
        sigaction(SIGTERM, &sa, nullptr);
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) kill(0, SIGKILL);  // facet died before prctl
        const pid_t child = fork();
        if (child == 0) {
            struct sigaction dfl {};
            dfl.sa_handler = SIG_DFL;
            sigaction(SIGTERM, &dfl, nullptr);
            pthread_sigmask(SIG_SETMASK, &old, nullptr);
            execv(argv[0], const_cast<char* const*>(argv));
            _exit(127);
        }
        pthread_sigmask(SIG_SETMASK, &old, nullptr);
        if (child < 0) _exit(127);
        int st = 0;
        while (waitpid(child, &st, 0) < 0 && errno == EINTR) {
        }
        _exit(WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st));
    }
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    if (guard < 0) return -1;
    int st = 0;
    while (waitpid(guard, &st, 0) < 0 && errno == EINTR) {
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::unique_ptr<CpuLibrary> compileCpuLibrary(const CpuSources& src, const std::string& cache_dir,
                                              CpuCompileInfo* info, std::string* error,
                                              CpuArch arch) {
    const std::string cmd = cpuCompileCommand(arch);
    const std::string hex = hexOf(src, cmd, arch);
    const std::string dir = cache_dir + "/" + hex;
    const std::string so = dir + "/" + kSoName;
    info->so_path = so;
    info->command = cmd;

    std::string why;
    if (verifyEntry(dir, &why) == Entry::Good) {
        if (auto lib = CpuLibrary::load(so, src.symbol, error)) {
            info->cache_hit = true;
            return lib;
        }
    }
    if (!mkdirs(cache_dir, error)) return nullptr;
    removeStaleTemporaries(cache_dir);
    Lock lock(cache_dir + "/" + hex + ".lock", /*wait=*/true);
    if (!lock.held()) {
        *error = "cannot lock '" + cache_dir + "/" + hex + ".lock': " + std::strerror(errno);
        return nullptr;
    }
    // Another process may have built the entry while this one waited.
    why.clear();
    const Entry state = verifyEntry(dir, &why);
    if (state == Entry::Good) {
        std::string load_error;
        if (auto lib = CpuLibrary::load(so, src.symbol, &load_error)) {
            info->cache_hit = true;
            return lib;
        }
        why = "it does not load (" + load_error + ")";
    }
    if (state != Entry::Absent || !why.empty()) {
        std::fprintf(stderr, "facet: warning: the cached library '%s' is damaged: %s; rebuilding\n",
                     dir.c_str(), why.c_str());
        if (!removeTree(dir)) {
            *error = "cannot remove the damaged cache entry '" + dir + "': " + std::strerror(errno);
            return nullptr;
        }
    }

    const std::string tmp = dir + ".tmp." + std::to_string(getpid());
    removeTree(tmp);
    std::string abi;
    for (const auto& [path, text] : src.files) {
        std::string p = tmp + "/" + path;
        if (!mkdirs(p.substr(0, p.rfind('/')), error)) return nullptr;
        if (!writeFile(p, text)) {
            *error = "cannot write '" + p + "'";
            removeTree(tmp);
            return nullptr;
        }
        if (path.size() > 8 && path.substr(path.size() - 8) == "_abi.cpp") abi = path;
    }
    if (abi.empty()) {
        *error = "no ABI source (cpp/" + src.unit + "_abi.cpp) to compile";
        removeTree(tmp);
        return nullptr;
    }
    // Relative paths, run in the temporary folder: nothing in the object names where it was built.
    const std::string log = tmp + "/compile.log";
    const std::string full = "cd " + quoteShell(tmp) + " && " + cmd + " -Icpp -Icpp-double " +
                             quoteShell(abi) + " -o " + kSoName + " > compile.log 2>&1";
    auto t0 = std::chrono::steady_clock::now();
    const int rc = runGuarded(full);
    info->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string so_bytes;
    if (rc != 0 || !readFileText(tmp + "/" + kSoName, &so_bytes)) {
        std::string text;
        readFileText(log, &text);
        *error = "the C++ compiler failed (" + cmd + "):\n" + text.substr(0, 4000);
        removeTree(tmp);
        return nullptr;
    }
    if (!writeFile(tmp + "/" + kManifestName, manifestFor(so_bytes)) ||
        std::rename(tmp.c_str(), dir.c_str()) != 0) {
        *error = "cannot write the cache entry '" + dir + "': " + std::strerror(errno);
        removeTree(tmp);
        return nullptr;
    }
    return CpuLibrary::load(so, src.symbol, error);
}

}  // namespace facet::rt
