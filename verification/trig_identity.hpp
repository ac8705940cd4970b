#pragma once
/// @file
/// Exact proofs of the O2 identities (docs/theory.md §2.7, §6.2): T₁ᵀT₁ = T₁T₁ᵀ = I and
/// det T₁ = 1 at every attitude, for the project's own CalcRotationT1.
///
/// CalcRotationT1 is instantiated with a symbolic scalar, TrigPoly: a polynomial in
/// c_θ, s_θ, c_ψ, s_ψ with integer coefficients. Two angle symbols are passed, and
/// math::cos/sin of a symbol return its cosine/sine variable. Each entry of T₁ᵀT₁ − I is
/// then a polynomial. It is reduced modulo s² = 1 − c² (for both angles) to a normal form,
/// linear in s. The identity holds for all angles exactly when every normal form is the
/// zero polynomial. This is an algebraic proof, with no rounding and no box.

#include <array>
#include <map>
#include <string>

#include <Eigen/Core>

#include "common/interval.hpp"
#include "common/math.hpp"

namespace auvform {
namespace verification {

/// A polynomial in (c_θ, s_θ, c_ψ, s_ψ) with integer coefficients, or an angle symbol.
class TrigPoly {
 public:
  using Monomial = std::array<int, 4>;  ///< exponents of c_θ, s_θ, c_ψ, s_ψ

  TrigPoly() = default;
  /// An integer constant (throws std::invalid_argument for a non-integer value).
  TrigPoly(double constant);  // NOLINT(runtime/explicit)
  /// The angle symbol θ (0) or ψ (1): only its cos and sin are defined.
  static TrigPoly Angle(int which);
  /// One variable: 0 c_θ, 1 s_θ, 2 c_ψ, 3 s_ψ.
  static TrigPoly Variable(int index);

  /// 0 for θ, 1 for ψ, −1 for a polynomial.
  int angle() const { return angle_; }
  /// Monomial → coefficient (no zero coefficients).
  const std::map<Monomial, long long>& terms() const { return terms_; }

  /// Polynomial arithmetic with exact integer coefficients (the result is never a symbol).
  ///@{
  TrigPoly& operator+=(const TrigPoly& o);
  TrigPoly& operator-=(const TrigPoly& o);
  TrigPoly& operator*=(const TrigPoly& o);
  TrigPoly operator-() const;
  friend TrigPoly operator+(TrigPoly a, const TrigPoly& b) { return a += b; }
  friend TrigPoly operator-(TrigPoly a, const TrigPoly& b) { return a -= b; }
  friend TrigPoly operator*(TrigPoly a, const TrigPoly& b) { return a *= b; }
  ///@}

  /// The normal form modulo s_θ² + c_θ² − 1 and s_ψ² + c_ψ² − 1 (every s exponent ≤ 1).
  TrigPoly Reduced() const;
  /// Whether it is the zero polynomial (as written; reduce first for the identity).
  bool IsZero() const { return terms_.empty(); }
  /// Readable text, e.g. "2*ct*sp - 1".
  std::string ToString() const;

 private:
  void Clean();
  int angle_{-1};
  std::map<Monomial, long long> terms_;
};

/// Where an identity fails: the entry and its nonzero normal form (empty when it holds).
struct IdentityCheck {
  /// Every entry reduced to zero.
  bool holds{false};
  /// "(T1^T T1 - I)(0,1) = ct*sp" for the first failing entry, else "".
  std::string failure;
  /// Entries reduced (9 per matrix identity, 1 for the determinant).
  int entries{0};
};

/// T₁ᵀT₁ = I and T₁T₁ᵀ = I for the production CalcRotationT1.
IdentityCheck CheckRotationOrthonormal();
/// det T₁ = 1 for the production CalcRotationT1.
IdentityCheck CheckRotationDeterminant();
/// The same for any rotation-like builder (tests: a wrong T₁ must fail).
using RotationBuilder = Eigen::Matrix<TrigPoly, 3, 3> (*)(const TrigPoly& theta, const TrigPoly& psi);
/// T₁ᵀT₁ = I and T₁T₁ᵀ = I for `build`, which is called with the angle symbols θ, ψ.
IdentityCheck CheckOrthonormal(RotationBuilder build);

/// cos and sin of an angle symbol (throws for any other TrigPoly).
struct TrigPolyMath {
  static TrigPoly cos(const TrigPoly& x);  ///< the symbol's cosine variable c
  static TrigPoly sin(const TrigPoly& x);  ///< the symbol's sine variable s
};
}  // namespace verification

namespace math {
/// CalcRotationT1's math::cos and math::sin reach TrigPolyMath through the math shim's
/// extension point, resolved where CalcRotationT1<TrigPoly> is instantiated: this header
/// may come before or after controller/transformation.hpp.
template <>
struct ScalarMath<verification::TrigPoly> : verification::TrigPolyMath {};
}  // namespace math
}  // namespace auvform

namespace Eigen {
/// Lets Eigen hold TrigPoly entries (products of T₁ with its transpose).
template <>
struct NumTraits<auvform::verification::TrigPoly>
    : auvform::RealScalarNumTraits<auvform::verification::TrigPoly, 50, 100> {};
}  // namespace Eigen
