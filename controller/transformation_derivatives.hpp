#pragma once
/// @file
/// Vector–Jacobian products of controller/transformation.hpp (theory §2), beside the
/// functions they transpose: T₁(θ, ψ), the output point ζ and its velocity ζ̇, and
/// τ_c = Jᵀτ_ζ,c. Double only; each is checked against forward-mode AutoDiff of its
/// forward function (tests/controller/law_derivatives_test.cpp).

#include "controller/transformation.hpp"
#include "model/auv_dynamics_derivatives.hpp"

namespace auvform {

/// cθ, sθ, cψ, sψ read off T₁ = R_z(ψ) R_y(θ) (the same numbers CalcRotationT1 computed).
inline AttitudeTrig TrigOfT1(const Eigen::Matrix3d& T1) {
  return {T1(2, 2), -T1(2, 0), T1(1, 1), -T1(0, 1)};
}

/// Adds tr(T̄₁ᵀ ∂T₁/∂θ) to theta_bar and tr(T̄₁ᵀ ∂T₁/∂ψ) to psi_bar (T₁ = R_z(ψ) R_y(θ); its
/// entries hold cθ, sθ, cψ, sψ, so no trigonometric function is evaluated again).
inline void AddRotationT1Vjp(const Eigen::Matrix3d& T1, const Eigen::Matrix3d& T1bar,
                             double* theta_bar, double* psi_bar) {
  const double ct = T1(2, 2), st = -T1(2, 0);
  const double cp = T1(1, 1), sp = -T1(0, 1);
  // T₁ = [[cp ct, −sp, st cp], [sp ct, cp, st sp], [−st, 0, ct]].
  *theta_bar += T1bar(0, 0) * (-cp * st) + T1bar(0, 2) * (ct * cp) + T1bar(1, 0) * (-sp * st) +
                T1bar(1, 2) * (ct * sp) + T1bar(2, 0) * (-ct) + T1bar(2, 2) * (-st);
  *psi_bar += T1bar(0, 0) * (-sp * ct) + T1bar(0, 1) * (-cp) + T1bar(0, 2) * (-st * sp) +
              T1bar(1, 0) * (cp * ct) + T1bar(1, 1) * (-sp) + T1bar(1, 2) * (st * cp);
}

/// Adjoint of ζ = η₁ + L T₁e₁ and ζ̇ = T₁ g, g = [u, v + L r, w − L q] (CalcOutputPoint,
/// CalcOutputVelocity with T₁ = CalcRotationT1(θ, ψ)) given ζ̄, ζ̇̄ and whatever adjoint of T₁
/// the caller already holds (T1bar): adds to the plant adjoint x_bar.
inline void AddOutputVjp(const PlantState<double>& x, const Eigen::Matrix3d& T1, double L,
                         const Eigen::Vector3d& zeta_bar, const Eigen::Vector3d& zeta_dot_bar,
                         Eigen::Matrix3d T1bar, double* x_bar) {
  using namespace plant;
  const Eigen::Vector3d g = CalcOutputBodyVelocity(x, L);
  for (int k = 0; k < 3; ++k) {
    x_bar[kX + k] += zeta_bar[k];
    T1bar(k, 0) += L * zeta_bar[k];
  }
  T1bar += zeta_dot_bar * g.transpose();
  const Eigen::Vector3d gbar = T1.transpose() * zeta_dot_bar;
  x_bar[kU] += gbar[0];
  x_bar[kV] += gbar[1];
  x_bar[kR] += L * gbar[1];
  x_bar[kW] += gbar[2];
  x_bar[kQ] -= L * gbar[2];
  AddRotationT1Vjp(T1, T1bar, &x_bar[kTheta], &x_bar[kPsi]);
}

/// Adjoint of τ_c = CalcBodyTorque(T₁, τ_ζ, L) = [a₁, −L a₃, L a₂], a = T₁ᵀ τ_ζ, given τ̄_c:
/// sets tau_zeta_bar to τ̄_ζ and T1bar to T̄₁ (both overwritten).
inline void BodyTorqueVjp(const Eigen::Matrix3d& T1, const Eigen::Vector3d& tau_zeta, double L,
                          const Torque<double>& tau_c_bar, Eigen::Vector3d* tau_zeta_bar,
                          Eigen::Matrix3d* T1bar) {
  const Eigen::Vector3d abar(tau_c_bar[0], L * tau_c_bar[2], -L * tau_c_bar[1]);
  *tau_zeta_bar = T1 * abar;
  *T1bar = tau_zeta * abar.transpose();
}

}  // namespace auvform
