#pragma once
/// @file
/// Boost.Interval's rounding policy for `Interval`: the results of Boost's default policy for
/// double, `save_state<rounded_arith_opp<double>>`, bit for bit, without switching the
/// rounding mode for every operation (those fesetround calls were ~40% of `verify` and of the
/// certificate checker).
///
/// Each directed result is the round-to-nearest result corrected by one ulp when its exact
/// error term says so: RU(x∘y) is RN(x∘y) or its successor, and the sign of the error, computed
/// exactly in round-to-nearest (TwoSum for + and −, fma for × and the remainders of ÷ and
/// sqrt), decides which. These error terms are exact only away from overflow and underflow,
/// and the sign of a zero result is IEEE's, not the error term's. So Boost's own policy runs
/// instead (mode switched upward, the operation, mode restored) for a zero sum or difference,
/// an operand of + or − beyond 2^1000 (or inf, NaN), an operand or result of ×, ÷ or sqrt
/// outside [2^-900, 2^900], and any call while the SSE control register is not in
/// round-to-nearest without flush-to-zero; conversions and rounding to an integer always use
/// it. tests/common/interval_rounding_test.cpp compares both policies bit for bit, edge cases
/// included.

#include <boost/numeric/interval.hpp>

#include <cfenv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__x86_64__) && defined(__SSE2_MATH__)
#include <xmmintrin.h>
#endif

namespace auvform {
namespace interval_detail {

/// Boost's default rounding policy for double, the reference and the fallback.
using BoostRounding = boost::numeric::interval_lib::save_state<boost::numeric::interval_lib::rounded_arith_opp<double>>;

/// True when double arithmetic here rounds to nearest, with no flush-to-zero or
/// denormals-are-zero (then the error terms below are exact).
inline bool NearestMode() {
#if defined(__x86_64__) && defined(__SSE2_MATH__)
  return (_mm_getcsr() & 0xE040u) == 0;  // rounding control (bits 13-14), FTZ (15), DAZ (6)
#else
  return std::fegetround() == FE_TONEAREST;
#endif
}

/// The next double above (up) or below a finite non-zero x (±inf past the largest).
inline double Step(double x, bool up) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits = ((x > 0) == up) ? bits + 1 : bits - 1;  // the magnitude grows or shrinks by one ulp
  std::memcpy(&x, &bits, sizeof bits);
  return x;
}

/// The directed rounding of an exact value v + e, given v = RN(v + e) and e exactly.
inline double Directed(double v, double e, bool up) {
  return (up ? e > 0 : e < 0) ? Step(v, up) : v;
}

/// Whether |x| is in [2^-900, 2^900], far from underflow and overflow.
inline bool Moderate(double x) {
  const double a = std::fabs(x);
  return a >= 0x1p-900 && a <= 0x1p900;
}

/// The directed operations of both policies.
enum class RoundedOp { kAddDown, kAddUp, kMulDown, kMulUp, kDivDown, kDivUp, kSqrtDown, kSqrtUp, kMedian };

/// One operation in Boost's policy (mode switched, operation, mode restored), out of line:
/// inlined, g++ may reuse a round-to-nearest sqrt(x) of the caller inside Boost's
/// directed-mode code (-frounding-math does not order every builtin after fesetround).
[[gnu::noinline]] inline double BoostOp(RoundedOp op, double x, double y) {
  BoostRounding rnd;
  switch (op) {
    case RoundedOp::kAddDown: return rnd.add_down(x, y);
    case RoundedOp::kAddUp: return rnd.add_up(x, y);
    case RoundedOp::kMulDown: return rnd.mul_down(x, y);
    case RoundedOp::kMulUp: return rnd.mul_up(x, y);
    case RoundedOp::kDivDown: return rnd.div_down(x, y);
    case RoundedOp::kDivUp: return rnd.div_up(x, y);
    case RoundedOp::kSqrtDown: return rnd.sqrt_down(x);
    case RoundedOp::kSqrtUp: return rnd.sqrt_up(x);
    case RoundedOp::kMedian: return rnd.median(x, y);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// save_state<rounded_arith_opp<double>>'s results without a rounding-mode switch per
/// operation (see the file comment).
struct NearestRounding {
  /// The policy used inside a scope that already holds the rounding: itself.
  using unprotected_rounding = NearestRounding;

  double add_down(double x, double y) { return Add(x, y, false); }
  double add_up(double x, double y) { return Add(x, y, true); }
  /// Boost's x − y is RU(x − y) and −RU(y − x): those of x + (−y), negation being exact.
  double sub_down(double x, double y) { return Add(x, -y, false); }
  double sub_up(double x, double y) { return Add(x, -y, true); }
  double mul_down(double x, double y) { return Mul(x, y, false); }
  double mul_up(double x, double y) { return Mul(x, y, true); }
  double div_down(double x, double y) { return Div(x, y, false); }
  double div_up(double x, double y) { return Div(x, y, true); }
  double sqrt_down(double x) { return Sqrt(x, false); }
  double sqrt_up(double x) { return Sqrt(x, true); }
  /// Boost computes (x + y) / 2 in round-to-nearest.
  double median(double x, double y) { return NearestMode() ? (x + y) / 2 : BoostOp(RoundedOp::kMedian, x, y); }
  double int_down(double x) { return BoostRounding().int_down(x); }
  double int_up(double x) { return BoostRounding().int_up(x); }
  template <class U>
  double conv_down(const U& v) { return BoostRounding().conv_down(v); }
  template <class U>
  double conv_up(const U& v) { return BoostRounding().conv_up(v); }

 private:
  static double Add(double x, double y, bool up) {
    // |x|, |y| <= 2^1000: no intermediate of TwoSum overflows (and none is inf or NaN).
    const double s = x + y;
    if (!(std::fabs(x) <= 0x1p1000 && std::fabs(y) <= 0x1p1000) || s == 0 || !NearestMode()) {
      return BoostOp(up ? RoundedOp::kAddUp : RoundedOp::kAddDown, x, y);
    }
    const double yy = s - x;  // TwoSum: s + e == x + y exactly
    const double e = (x - (s - yy)) + (y - yy);
    return Directed(s, e, up);
  }
  static double Mul(double x, double y, bool up) {
    const double p = x * y;
    if (!Moderate(p) || !NearestMode()) return BoostOp(up ? RoundedOp::kMulUp : RoundedOp::kMulDown, x, y);
    return Directed(p, std::fma(x, y, -p), up);  // the product's exact error
  }
  static double Div(double x, double y, bool up) {
    const double q = x / y;
    if (!Moderate(q) || !Moderate(x) || !Moderate(y) || !NearestMode()) {
      return BoostOp(up ? RoundedOp::kDivUp : RoundedOp::kDivDown, x, y);
    }
    // x/y - q = r/y with the exact remainder r = x - q·y: its sign times y's is the error's.
    const double r = std::fma(-q, y, x);
    const double sign = r == 0 ? 0.0 : ((r > 0) == (y > 0) ? 1.0 : -1.0);
    return Directed(q, sign, up);
  }
  static double Sqrt(double x, bool up) {
    if (!(x > 0 && Moderate(x)) || !NearestMode()) return BoostOp(up ? RoundedOp::kSqrtUp : RoundedOp::kSqrtDown, x, 0);
    const double s = std::sqrt(x);
    return Directed(s, std::fma(-s, s, x), up);  // x - s² exactly: above s when positive
  }
};

}  // namespace interval_detail
}  // namespace auvform
