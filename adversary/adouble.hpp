#pragma once
/// @file
/// ADOL-C's taping scalar adouble as a scalar of the closed-loop templates, for the
/// reverse-mode gradient (adversary/reverse.cpp, docs/theory.md §7.3): Eigen's NumTraits and
/// the math shim's extension point (common/math.hpp, ScalarMath). Only the translation unit
/// that tapes includes it; it alone needs ADOL-C's headers.
///
/// Every elementary function is taped as its linearisation at the current point,
/// f(x₀) + f'(x₀)(x − x₀): the value is f(x₀) exactly (x − x₀ is 0), the same as for double,
/// and the derivative is f'(x₀). A tape is therefore valid only at the point it was recorded
/// at; the adversary retapes for every gradient, so it never re-evaluates one elsewhere.

#include <adolc/adouble.h>

#include <Eigen/Core>

#include <type_traits>

#include "common/math.hpp"
#include "common/tribool.hpp"

namespace Eigen {
/// adouble as an Eigen scalar (a real, signed, non-integer number that needs
/// construction).
template <>
struct NumTraits<adouble> : NumTraits<double> {
  using Real = adouble;
  using NonInteger = adouble;
  using Nested = adouble;
  using Literal = adouble;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 3,
    MulCost = 3
  };
};
}  // namespace Eigen

namespace auvform {
namespace adversary {

/// The elementary functions of adouble, linearised; defined in adversary/reverse.cpp.
struct AdoubleMath {
  static double Value(const ::adouble& x);  ///< the value, untaped
/// One linearised elementary function.
#define AUVFORM_MATH_DECLARE_ADOUBLE(NAME, DERIV) static ::adouble NAME(const ::adouble& x);
  AUVFORM_MATH_DIFFERENTIABLE(AUVFORM_MATH_DECLARE_ADOUBLE)
  AUVFORM_MATH_DECLARE_ADOUBLE(abs, -)
  AUVFORM_MATH_DECLARE_ADOUBLE(Sigmoid, -)
  AUVFORM_MATH_DECLARE_ADOUBLE(LogCosh, -)
#undef AUVFORM_MATH_DECLARE_ADOUBLE
  /// Decided on the values: the tape records the branch the double run takes.
  static Tribool Greater(const ::adouble& a, const ::adouble& b);
};

}  // namespace adversary

namespace math {
/// adouble and ADOL-C's expression temporaries (adub, what adouble arithmetic returns):
/// every badouble, with adouble results.
template <class S>
struct ScalarMath<S, std::enable_if_t<std::is_base_of<::badouble, S>::value>>
    : adversary::AdoubleMath {};
}  // namespace math

}  // namespace auvform
