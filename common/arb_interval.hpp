#pragma once
/// @file
/// The checker's second arithmetic (docs/theory.md §9.7): an interval scalar whose every
/// rounding is done by the Arb library (libflint-arb), not by the FPU's rounding mode or
/// by libm.
///
/// - Endpoints are doubles; + − × ÷ and √ are computed by Arb's arf functions with
///   directed rounding (down for the lower end, up for the upper one); a product or
///   quotient takes only the endpoint pairs its operands' signs select (two, four when
///   both factors of a product straddle zero).
/// - Elementary functions are Arb ball functions (arb_tanh, arb_exp, arb_sin, ...), whose
///   error bounds are proven, evaluated at exact endpoints. The result is rounded outward
///   to doubles. Monotone functions are taken at the endpoints; sin and cos (one
///   arb_sin_cos per endpoint, the last few kept per thread) add ±1 where the interval may
///   hold an extremum (decided with Arb's enclosure of π, in the directed arithmetic above).
/// - Decimal constants are parsed by arb_set_str.
///
/// So the results are at least as tight as `Interval`'s (same operations, same outward
/// rounding to double, elementary functions within 1 ulp instead of 4). A leaf that
/// `Interval` proves is proved here too, unless `Interval` was wrong. Only this header's
/// .cpp includes arb.h.
///
/// The interface mirrors `Interval`'s, so the same templated predicate source runs under
/// both (verification/recipes.hpp). Comparisons return a Tribool.

#include <Eigen/Core>

#include <cmath>
#include <iosfwd>
#include <limits>
#include <string>
#include <type_traits>

#include "common/interval.hpp"
#include "common/tribool.hpp"

namespace auvform {

class ArbInterval {
 public:
  ArbInterval() = default;
  /// A point interval holding exactly the given binary value (an integer beyond 2^53 is
  /// enclosed by its two neighbours).
  template <class U, std::enable_if_t<std::is_arithmetic_v<U>, int> = 0>
  ArbInterval(U value) {  // NOLINT(runtime/explicit)
    const Interval exact(value);
    lo_ = exact.lower();
    hi_ = exact.upper();
  }
  /// [lo, hi]; throws std::invalid_argument when lo > hi or either is NaN.
  ArbInterval(double lo, double hi);
  /// The same endpoints as `x` (exact).
  explicit ArbInterval(const Interval& x) : lo_(x.lower()), hi_(x.upper()) {}

  /// Outward enclosure of a decimal written as text ("0.2785"), parsed by Arb.
  static ArbInterval FromDecimal(const std::string& text);
  /// The hull of the double x and of the decimal it prints as (as EncloseDecimalAndBinary).
  static ArbInterval DecimalAndBinary(double x);
  /// Arb's enclosure of π, rounded outward to doubles.
  static ArbInterval Pi();
  static ArbInterval Whole() {
    return ArbInterval(-std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::infinity());
  }

  double lower() const { return lo_; }
  double upper() const { return hi_; }
  /// The midpoint (as `Interval::mid`, a double near the centre; not an enclosure).
  double mid() const;
  /// hi − lo rounded up.
  double width() const;
  double mag() const { return std::max(std::fabs(lo_), std::fabs(hi_)); }
  bool is_point() const { return lo_ == hi_; }
  bool contains(double x) const { return lo_ <= x && x <= hi_; }

  ArbInterval& operator+=(const ArbInterval& o);
  ArbInterval& operator-=(const ArbInterval& o);
  ArbInterval& operator*=(const ArbInterval& o);
  ArbInterval& operator/=(const ArbInterval& o);
  ArbInterval operator-() const { return Raw(-hi_, -lo_); }
  ArbInterval operator+() const { return *this; }

  friend ArbInterval operator+(ArbInterval a, const ArbInterval& b) { return a += b; }
  friend ArbInterval operator-(ArbInterval a, const ArbInterval& b) { return a -= b; }
  friend ArbInterval operator*(ArbInterval a, const ArbInterval& b) { return a *= b; }
  friend ArbInterval operator/(ArbInterval a, const ArbInterval& b) { return a /= b; }

  /// [lo, hi] without the ordering check (internal: both already outward-rounded).
  static ArbInterval Raw(double lo, double hi) {
    ArbInterval r;
    r.lo_ = lo;
    r.hi_ = hi;
    return r;
  }

 private:
  double lo_{0.0};
  double hi_{0.0};
};

std::ostream& operator<<(std::ostream& os, const ArbInterval& x);

inline Tribool Less(const ArbInterval& a, const ArbInterval& b) {
  if (a.upper() < b.lower()) return Tribool::kTrue;
  if (a.lower() >= b.upper()) return Tribool::kFalse;
  return Tribool::kUnknown;
}
inline Tribool LessEqual(const ArbInterval& a, const ArbInterval& b) {
  if (a.upper() <= b.lower()) return Tribool::kTrue;
  if (a.lower() > b.upper()) return Tribool::kFalse;
  return Tribool::kUnknown;
}
inline ArbInterval Hull(const ArbInterval& a, const ArbInterval& b) {
  return ArbInterval(std::min(a.lower(), b.lower()), std::max(a.upper(), b.upper()));
}
inline ArbInterval Intersect(const ArbInterval& a, const ArbInterval& b) {
  return ArbInterval(std::max(a.lower(), b.lower()), std::min(a.upper(), b.upper()));
}
inline ArbInterval min(const ArbInterval& a, const ArbInterval& b) {
  return ArbInterval(std::min(a.lower(), b.lower()), std::min(a.upper(), b.upper()));
}
inline ArbInterval max(const ArbInterval& a, const ArbInterval& b) {
  return ArbInterval(std::max(a.lower(), b.lower()), std::max(a.upper(), b.upper()));
}

// Elementary functions, with the domains and throws of Interval's.
ArbInterval abs(const ArbInterval& a);
ArbInterval sqrt(const ArbInterval& a);
ArbInterval square(const ArbInterval& a);
ArbInterval exp(const ArbInterval& a);
ArbInterval expm1(const ArbInterval& a);
ArbInterval log(const ArbInterval& a);
ArbInterval log1p(const ArbInterval& a);
ArbInterval tanh(const ArbInterval& a);
ArbInterval atanh(const ArbInterval& a);
ArbInterval acosh(const ArbInterval& a);
ArbInterval sinh(const ArbInterval& a);
ArbInterval cosh(const ArbInterval& a);
ArbInterval sin(const ArbInterval& a);
ArbInterval cos(const ArbInterval& a);
ArbInterval Sigmoid(const ArbInterval& a);

}  // namespace auvform

namespace Eigen {
/// Lets Eigen hold ArbInterval entries (an operation is a library call: costlier).
template <>
struct NumTraits<auvform::ArbInterval> : auvform::RealScalarNumTraits<auvform::ArbInterval, 16, 32> {};
}  // namespace Eigen
