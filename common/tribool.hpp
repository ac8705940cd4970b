#pragma once
/// @file
/// Three-valued truth: the result of a comparison that an interval may leave undecided
/// (common/interval.hpp), and of the branch tests of the math shim (common/math.hpp).

namespace auvform {

/// Three-valued truth for comparisons on intervals.
enum class Tribool { kFalse = 0, kTrue = 1, kUnknown = 2 };

inline Tribool operator!(Tribool a) {
  if (a == Tribool::kUnknown) return a;
  return a == Tribool::kTrue ? Tribool::kFalse : Tribool::kTrue;
}
inline Tribool operator&&(Tribool a, Tribool b) {
  if (a == Tribool::kFalse || b == Tribool::kFalse) return Tribool::kFalse;
  if (a == Tribool::kTrue && b == Tribool::kTrue) return Tribool::kTrue;
  return Tribool::kUnknown;
}
inline Tribool operator||(Tribool a, Tribool b) {
  if (a == Tribool::kTrue || b == Tribool::kTrue) return Tribool::kTrue;
  if (a == Tribool::kFalse && b == Tribool::kFalse) return Tribool::kFalse;
  return Tribool::kUnknown;
}
inline Tribool ToTribool(bool b) { return b ? Tribool::kTrue : Tribool::kFalse; }

}  // namespace auvform
