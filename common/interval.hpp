#pragma once
/// @file
/// Outward-rounded interval scalar for rigorous enclosures (theory §9).
///
/// Arithmetic (+ − × ÷, sqrt) comes from Boost.Interval with the results of its default
/// policy for double, `save_state<rounded_arith_opp<double>>`, which theory §9 found correct
/// under g++ -O2 with -frounding-math; common/interval_rounding.hpp computes them bit for bit
/// without a rounding-mode switch per operation. Boost's transcendental functions are NOT rigorous, so this
/// file evaluates them with libm in round-to-nearest and then widens each endpoint outward
/// by kTranscUlps units in the last place (nextafter). glibc documents a maximal error of
/// at most 2 ulp for exp, log, sin, cos, tanh, atanh, acosh on x86_64 (manual "Errors in
/// Math Functions"); we widen by 4 ulp for a safety factor of 2. Monotone functions are
/// evaluated at the endpoints; sin and cos are period-aware (an enclosed extremum adds ±1).
///
/// The wrapper type exists because raw boost intervals make
/// `Eigen::Matrix<interval> * vector` ambiguous (theory §9): its converting constructor
/// accepts only arithmetic types, and Eigen::NumTraits is specialised for it below.
///
/// Comparisons never return a plain bool: they return a Tribool, and the caller decides
/// what an undecided comparison means (hull both branches, or INCONCLUSIVE for that box).

#include <boost/numeric/interval.hpp>

#include <Eigen/Core>

#include <cmath>
#include <iosfwd>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "common/interval_rounding.hpp"
#include "common/tribool.hpp"

namespace auvform {

/// Ulps of outward widening applied to every libm endpoint (see file comment).
inline constexpr int kTranscUlps = 4;

class Interval {
 public:
  /// Boost's interval with its default checking and NearestRounding (interval_rounding.hpp).
  using Base = boost::numeric::interval<
      double, boost::numeric::interval_lib::policies<interval_detail::NearestRounding,
                                                     boost::numeric::interval_lib::checking_strict<double>>>;

  Interval() : iv_(0.0) {}
  /// A point interval holding exactly the given binary value. Use FromDecimal for a
  /// decimal constant such as 0.1, which has no exact binary value.
  /// An integer beyond 2^53 that has no exact double is enclosed by its two neighbours.
  template <class U, std::enable_if_t<std::is_arithmetic_v<U>, int> = 0>
  Interval(U value) : iv_(FromArithmetic(value)) {}  // NOLINT(runtime/explicit)
  /// [lo, hi]; throws std::invalid_argument when lo > hi or either is NaN.
  Interval(double lo, double hi) : iv_(CheckedBounds(lo, hi)) {}
  explicit Interval(const Base& base) : iv_(base) {}

  /// Outward enclosure of a decimal number written as text, e.g. "0.1" or "-3.25e-2".
  /// The result is a point only when the decimal is exactly representable.
  static Interval FromDecimal(const std::string& text);
  /// Parses "x" (decimal text, enclosed outward) or "[lo, hi]" (each bound outward).
  static Interval Parse(const std::string& text);
  /// EncloseDecimalAndBinary(x), under the name generic code shares with ArbInterval.
  static Interval DecimalAndBinary(double x);
  static Interval Whole() {
    return Interval(-std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity());
  }
  /// An enclosure of π.
  static Interval Pi() {
    return Interval(3.141592653589793, 3.1415926535897936);  // [RD(π), RU(π)]
  }

  double lower() const { return iv_.lower(); }
  double upper() const { return iv_.upper(); }
  double mid() const { return boost::numeric::median(iv_); }
  double width() const { return boost::numeric::width(iv_); }
  double mag() const { return std::max(std::fabs(lower()), std::fabs(upper())); }
  bool is_point() const { return lower() == upper(); }
  bool contains(double x) const { return lower() <= x && x <= upper(); }
  bool contains(const Interval& o) const { return lower() <= o.lower() && o.upper() <= upper(); }
  const Base& base() const { return iv_; }

  Interval& operator+=(const Interval& o) { iv_ += o.iv_; return *this; }
  Interval& operator-=(const Interval& o) { iv_ -= o.iv_; return *this; }
  Interval& operator*=(const Interval& o) { iv_ *= o.iv_; return *this; }
  Interval& operator/=(const Interval& o) { iv_ /= o.iv_; return *this; }
  Interval operator-() const { return Interval(-iv_); }
  Interval operator+() const { return *this; }

  friend Interval operator+(const Interval& a, const Interval& b) { return Interval(a.iv_ + b.iv_); }
  friend Interval operator-(const Interval& a, const Interval& b) { return Interval(a.iv_ - b.iv_); }
  friend Interval operator*(const Interval& a, const Interval& b) { return Interval(a.iv_ * b.iv_); }
  friend Interval operator/(const Interval& a, const Interval& b) { return Interval(a.iv_ / b.iv_); }

 private:
  template <class U>
  static Base FromArithmetic(U value) {
    const double d = static_cast<double>(value);
    if constexpr (std::is_integral_v<U>) {
      if (static_cast<long double>(d) != static_cast<long double>(value)) {
        return Base(std::nextafter(d, -std::numeric_limits<double>::infinity()),
                    std::nextafter(d, std::numeric_limits<double>::infinity()));
      }
    }
    return Base(d);
  }
  static Base CheckedBounds(double lo, double hi) {
    if (!(lo <= hi)) {
      throw std::invalid_argument("Interval: lower bound " + std::to_string(lo) +
                                  " exceeds upper bound " + std::to_string(hi));
    }
    return Base(lo, hi);
  }
  Base iv_;
};

std::ostream& operator<<(std::ostream& os, const Interval& x);

/// Certain comparisons: kTrue when it holds for every pair of points, kFalse when it
/// fails for every pair, kUnknown otherwise.
inline Tribool Less(const Interval& a, const Interval& b) {
  if (a.upper() < b.lower()) return Tribool::kTrue;
  if (a.lower() >= b.upper()) return Tribool::kFalse;
  return Tribool::kUnknown;
}
inline Tribool LessEqual(const Interval& a, const Interval& b) {
  if (a.upper() <= b.lower()) return Tribool::kTrue;
  if (a.lower() > b.upper()) return Tribool::kFalse;
  return Tribool::kUnknown;
}

inline Interval Hull(const Interval& a, const Interval& b) {
  return Interval(std::min(a.lower(), b.lower()), std::max(a.upper(), b.upper()));
}
inline Interval Intersect(const Interval& a, const Interval& b) {
  return Interval(std::max(a.lower(), b.lower()), std::min(a.upper(), b.upper()));
}

namespace interval_detail {
inline double Down(double x, int ulps = kTranscUlps) {
  if (std::isnan(x)) return -std::numeric_limits<double>::infinity();
  for (int i = 0; i < ulps; ++i) x = std::nextafter(x, -std::numeric_limits<double>::infinity());
  return x;
}
inline double Up(double x, int ulps = kTranscUlps) {
  if (std::isnan(x)) return std::numeric_limits<double>::infinity();
  for (int i = 0; i < ulps; ++i) x = std::nextafter(x, std::numeric_limits<double>::infinity());
  return x;
}
/// Encloses an increasing function f on [a.lower, a.upper].
template <class F>
Interval Increasing(const Interval& a, F f) {
  return Interval(Down(f(a.lower())), Up(f(a.upper())));
}
}  // namespace interval_detail

// Rigorous elementary functions (outward-widened libm, see the file comment).
inline Interval abs(const Interval& a) { return Interval(boost::numeric::abs(a.base())); }
inline Interval sqrt(const Interval& a) {
  if (a.upper() < 0) throw std::domain_error("sqrt of a negative interval");
  const double lo = std::max(a.lower(), 0.0);
  return Interval(std::max(0.0, interval_detail::Down(std::sqrt(lo), 1)),
                  interval_detail::Up(std::sqrt(a.upper()), 1));
}
inline Interval square(const Interval& a) { return Interval(boost::numeric::square(a.base())); }
inline Interval exp(const Interval& a) {
  Interval r = interval_detail::Increasing(a, [](double x) { return std::exp(x); });
  return Interval(std::max(0.0, r.lower()), r.upper());
}
inline Interval expm1(const Interval& a) {
  Interval r = interval_detail::Increasing(a, [](double x) { return std::expm1(x); });
  return Interval(std::max(-1.0, r.lower()), r.upper());
}
inline Interval log(const Interval& a) {
  if (a.upper() <= 0) throw std::domain_error("log of a non-positive interval");
  const double lo = a.lower() <= 0 ? -std::numeric_limits<double>::infinity()
                                   : interval_detail::Down(std::log(a.lower()));
  return Interval(lo, interval_detail::Up(std::log(a.upper())));
}
inline Interval log1p(const Interval& a) {
  if (a.upper() <= -1) throw std::domain_error("log1p of an interval <= -1");
  const double lo = a.lower() <= -1 ? -std::numeric_limits<double>::infinity()
                                    : interval_detail::Down(std::log1p(a.lower()));
  return Interval(lo, interval_detail::Up(std::log1p(a.upper())));
}
inline Interval tanh(const Interval& a) {
  Interval r = interval_detail::Increasing(a, [](double x) { return std::tanh(x); });
  return Interval(std::max(-1.0, r.lower()), std::min(1.0, r.upper()));
}
inline Interval atanh(const Interval& a) {
  if (a.lower() <= -1 || a.upper() >= 1) throw std::domain_error("atanh outside (-1, 1)");
  return interval_detail::Increasing(a, [](double x) { return std::atanh(x); });
}
inline Interval acosh(const Interval& a) {
  if (a.upper() < 1) throw std::domain_error("acosh of an interval below 1");
  const double lo = std::max(a.lower(), 1.0);
  return Interval(std::max(0.0, interval_detail::Down(std::acosh(lo))),
                  interval_detail::Up(std::acosh(a.upper())));
}
/// sinh, increasing (glibc: at most 2 ulp, widened by kTranscUlps).
inline Interval sinh(const Interval& a) {
  return interval_detail::Increasing(a, [](double x) { return std::sinh(x); });
}
/// cosh: decreasing on (-inf, 0], increasing on [0, inf).
inline Interval cosh(const Interval& a) {
  const double hi = interval_detail::Up(std::max(std::cosh(a.lower()), std::cosh(a.upper())));
  double lo = 1.0;
  if (a.lower() > 0) lo = interval_detail::Down(std::cosh(a.lower()));
  if (a.upper() < 0) lo = interval_detail::Down(std::cosh(a.upper()));
  return Interval(std::max(1.0, lo), hi);
}
Interval sin(const Interval& a);
Interval cos(const Interval& a);
/// Logistic sigmoid 1/(1+e^{-x}), increasing.
inline Interval Sigmoid(const Interval& a) {
  const Interval one(1.0);
  Interval r = one / (one + exp(-a));
  return Interval(std::max(0.0, r.lower()), std::min(1.0, r.upper()));
}
/// The hull of the binary double x and of the decimal number it prints as (its shortest
/// round-trip decimal text). A gain typed as "0.4" in a scenario is stored as the double
/// nearest 0.4; the enclosure holds both, so a bound is valid for the decimal the user
/// wrote and for the value the simulator uses.
Interval EncloseDecimalAndBinary(double x);
inline Interval Interval::DecimalAndBinary(double x) { return EncloseDecimalAndBinary(x); }
/// The shortest decimal text that parses back to exactly x ("0.4", "1e-07", "inf").
std::string ShortestDecimal(double x);

inline Interval min(const Interval& a, const Interval& b) {
  return Interval(std::min(a.lower(), b.lower()), std::min(a.upper(), b.upper()));
}
inline Interval max(const Interval& a, const Interval& b) {
  return Interval(std::max(a.lower(), b.lower()), std::max(a.upper(), b.upper()));
}

}  // namespace auvform

namespace auvform {
/// Eigen's traits for a real scalar class S of the project (Interval, ArbInterval, the
/// symbolic TrigPoly): every role is S itself, and S needs its constructor run.
template <class S, int kAddCost = 4, int kMulCost = 8>
struct RealScalarNumTraits : Eigen::NumTraits<double> {
  /// Eigen's scalar roles, all S.
  ///@{
  using Real = S;
  using NonInteger = S;
  using Nested = S;
  using Literal = S;
  ///@}
  /// Traits and cost estimates for Eigen's expression evaluation.
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = kAddCost,
    MulCost = kMulCost
  };
};
}  // namespace auvform

namespace Eigen {
/// Lets Eigen hold Interval entries.
template <>
struct NumTraits<auvform::Interval> : auvform::RealScalarNumTraits<auvform::Interval> {};
}  // namespace Eigen
