#pragma once
/// @file
/// Output transformation of theory §2: the point ζ a distance L ahead of the centre,
/// its Jacobian J = T₁ B_L, the inertia-like matrix M = J⁻ᵀ M₁ J⁻¹ = T₁ Λ_M T₁ᵀ and Ṁ.
/// All functions are templates over the scalar (double, Interval, AutoDiff).

#include "common/math.hpp"
#include "model/auv_params.hpp"
#include "model/auv_state.hpp"

namespace auvform {

/// T₁ = R_z(ψ) R_y(θ) of paper eq. (2) (orthonormal).
template <class T>
Mat3<T> CalcRotationT1(const T& theta, const T& psi) {
  const T ct = math::cos(theta), st = math::sin(theta);
  const T cp = math::cos(psi), sp = math::sin(psi);
  Mat3<T> R;
  R << cp * ct, -sp, st * cp,
       sp * ct, cp, st * sp,
       -st, T(0.0), ct;
  return R;
}

/// [a]× with [a]× b = a × b.
template <class T>
Mat3<T> CrossMatrix(const Vec3<T>& a) {
  Mat3<T> S;
  S << T(0.0), -a[2], a[1],
       a[2], T(0.0), -a[0],
       -a[1], a[0], T(0.0);
  return S;
}

/// ζ = η₁ + L d(θ, ψ), d = [cψ cθ, sψ cθ, −sθ]ᵀ (theory §2) [m].
template <class T>
Vec3<T> CalcOutputPoint(const PlantState<T>& s, double L) {
  const T ct = math::cos(s[plant::kTheta]), st = math::sin(s[plant::kTheta]);
  const T cp = math::cos(s[plant::kPsi]), sp = math::sin(s[plant::kPsi]);
  const T l(L);
  return Vec3<T>(s[plant::kX] + l * cp * ct, s[plant::kY] + l * sp * ct, s[plant::kZ] - l * st);
}

/// ζ = η₁ + L T₁e₁ — the same point from a precomputed T₁ (its first column is d).
template <class T>
Vec3<T> CalcOutputPoint(const Mat3<T>& T1, const PlantState<T>& s, double L) {
  const T l(L);
  return Vec3<T>(s[plant::kX] + l * T1(0, 0), s[plant::kY] + l * T1(1, 0),
                 s[plant::kZ] + l * T1(2, 0));
}

/// g = [u, v + L r, w − L q]ᵀ, so that ζ̇ = T₁ g (theory §2) [m/s].
template <class T>
Vec3<T> CalcOutputBodyVelocity(const PlantState<T>& s, double L) {
  const T l(L);
  return Vec3<T>(s[plant::kU], s[plant::kV] + l * s[plant::kR], s[plant::kW] - l * s[plant::kQ]);
}

/// ζ̇ = T₁ g (theory §2) [m/s].
template <class T>
Vec3<T> CalcOutputVelocity(const Mat3<T>& T1, const PlantState<T>& s, double L) {
  return T1 * CalcOutputBodyVelocity(s, L);
}

/// Body angular velocity Ω = [−r tan θ, q, r]ᵀ with Ṫ₁ = T₁ [Ω]× (theory §2) [rad/s].
template <class T>
Vec3<T> CalcBodyAngularVelocity(const PlantState<T>& s) {
  const T& r = s[plant::kR];
  return Vec3<T>(-r * math::sin(s[plant::kTheta]) / math::cos(s[plant::kTheta]), s[plant::kQ], r);
}

/// B_L = [[1,0,0],[0,0,L],[0,−L,0]] (theory §2).
template <class T>
Mat3<T> CalcBL(double L) {
  Mat3<T> B = Mat3<T>::Zero();
  B(0, 0) = T(1.0);
  B(1, 2) = T(L);
  B(2, 1) = T(-L);
  return B;
}

/// J = T₁ B_L, det J = L² (theory §2).
template <class T>
Mat3<T> CalcJacobian(const Mat3<T>& T1, double L) {
  return T1 * CalcBL<T>(L);
}

/// Λ_M = diag(m11, m66/L², m55/L²) (theory §2).
template <class T, class TP>
Vec3<T> CalcLambdaM(const AuvParams<TP>& p, double L) {
  const T l2 = T(L) * T(L);
  return Vec3<T>(T(p.m11), T(p.m66) / l2, T(p.m55) / l2);
}

/// M = T₁ Λ_M T₁ᵀ (theory §2), symmetric positive definite.
template <class T>
Mat3<T> CalcInertiaM(const Mat3<T>& T1, const Vec3<T>& lambda_m) {
  return T1 * lambda_m.asDiagonal() * T1.transpose();
}

/// Ṁ = T₁ ([Ω]× Λ_M − Λ_M [Ω]×) T₁ᵀ (theory §2).
template <class T>
Mat3<T> CalcInertiaMDot(const Mat3<T>& T1, const Vec3<T>& lambda_m, const Vec3<T>& omega) {
  const Mat3<T> W = CrossMatrix(omega);
  const Mat3<T> L = lambda_m.asDiagonal();
  return T1 * (W * L - L * W) * T1.transpose();
}

/// τ_c = Jᵀ τ_ζ,c: with a = T₁ᵀ τ_ζ,c, τ = [a₁, −L a₃, L a₂] (theory §4) [N, N·m, N·m].
template <class T>
Torque<T> CalcBodyTorque(const Mat3<T>& T1, const Vec3<T>& tau_zeta, double L) {
  const Vec3<T> a = T1.transpose() * tau_zeta;
  return Torque<T>(a[0], T(-L) * a[2], T(L) * a[1]);
}

/// τ_ζ = J⁻ᵀ τ = T₁ B_L⁻ᵀ τ = T₁ [τ_u, τ_r/L, −τ_q/L] (theory §3) [N].
template <class T>
Vec3<T> CalcOutputForce(const Mat3<T>& T1, const Torque<T>& tau, double L) {
  const T inv_l = T(1.0) / T(L);
  return T1 * Vec3<T>(tau[0], tau[2] * inv_l, -tau[1] * inv_l);
}

/// J̇ν + δ̇ = Ṫ₁ g + T₁ [0, v̇, ẇ]ᵀ (theory §2), the part of ζ̈ not driven by ν̇ [m/s²].
template <class T>
Vec3<T> CalcOutputAccelerationBias(const Mat3<T>& T1, const Vec3<T>& omega, const Vec3<T>& g,
                                   const T& v_dot, const T& w_dot) {
  return T1 * (CrossMatrix(omega) * g + Vec3<T>(T(0.0), v_dot, w_dot));
}

}  // namespace auvform
