// Source files, positions and the one error type of the generator.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace facet {

/// A loaded source text. `path` is what messages print (as given on the command line, or
/// `<stdlib>/name.facet` for the built-in library).
struct SourceFile {
    std::string path;
    std::string text;
    std::vector<size_t> line_starts;  // byte offset of each line's first character

    SourceFile(std::string p, std::string t);
    /// The text of 1-based line `line`, without its newline.
    std::string lineText(uint32_t line) const;
};

/// A position: file, 1-based line and column (columns count bytes).
struct Loc {
    const SourceFile* file = nullptr;
    uint32_t line = 0;
    uint32_t col = 0;
};

/// Formats `file:line:col: error: message`, the offending line and a caret under the column.
std::string formatDiagnostic(const Loc& loc, const std::string& message);

/// Thrown for any error in the user's input; what() is the fully formatted diagnostic.
class CompileError : public std::runtime_error {
  public:
    CompileError(const Loc& loc, const std::string& message)
        : std::runtime_error(formatDiagnostic(loc, message)), loc_(loc), message_(message) {}
    /// Several errors of one file as one: the first's position and message, and every error's
    /// diagnostic in `what()`, in order, each on its own lines.
    explicit CompileError(const std::vector<CompileError>& errors)
        : std::runtime_error(joined(errors)),
          loc_(errors.front().loc_),
          message_(errors.front().message_) {}
    const Loc& loc() const { return loc_; }
    const std::string& message() const { return message_; }

  private:
    static std::string joined(const std::vector<CompileError>& errors) {
        std::string all;
        for (const CompileError& e : errors) {
            if (!all.empty() && all.back() != '\n') all += '\n';
            all += e.what();
        }
        return all;
    }
    Loc loc_;
    std::string message_;
};

/// The largest source file facet reads (docs/LANGUAGE.md, "Files").
inline constexpr size_t kMaxSourceBytes = size_t(16) << 20;

/// Reads a whole regular file of at most `limit` bytes. A folder, device, FIFO or socket is
/// refused before anything is read (no wait for a FIFO's writer). False with *error
/// ("cannot open 'P': ...", "'P' is a character device, not a regular file", "'P' is larger
/// than the limit of N MiB") otherwise.
bool readRegularFile(const std::string& path, size_t limit, std::string* out, std::string* error);

/// Reads a whole source file (readRegularFile, kMaxSourceBytes); throws CompileError at `from`
/// (the import, or none) when it cannot.
std::string readFile(const std::string& path, const Loc& from);

}  // namespace facet
