// "Did you mean": the nearest known name to a misspelt one, for error messages of the language
// and the command line.
#pragma once

#include <string>
#include <vector>

namespace facet {

/// The candidate nearest to `name` by edit distance (insertions, deletions, substitutions and
/// transpositions of neighbours, case-insensitive), if it is near enough to be a likely typo:
/// at most 1 edit for names up to 4 characters, 2 up to 8, 3 beyond. Ties go to the candidate
/// listed first. "" if none is near.
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates);

/// " (did you mean 'x'?)" for the nearest candidate, or "".
std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace facet
