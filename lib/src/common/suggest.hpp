#pragma once
// Text helpers of the strict readers' messages: the line and column of a byte offset, and the
// nearest valid key to a misspelt one. The same functions are declared publicly in
// flextrack/scene/scene.hpp (tests and the study reader use them from there). Internal to
// the library: not installed.

#include <cstddef>
#include <string>
#include <vector>

namespace flextrack {

/// Convert a byte offset (0-based) of `text` into 1-based line and column.
void lineColumn(const std::string& text, std::size_t offset, int& line, int& column);

/// Levenshtein edit distance between two strings.
int editDistance(const std::string& a, const std::string& b);

/// The candidate nearest to `word` by edit distance, or "" if none is close (distance more
/// than max(2, |word| / 3)).
std::string nearestKey(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace flextrack
