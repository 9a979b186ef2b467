#include "facet/source.h"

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

std::string readFile(const std::string& path, const Loc& from) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0)
        throw CompileError(from, "cannot open '" + path + "': " + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) throw CompileError(from, "'" + path + "' is a folder, not a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CompileError(from, "cannot open '" + path + "'");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace facet
