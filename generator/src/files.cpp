#include "facet/files.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <set>
#include <sstream>

namespace facet {

namespace {

bool makeParents(const std::string& path, std::string* error) {
    for (size_t pos = path.find('/', 1); pos != std::string::npos; pos = path.find('/', pos + 1)) {
        std::string dir = path.substr(0, pos);
        if (mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST) {
            *error = "cannot create folder '" + dir + "': " + std::strerror(errno);
            return false;
        }
    }
    return true;
}

std::string folderOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

std::string baseOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::vector<std::string> entriesOf(const std::string& dir) {
    std::vector<std::string> names;
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d)) {
            std::string n = e->d_name;
            if (n != "." && n != "..") names.push_back(n);
        }
        closedir(d);
    }
    return names;
}

bool writeWhole(const std::string& path, const std::string& contents) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    bool ok = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size();
    ok = (std::fflush(f) == 0) && ok;
    ok = (std::fclose(f) == 0) && ok;
    return ok;
}

// True if `path` is a regular file holding exactly `contents`.
bool holds(const std::string& path, const std::string& contents) {
    struct stat st {};
    if (lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) ||
        static_cast<size_t>(st.st_size) != contents.size())
        return false;
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    std::string text(contents.size(), '\0');
    bool same = std::fread(text.data(), 1, text.size(), f) == text.size() && text == contents;
    std::fclose(f);
    return same;
}

// Exchanges `from` and `to` atomically (renameat2 RENAME_EXCHANGE); a plain rename when `to`
// does not exist. Afterwards `to` holds what `from` held and `from` the old `to`, if any.
bool exchange(const std::string& from, const std::string& to) {
    if (renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0) return true;
    if (errno == ENOENT) return std::rename(from.c_str(), to.c_str()) == 0;
    if (errno != EINVAL && errno != ENOSYS) return false;
    // A file system without RENAME_EXCHANGE: two renames (`to` is missing for a moment).
    const std::string aside = from + ".old";
    if (std::rename(to.c_str(), aside.c_str()) != 0) return false;
    if (std::rename(from.c_str(), to.c_str()) != 0) {
        std::rename(aside.c_str(), to.c_str());
        return false;
    }
    return std::rename(aside.c_str(), from.c_str()) == 0;
}

}  // namespace

bool removeTree(const std::string& path) {
    struct stat st {};
    if (lstat(path.c_str(), &st) != 0) return errno == ENOENT;
    if (S_ISDIR(st.st_mode)) {
        for (const std::string& n : entriesOf(path)) removeTree(path + "/" + n);
        return rmdir(path.c_str()) == 0;
    }
    return unlink(path.c_str()) == 0;
}

size_t removeStaleTemporaries(const std::string& dir, const std::string& prefix) {
    size_t removed = 0;
    const std::string lead = prefix + ".tmp.";
    for (const std::string& n : entriesOf(dir)) {
        if (n.compare(0, lead.size(), lead) != 0) continue;
        char* end = nullptr;
        const long pid = std::strtol(n.c_str() + lead.size(), &end, 10);
        if (pid <= 0 || (*end != 0 && std::strcmp(end, ".old") != 0)) continue;
        const std::string path = dir + "/" + n;
        struct stat st {};
        if (lstat(path.c_str(), &st) != 0) continue;
        const bool dead = kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
        const bool old = std::time(nullptr) - st.st_mtime > kStaleTemporarySeconds;
        if ((dead || old) && pid != getpid() && removeTree(path)) ++removed;
    }
    return removed;
}

bool writeFileAtomic(const std::string& path, const std::string& contents, std::string* error) {
    if (!makeParents(path, error)) return false;
    removeStaleTemporaries(folderOf(path), baseOf(path));
    std::string tmp = path + ".tmp." + std::to_string(getpid());
    if (!writeWhole(tmp, contents) || std::rename(tmp.c_str(), path.c_str()) != 0) {
        *error = "cannot write '" + path + "': " + std::strerror(errno);
        std::remove(tmp.c_str());
        return false;
    }
    return true;
}

bool readFileText(const std::string& path, std::string* out) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream ss;
    ss << in.rdbuf();
    *out = ss.str();
    return !in.bad();
}

bool writeFileIfChanged(const std::string& path, const std::string& contents, std::string* error) {
    return holds(path, contents) || writeFileAtomic(path, contents, error);
}

bool writeFileSetAtomic(const std::string& dir_in, const std::vector<FileContents>& files,
                        std::string* error) {
    std::string dir = dir_in;
    while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
    if (!makeParents(dir, error)) return false;
    removeStaleTemporaries(folderOf(dir), baseOf(dir));
    const std::string tmp = dir + ".tmp." + std::to_string(getpid());
    removeTree(tmp);
    auto failed = [&](const std::string& what) {
        *error = what + ": " + std::strerror(errno);
        removeTree(tmp);
        return false;
    };
    if (mkdir(tmp.c_str(), 0777) != 0) return failed("cannot create folder '" + tmp + "'");
    std::set<std::string> top;  // the set's top-level names (glsl, cpp, ...)
    for (const FileContents& f : files) {
        const std::string p = tmp + "/" + f.path;
        std::string err;
        if (!makeParents(p, &err)) {
            *error = err;
            removeTree(tmp);
            return false;
        }
        // A file whose content did not change keeps its inode and time stamp (a hard link into
        // the new set): a build system sees no change and rebuilds nothing downstream.
        const std::string old = dir + "/" + f.path;
        if (holds(old, f.contents) && link(old.c_str(), p.c_str()) == 0) {
            top.insert(f.path.substr(0, f.path.find('/')));
            continue;
        }
        if (!writeWhole(p, f.contents)) return failed("cannot write '" + dir + "/" + f.path + "'");
        top.insert(f.path.substr(0, f.path.find('/')));
    }
    struct stat st {};
    if (stat(dir.c_str(), &st) != 0) {
        if (errno != ENOENT) return failed("cannot write to '" + dir + "'");
        if (std::rename(tmp.c_str(), dir.c_str()) != 0)
            return failed("cannot rename '" + tmp + "' to '" + dir + "'");
        return true;
    }
    if (!S_ISDIR(st.st_mode)) {
        errno = ENOTDIR;
        return failed("cannot write to '" + dir + "'");
    }
    bool only_ours = true;
    for (const std::string& n : entriesOf(dir)) only_ours = only_ours && top.count(n);
    if (only_ours) {
        // Nothing in DIR but what the set replaces: the whole folder is exchanged at once.
        if (!exchange(tmp, dir)) return failed("cannot replace '" + dir + "'");
    } else {
        // DIR holds other things too: each of the set's top-level entries is exchanged whole.
        for (const std::string& t : top)
            if (!exchange(tmp + "/" + t, dir + "/" + t))
                return failed("cannot replace '" + dir + "/" + t + "'");
    }
    removeTree(tmp);  // what was replaced
    return true;
}

}  // namespace facet
