// Writing output files: every file facet writes appears whole or not at all.
#pragma once

#include <string>

namespace facet {

/// Writes `contents` to `path` atomically (temporary file in the same folder, then rename),
/// creating parent folders. Returns false and sets `error` on failure.
bool writeFileAtomic(const std::string& path, const std::string& contents, std::string* error);

}  // namespace facet
