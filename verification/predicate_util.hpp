#pragma once
/// @file
/// Small helpers shared by the obligation files: turning an interval slack into a box
/// verdict, lifting points to boxes, and the rigorous Taylor enclosures used by the
/// tangent handlers of O1 (theory §6: points where both sides vanish).

#include <cmath>
#include <cstdio>
#include <string>

#include "common/interval.hpp"
#include "verification/branch_and_bound.hpp"

namespace auvform {
namespace verification {

/// "term in [lo, hi]" with the ends of s (6 significant digits), for BoxVerdict::blocking.
inline std::string Describe(const char* term, const Interval& s) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%s in [%.6g, %.6g]", term, s.lower(), s.upper());
  return buf;
}

/// Verdict of the claim s ≥ 0 from an enclosure of s (slack = its lower end).
inline BoxVerdict NonNegative(const Interval& s, const char* term) {
  if (s.lower() >= 0.0) return {Tribool::kTrue, s.lower(), {}};
  if (s.upper() < 0.0) return {Tribool::kFalse, s.upper(), Describe(term, s)};
  return {Tribool::kUnknown, s.lower(), Describe(term, s)};
}

/// Verdict of the strict claim s > 0.
inline BoxVerdict Positive(const Interval& s, const char* term) {
  if (s.lower() > 0.0) return {Tribool::kTrue, s.lower(), {}};
  if (s.upper() <= 0.0) return {Tribool::kFalse, s.upper(), Describe(term, s)};
  return {Tribool::kUnknown, s.lower(), Describe(term, s)};
}

/// tanh x / x over |x| ≤ δ ≤ √3 lies in [1 − δ²/3, 1]. Proof: for y ≥ 0,
/// (y − tanh y)' = tanh²y ≥ 0 gives tanh y ≤ y, and (tanh y − y + y³/3)' = y² − tanh²y ≥ 0
/// gives tanh y ≥ y − y³/3; both sides are odd.
inline Interval TanhOverX(double delta) {
  const Interval d2 = square(Interval(delta));
  const Interval lo = Interval(1.0) - d2 / Interval(3.0);
  return Interval(std::max(0.0, lo.lower()), 1.0);
}

/// ln cosh x / x² over 0 < |x| ≤ δ lies in [½ − δ²/12, ½]: integrate the two bounds of
/// TanhOverX, ln cosh x = ∫₀^|x| tanh.
inline Interval LogCoshOverX2(double delta) {
  const Interval d2 = square(Interval(delta));
  const Interval lo = Interval(0.5) - d2 / Interval(12.0);
  return Interval(std::max(0.0, lo.lower()), 0.5);
}

/// True when 0 ∈ x.
inline bool ContainsZero(const Interval& x) { return x.lower() <= 0.0 && 0.0 <= x.upper(); }

/// The part of x in [0, ∞) and the mirror of its part in (−∞, 0], as one interval
/// [min |x|, max |x|] (for even functions).
inline Interval Magnitude(const Interval& x) { return abs(x); }

}  // namespace verification
}  // namespace auvform
