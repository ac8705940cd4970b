#pragma once
/// @file
/// The math shim (docs/style.md): templated code calls math::tanh, math::Select, math::Value,
/// ... and never compares a scalar in a bare `if`, so the same source runs under double,
/// the rigorous Interval and forward-mode AutoDiff.
///
/// Branches: `math::Greater(a, b)` returns a Tribool. For double and AutoDiff it is
/// decided on the value (AutoDiff differentiates the branch taken, theory §7). For
/// Interval it may be kUnknown; `math::Select` then returns the hull of both branches.

#include <cmath>
#include <type_traits>

#include "common/arb_interval.hpp"
#include "common/scalar.hpp"

namespace auvform {
namespace math {

template <class T>
struct IsInterval : std::false_type {};
template <>
struct IsInterval<Interval> : std::true_type {};
/// The checker's second arithmetic (common/arb_interval.hpp) runs the same templates.
template <>
struct IsInterval<ArbInterval> : std::true_type {};

// ---- the differentiable elementary functions ------------------------------------------
// X(NAME, DERIV) for each function of <cmath> the templates call, with its derivative
// DERIV written in x and f = NAME(x): the one list both derivative scalars expand (forward
// AutoDiff below; a taping scalar of a layer above through ScalarMath, further down).
#define AUVFORM_MATH_DIFFERENTIABLE(X) \
  X(sin, std::cos(x))                   \
  X(cos, -std::sin(x))                  \
  X(exp, f)                             \
  X(log, 1.0 / x)                       \
  X(sqrt, 0.5 / f)                      \
  X(tanh, 1.0 - f * f)                  \
  X(atanh, 1.0 / (1.0 - x * x))         \
  X(acosh, 1.0 / std::sqrt(x * x - 1.0)) \
  X(cosh, std::sinh(x))                 \
  X(sinh, std::cosh(x))                 \
  X(expm1, f + 1.0)                     \
  X(log1p, 1.0 / (1.0 + x))

// ---- value extraction --------------------------------------------------------------
inline double Value(double x) { return x; }
inline double Value(const Interval& x) { return x.mid(); }
inline double Value(const ArbInterval& x) { return x.mid(); }
template <class D>
double Value(const Eigen::AutoDiffScalar<D>& x) { return x.value(); }

/// The value with any derivative or width dropped, as the same scalar type.
template <class T>
T Constant(double x) { return T(x); }

/// The plain (evaluated) AutoDiff type of a possibly expression-valued AutoDiffScalar<D>.
template <class D>
using PlainAutoDiff =
    Eigen::AutoDiffScalar<typename Eigen::internal::remove_all<D>::type::PlainObject>;

// ---- elementary functions ----------------------------------------------------------
// One overload per scalar; AutoDiff applies the chain rule directly (value f(x),
// derivatives f'(x)·dx), so no expression template escapes into the caller.
#define AUVFORM_MATH_UNARY(NAME, DERIV)                                              \
  inline double NAME(double x) { return std::NAME(x); }                              \
  inline Interval NAME(const Interval& x) { return auvform::NAME(x); }               \
  inline ArbInterval NAME(const ArbInterval& x) { return auvform::NAME(x); }         \
  template <class D>                                                                 \
  PlainAutoDiff<D> NAME(const Eigen::AutoDiffScalar<D>& ad) {                        \
    const double x = ad.value();                                                     \
    const double f = std::NAME(x);                                                   \
    (void)f;                                                                         \
    return PlainAutoDiff<D>(f, ad.derivatives() * (DERIV));                          \
  }
AUVFORM_MATH_DIFFERENTIABLE(AUVFORM_MATH_UNARY)
#undef AUVFORM_MATH_UNARY

inline double abs(double x) { return std::fabs(x); }
inline Interval abs(const Interval& x) { return auvform::abs(x); }
inline ArbInterval abs(const ArbInterval& x) { return auvform::abs(x); }
template <class D>
PlainAutoDiff<D> abs(const Eigen::AutoDiffScalar<D>& ad) {
  if (ad.value() < 0) return PlainAutoDiff<D>(-ad.value(), -ad.derivatives());
  return PlainAutoDiff<D>(ad.value(), ad.derivatives());
}

template <class T>
T Square(const T& x) { return x * x; }
inline Interval Square(const Interval& x) { return square(x); }
inline ArbInterval Square(const ArbInterval& x) { return square(x); }

inline double Sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }
inline Interval Sigmoid(const Interval& x) { return auvform::Sigmoid(x); }
inline ArbInterval Sigmoid(const ArbInterval& x) { return auvform::Sigmoid(x); }
template <class D>
PlainAutoDiff<D> Sigmoid(const Eigen::AutoDiffScalar<D>& x) {
  const double s = 1.0 / (1.0 + std::exp(-x.value()));
  return PlainAutoDiff<D>(s, x.derivatives() * (s * (1.0 - s)));
}

/// ln cosh x, written to avoid overflow: |x| + log1p(e^{−2|x|}) − ln 2.
inline double LogCosh(double x) {
  const double a = std::fabs(x);
  return a + std::log1p(std::exp(-2.0 * a)) - std::log(2.0);
}
/// Both interval types: even and increasing in |x|, evaluated on the magnitude range.
template <class I, std::enable_if_t<IsInterval<I>::value, int> = 0>
I LogCosh(const I& x) {
  const I ax = auvform::abs(x);
  static const I ln2 = auvform::log(I(2.0));  // the same enclosure each call, formed once
  I r = ax + auvform::log1p(auvform::exp(I(-2.0) * ax)) - ln2;
  return I(std::max(0.0, r.lower()), r.upper());
}
template <class D>
PlainAutoDiff<D> LogCosh(const Eigen::AutoDiffScalar<D>& x) {
  return PlainAutoDiff<D>(LogCosh(x.value()), x.derivatives() * std::tanh(x.value()));
}

// ---- scalars of the layers above -----------------------------------------------------
/// The extension point for a scalar this layer does not know. Its own layer specialises
/// ScalarMath<S> (a partial specialisation may take a family of types, such as a scalar's
/// expression types) with the static members it needs of Value(x), Greater(a, b), abs,
/// Sigmoid, LogCosh and the functions of AUVFORM_MATH_DIFFERENTIABLE; math::NAME(x) then
/// exists for S exactly where ScalarMath<S>::NAME does (the adversary's reverse-mode taping
/// scalar has them all, verification's symbolic TrigPoly cos and sin). The templates below
/// hand math::tanh(x) and the others to it. They are resolved where a model template is
/// instantiated for S, not where it is defined, so the extension's header may come after
/// the models' (as in a unity batch). The primary template has no members: for the scalars
/// above the templates drop out of overloading.
template <class S, class Enable = void>
struct ScalarMath {};

template <class S>
auto Value(const S& x) -> decltype(ScalarMath<S>::Value(x)) {
  return ScalarMath<S>::Value(x);
}
#define AUVFORM_MATH_EXTENSION(NAME, DERIV)                         \
  template <class S>                                                \
  auto NAME(const S& x) -> decltype(ScalarMath<S>::NAME(x)) {       \
    return ScalarMath<S>::NAME(x);                                  \
  }
AUVFORM_MATH_DIFFERENTIABLE(AUVFORM_MATH_EXTENSION)
AUVFORM_MATH_EXTENSION(abs, -)
AUVFORM_MATH_EXTENSION(Sigmoid, -)
AUVFORM_MATH_EXTENSION(LogCosh, -)
#undef AUVFORM_MATH_EXTENSION
template <class S, class B>
auto Greater(const S& a, const B& b) -> decltype(ScalarMath<S>::Greater(a, b)) {
  return ScalarMath<S>::Greater(a, b);
}

// ---- comparisons and branches --------------------------------------------------------
inline Tribool Greater(double a, double b) { return ToTribool(a > b); }
inline Tribool Greater(const Interval& a, const Interval& b) { return Less(b, a); }
inline Tribool Greater(const ArbInterval& a, const ArbInterval& b) { return Less(b, a); }
template <class D1, class D2>
Tribool Greater(const Eigen::AutoDiffScalar<D1>& a, const Eigen::AutoDiffScalar<D2>& b) {
  return ToTribool(a.value() > b.value());
}
template <class T>
Tribool GreaterEqual(const T& a, const T& b) { return !Greater(b, a); }

inline double Hull(double a, double b) { return a; }  // only reached with a decided branch
inline Interval Hull(const Interval& a, const Interval& b) { return auvform::Hull(a, b); }
inline ArbInterval Hull(const ArbInterval& a, const ArbInterval& b) { return auvform::Hull(a, b); }

/// `cond ? a : b`; an undecided interval condition gives the hull of both.
template <class T>
T Select(Tribool cond, const T& a, const T& b) {
  if (cond == Tribool::kTrue) return a;
  if (cond == Tribool::kFalse) return b;
  if constexpr (IsInterval<T>::value) {
    return auvform::Hull(a, b);
  } else {
    return a;  // unreachable: double and AutoDiff comparisons are always decided
  }
}

/// Clamp to [lo, hi] (actuator saturation). AutoDiff differentiates the branch taken.
template <class T>
T Clamp(const T& x, double lo, double hi) {
  if constexpr (IsInterval<T>::value) {
    return auvform::min(auvform::max(x, T(lo)), T(hi));
  } else {
    const double v = Value(x);
    if (v > hi) return T(hi);
    if (v < lo) return T(lo);
    return x;
  }
}

// ---- vector updates of the RK4 step (model/rk4.hpp) ----------------------------------
template <class T>
using Column = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// out = y + a·k, a a plain coefficient.
template <class T>
void Axpy(const Column<T>& y, double a, const Column<T>& k, Column<T>* out) {
  *out = y + T(a) * k;
}
/// AutoDiff: values and derivatives separately (a has no derivative, so no product rule).
inline void Axpy(const Column<AutoDiff>& y, double a, const Column<AutoDiff>& k,
                 Column<AutoDiff>* out) {
  out->resize(y.size());
  for (Eigen::Index j = 0; j < y.size(); ++j) {
    (*out)[j].value() = y[j].value() + a * k[j].value();
    (*out)[j].derivatives() = y[j].derivatives() + a * k[j].derivatives();
  }
}

/// y += w (k₀ + 2k₁ + 2k₂ + k₃), summed in that order.
template <class T>
void Rk4Combine(double w, const Column<T> k[4], Column<T>* y) {
  *y += T(w) * (k[0] + T(2.0) * k[1] + T(2.0) * k[2] + k[3]);
}
inline void Rk4Combine(double w, const Column<AutoDiff> k[4], Column<AutoDiff>* y) {
  for (Eigen::Index j = 0; j < y->size(); ++j) {
    (*y)[j].value() += w * (k[0][j].value() + 2.0 * k[1][j].value() + 2.0 * k[2][j].value() +
                            k[3][j].value());
    (*y)[j].derivatives() += w * (k[0][j].derivatives() + 2.0 * k[1][j].derivatives() +
                                  2.0 * k[2][j].derivatives() + k[3][j].derivatives());
  }
}

}  // namespace math
}  // namespace auvform
