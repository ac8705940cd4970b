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

/// x with `digits` significant digits (printf's %g), as the verdict reasons write numbers.
inline std::string Significant(double x, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, x);
  return buf;
}

/// The scalar type of a tag passed to the generic predicate makers below.
template <class I>
struct As {
  using type = I;  ///< the tagged scalar
};

/// Sets p->evaluate (Interval) and p->evaluate_arb (ArbInterval) from one generic maker:
/// `make(As<I>{})` returns the evaluation for scalar I, a callable on std::vector<I>.
/// Constants the maker computes (β, κ, bounds) are computed in each arithmetic too.
template <class Make>
void SetEvaluate(Predicate* p, Make make) {
  p->evaluate = make(As<Interval>{});
  p->evaluate_arb = make(As<ArbInterval>{});
}

/// The same for the tangent handler.
template <class Make>
void SetTangent(Predicate* p, Make make) {
  p->tangent = make(As<Interval>{});
  p->tangent_arb = make(As<ArbInterval>{});
}

/// "term in [lo, hi]" with the ends of s (6 significant digits), for BoxVerdict::blocking.
template <class I>
std::string Describe(const char* term, const I& s) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%s in [%.6g, %.6g]", term, s.lower(), s.upper());
  return buf;
}

/// Verdict of the claim s ≥ 0 from an enclosure of s (slack = its lower end).
template <class I>
BoxVerdict NonNegative(const I& s, const char* term) {
  if (s.lower() >= 0.0) return {Tribool::kTrue, s.lower(), {}};
  if (s.upper() < 0.0) return {Tribool::kFalse, s.upper(), Describe(term, s)};
  return {Tribool::kUnknown, s.lower(), Describe(term, s)};
}

/// Verdict of the strict claim s > 0.
template <class I>
BoxVerdict Positive(const I& s, const char* term) {
  if (s.lower() > 0.0) return {Tribool::kTrue, s.lower(), {}};
  if (s.upper() <= 0.0) return {Tribool::kFalse, s.upper(), Describe(term, s)};
  return {Tribool::kUnknown, s.lower(), Describe(term, s)};
}

/// tanh x / x over |x| ≤ δ ≤ √3 lies in [1 − δ²/3, 1]. Proof: for y ≥ 0,
/// (y − tanh y)' = tanh²y ≥ 0 gives tanh y ≤ y, and (tanh y − y + y³/3)' = y² − tanh²y ≥ 0
/// gives tanh y ≥ y − y³/3; both sides are odd.
template <class I = Interval>
I TanhOverX(double delta) {
  const I d2 = square(I(delta));
  const I lo = I(1.0) - d2 / I(3.0);
  return I(std::max(0.0, lo.lower()), 1.0);
}

/// ln cosh x / x² over 0 < |x| ≤ δ lies in [½ − δ²/12, ½]: integrate the two bounds of
/// TanhOverX, ln cosh x = ∫₀^|x| tanh.
template <class I = Interval>
I LogCoshOverX2(double delta) {
  const I d2 = square(I(delta));
  const I lo = I(0.5) - d2 / I(12.0);
  return I(std::max(0.0, lo.lower()), 0.5);
}

/// True when 0 ∈ x.
template <class I>
bool ContainsZero(const I& x) { return x.lower() <= 0.0 && 0.0 <= x.upper(); }

}  // namespace verification
}  // namespace auvform
