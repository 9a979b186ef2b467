#include "facet/source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace facet {

SourceFile::SourceFile(std::string p, std::string t) : path(std::move(p)), text(std::move(t)) {
    line_starts.push_back(0);
    for (size_t i = 0; i < text.size(); ++i)
        if (text[i] == '\n') line_starts.push_back(i + 1);
}

std::string SourceFile::lineText(uint32_t line) const {
    if (line == 0 || line > line_starts.size()) return {};
    size_t begin = line_starts[line - 1];
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string s = text.substr(begin, end - begin);
    if (!s.empty() && s.back() == '\r') s.pop_back();
    return s;
}

std::string formatDiagnostic(const Loc& loc, const std::string& message) {
    std::ostringstream out;
    if (!loc.file) {
        out << "facet: error: " << message;
        return out.str();
    }
    out << loc.file->path << ":" << loc.line << ":" << loc.col << ": error: " << message;
    std::string line = loc.file->lineText(loc.line);
    if (loc.line > 0) {
        // Tabs stay tabs in the caret line so the caret lines up in a terminal.
        std::string caret;
        for (uint32_t i = 1; i < loc.col && i - 1 < line.size(); ++i)
            caret += line[i - 1] == '\t' ? '\t' : ' ';
        out << "\n    " << line << "\n    " << caret << "^";
    }
    return out.str();
}

namespace {

const char* fileKind(mode_t m) {
    if (S_ISDIR(m)) return "a folder";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISFIFO(m)) return "a pipe (FIFO)";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

}  // namespace

bool readRegularFile(const std::string& path, size_t limit, std::string* out, std::string* error) {
    // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then tells what was opened.
    const int fd = open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        *error = "cannot open '" + path + "': " + std::strerror(errno);
        return false;
    }
    struct stat st {};
    if (fstat(fd, &st) != 0) {
        *error = "cannot open '" + path + "': " + std::strerror(errno);
        close(fd);
        return false;
    }
    if (!S_ISREG(st.st_mode)) {
        *error = "'" + path + "' is " + fileKind(st.st_mode) +
                 (S_ISDIR(st.st_mode) ? ", not a file" : ", not a regular file");
        close(fd);
        return false;
    }
    auto tooLarge = [&] {
        *error =
            "'" + path + "' is larger than the limit of " + std::to_string(limit >> 20) + " MiB";
        close(fd);
        return false;
    };
    if (static_cast<unsigned long long>(st.st_size) > limit) return tooLarge();
    std::string text;
    text.resize(static_cast<size_t>(st.st_size));
    size_t got = 0;
    char extra[4096];
    for (;;) {
        // Read into the string while it has room, then into `extra`: the file may grow.
        char* at = got < text.size() ? &text[got] : extra;
        const size_t room = got < text.size() ? text.size() - got : sizeof extra;
        const ssize_t n = read(fd, at, room);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            *error = "cannot read '" + path + "': " + std::strerror(errno);
            close(fd);
            return false;
        }
        if (n == 0) break;
        if (at == extra) {
            if (got + static_cast<size_t>(n) > limit) return tooLarge();
            text.append(extra, static_cast<size_t>(n));
        }
        got += static_cast<size_t>(n);
    }
    close(fd);
    text.resize(got);
    *out = std::move(text);
    return true;
}

std::string readFile(const std::string& path, const Loc& from) {
    std::string text, error;
    if (!readRegularFile(path, kMaxSourceBytes, &text, &error)) throw CompileError(from, error);
    return text;
}

}  // namespace facet
