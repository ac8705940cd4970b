#pragma once
/// @file
/// Interval enclosures over attitude boxes (θ, ψ) for O2 and O3 (theory §2, §4): the
/// partial derivatives of T₁ = R_z(ψ)R_y(θ), the columns of J = T₁B_L, and mean-value
/// forms F(m) + ∂_θF(X)(Θ − m_θ) + ∂_ψF(X)(Ψ − m_ψ) intersected with the natural
/// enclosure (both contain the true range, so the intersection does too; the mean-value
/// form shrinks quadratically with the box, the natural one only linearly).

#include "common/math.hpp"
#include "controller/transformation.hpp"
#include "verification/split_tree.hpp"

namespace auvform {
namespace verification {

/// ∂T₁/∂θ for T₁ = [[cψcθ, −sψ, sθcψ], [sψcθ, cψ, sθsψ], [−sθ, 0, cθ]].
template <class T>
Mat3<T> CalcRotationT1DTheta(const T& theta, const T& psi) {
  const T ct = math::cos(theta), st = math::sin(theta);
  const T cp = math::cos(psi), sp = math::sin(psi);
  Mat3<T> D;
  D << -cp * st, T(0.0), ct * cp,
       -sp * st, T(0.0), ct * sp,
       -ct, T(0.0), -st;
  return D;
}

/// ∂T₁/∂ψ.
template <class T>
Mat3<T> CalcRotationT1DPsi(const T& theta, const T& psi) {
  const T ct = math::cos(theta), st = math::sin(theta);
  const T cp = math::cos(psi), sp = math::sin(psi);
  Mat3<T> D;
  D << -sp * ct, -cp, -st * sp,
       cp * ct, -sp, st * cp,
       T(0.0), T(0.0), T(0.0);
  return D;
}

/// Column k of J = T₁B_L as a linear map of T₁ (so it applies to ∂T₁ too):
/// J(:,0) = T₁(:,0), J(:,1) = −L T₁(:,2), J(:,2) = L T₁(:,1); τ_c,k = J(:,k)ᵀ τ_ζ,c.
template <class T>
Vec3<T> JacobianColumn(const Mat3<T>& t1, int k, double L) {
  if (k == 0) return t1.col(0);
  if (k == 1) return Vec3<T>(t1.col(2) * T(-L));
  return Vec3<T>(t1.col(1) * T(L));
}

/// The point box at the midpoint of an attitude box.
template <class I>
std::vector<I> MidBox(const std::vector<I>& b) {
  return {I(SplitPoint(b[0].lower(), b[0].upper())), I(SplitPoint(b[1].lower(), b[1].upper()))};
}

/// Entry (i, j) of the Gram matrix P = T₁ᵀT₁ over an attitude box, natural ∩ mean value
/// (∂P = ∂T₁ᵀT₁ + T₁ᵀ∂T₁ over the box), without the other eight entries. Each sum is the one
/// Eigen's small product forms for that entry (tested bit for bit against the matrix
/// expressions). Instantiated for Interval and ArbInterval (the checker's second arithmetic).
template <class I>
I EncloseGramEntry(const std::vector<I>& b, int i, int j);

/// Enclosure of Σ_j w_j |J_jk| + n·‖J(:,k)‖₂ over an attitude box, for weights w ≥ 0 and
/// n ≥ 0: the sup of |τ_c,k| over τ_ζ,c ∈ box(w) ⊕ ball(n) (theory §4, O3). The norm is
/// taken from EncloseGramEntry (‖J(:,k)‖² = ℓ_k² P_ii), not from the identity P = I.
template <class I>
I EncloseTorqueBound(const std::vector<I>& b, int k, double L, const Vec3<I>& w, const I& n);

/// The dimension (0: θ, 1: ψ) with the larger smear Σ_j w_j |∂J_jk/∂x_d(X)| · width_d, so
/// a bound that does not depend on θ (τ_r) is never split in θ; falls back to the other
/// dimension when the chosen one cannot be split.
int TorqueSplitDimension(const Box& b, int k, double L, const Vec3<Interval>& w);

/// The same in floating point at one attitude.
double TorqueBound(double theta, double psi, int k, double L, const Eigen::Vector3d& w, double n);

}  // namespace verification
}  // namespace auvform
