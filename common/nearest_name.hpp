#pragma once
/// @file
/// The nearest of a list of names to a misspelt one (an unknown command or key), for "did you
/// mean" in error messages: the command line's unknown command, and any front end's.

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace auvform {

/// Levenshtein distance between a and b (insertions, deletions, substitutions).
inline std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// The name of `names` nearest to `word`, when it is near enough to be what was meant: at most
/// max(2, |word| / 3) edits, or `word` is a prefix of it (the first such name on a tie).
inline std::optional<std::string> NearestName(const std::string& word,
                                              const std::vector<std::string>& names) {
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& name : names) {
    const std::size_t d = name.rfind(word, 0) == 0 && !word.empty() ? 0 : EditDistance(word, name);
    if (d < best_distance) {
      best = name;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace auvform
