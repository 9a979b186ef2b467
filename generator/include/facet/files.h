// Writing output files: every file facet writes appears whole or not at all.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace facet {

/// Temporaries (NAME.tmp.PID) of a process that is gone, or older than this, are removed.
inline constexpr long kStaleTemporarySeconds = 3600;

/// Writes `contents` to `path` atomically (temporary file PATH.tmp.PID in the same folder, then
/// rename), creating parent folders. Stale temporaries of `path` from killed runs are removed.
/// Returns false and sets `error` on failure.
bool writeFileAtomic(const std::string& path, const std::string& contents, std::string* error);

/// writeFileAtomic, unless `path` already holds exactly `contents`: then the file is left as it
/// is, time stamp included (a build step whose output did not change reruns nothing after it).
bool writeFileIfChanged(const std::string& path, const std::string& contents, std::string* error);

/// The whole of the file at `path` into *out; false where it cannot be opened or read.
bool readFileText(const std::string& path, std::string* out);

struct FileContents {
    std::string path;  // relative to the set's folder: "glsl/x.comp", "cpp/x.h", ...
    std::string contents;
};

/// Writes a set of files under `dir` all or nothing. The set is written into DIR.tmp.PID beside
/// `dir`, then moved into place:
///  - `dir` absent: renamed to `dir`;
///  - `dir` holding nothing but the set's top-level entries (an earlier emit of the same
///    targets): exchanged with `dir` in one step (renameat2 RENAME_EXCHANGE);
///  - `dir` holding other things too: each top-level entry of the set (glsl/, cpp/, ...) is
///    exchanged whole, one after another; the other entries stay untouched.
/// A file whose content is unchanged keeps its time stamp (it is linked into the new set, not
/// rewritten), so a build that depends on it does not rerun.
/// Either way a top-level entry of the set is replaced whole: files an earlier run wrote there
/// and this set lacks are gone. An interrupted run leaves either the old or the new entries
/// (and DIR.tmp.PID, removed by the next run). False with *error on failure.
bool writeFileSetAtomic(const std::string& dir, const std::vector<FileContents>& files,
                        std::string* error);

/// Removes DIR/PREFIX.tmp.PID entries (files or folders) whose process is gone or that are
/// older than kStaleTemporarySeconds. Returns how many were removed.
size_t removeStaleTemporaries(const std::string& dir, const std::string& prefix);

/// Removes a file or a folder with everything in it (never follows links). True if it is gone.
bool removeTree(const std::string& path);

}  // namespace facet
