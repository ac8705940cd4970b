#pragma once
/// @file
/// The split tree of a branch-and-bound run as a compact, re-checkable string.
///
/// Preorder over the nodes: a split node is the character of the bisected dimension
/// ('0'..'9' for dimensions 0-9, 'a'..'z' for 10-35; SplitChar), followed by its lower and
/// then its upper child; a leaf is one upper-case letter:
///   T  proved by the interval evaluation       H  proved by the tangent handler
///   F  refuted on the whole box                U  undecided (budget, width or depth)
/// Children are [lo, mid] and [mid, hi] with mid = SplitPoint(lo, hi), so rebuilding the
/// leaves from the domain is exact and the leaves cover the domain by construction.

#include <string>
#include <utility>
#include <vector>

#include "common/interval.hpp"

namespace auvform {
namespace verification {

/// An n-D box: one interval per dimension.
using Box = std::vector<Interval>;

/// How a leaf was decided; the value is its letter in the split tree (T, H, F, U).
enum class LeafKind : char { kProved = 'T', kTangent = 'H', kRefuted = 'F', kUndecided = 'U' };

/// One leaf of a split tree.
struct Leaf {
  /// Its box.
  Box box;
  /// How it was decided.
  LeafKind kind{LeafKind::kUndecided};
  double slack{0.0};  ///< certified slack lower bound for T/H leaves
  /// Number of splits from the domain to it.
  int depth{0};
};

/// Most dimensions a split tree can have (a split is one character '0'..'9', 'a'..'z').
inline constexpr int kMaxTreeDimensions = 36;

/// The split tree's character for a split of dimension `dim` (0..35).
inline char SplitChar(int dim) { return static_cast<char>(dim < 10 ? '0' + dim : 'a' + (dim - 10)); }

/// The dimension a split character names, or -1 when `c` is no split character.
inline int SplitDimOf(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'z') return 10 + (c - 'a');
  return -1;
}

/// The bisection point 0.5·lo + 0.5·hi in round-to-nearest (no overflow), identical in
/// the search and in the checker.
double SplitPoint(double lo, double hi);

/// The two halves of `box` along `dim`. Throws std::invalid_argument if the side cannot
/// be split (its midpoint equals an end).
std::pair<Box, Box> SplitBox(const Box& box, int dim);

/// True when the side `dim` of `box` has a midpoint strictly inside it.
bool CanSplit(const Box& box, int dim);

/// Rebuilds the leaves (box and kind; slack and depth filled with 0 / depth) from a tree.
/// Throws std::invalid_argument naming the position for a malformed tree (unknown
/// character, dimension out of range, truncated or trailing characters).
std::vector<Leaf> ReplayTree(const Box& domain, const std::string& tree);

}  // namespace verification
}  // namespace auvform
