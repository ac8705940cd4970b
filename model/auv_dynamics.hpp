#pragma once
/// @file
/// 5-DOF underactuated AUV kinematics and dynamics (theory §1, paper eqs. 1–3 with the
/// τ_ww correction in heave) and actuator saturation. Templates over the scalar T.

#include "common/math.hpp"
#include "model/auv_params.hpp"
#include "model/auv_state.hpp"

namespace auvform {

/// Linear plus optional quadratic damping force d x + d_q |x| x of one channel.
template <class T>
T Damping(const T& d, const T& d_quad, const T& x) {
  return d * x + d_quad * math::abs(x) * x;
}

/// Time derivative of the plant state (theory §1).
/// @param tau_applied applied torques τ_s = [τ_u, τ_q, τ_r] (N, N·m, N·m)
/// @param tau_w disturbance [τ_wu, τ_wv, τ_ww, τ_wq, τ_wr] (N, N, N, N·m, N·m)
/// Kinematics ψ̇ = r / cos θ is singular at |θ| = π/2; the simulator stops at θ_max first.
template <class T, class TP>
PlantState<T> CalcPlantDerivative(const AuvParams<TP>& p, const PlantState<T>& s,
                                  const Torque<T>& tau_applied,
                                  const DisturbanceVec<T>& tau_w) {
  using namespace plant;
  const T& th = s[kTheta];
  const T& ps = s[kPsi];
  const T& u = s[kU];
  const T& v = s[kV];
  const T& w = s[kW];
  const T& q = s[kQ];
  const T& r = s[kR];
  const T cth = math::cos(th), sth = math::sin(th);
  const T cps = math::cos(ps), sps = math::sin(ps);

  PlantState<T> ds;
  // Kinematics, eqs. (1)–(2): η̇₁ = T₁ [u, v, w]ᵀ, θ̇ = q, ψ̇ = r / cθ.
  ds[kX] = cps * cth * u - sps * v + sth * cps * w;
  ds[kY] = sps * cth * u + cps * v + sth * sps * w;
  ds[kZ] = -sth * u + cth * w;
  ds[kTheta] = q;
  ds[kPsi] = r / cth;
  // Dynamics, eq. (3), heave driven by τ_ww (theory §1 correction of the excerpt).
  const T m11 = T(p.m11), m22 = T(p.m22), m33 = T(p.m33), m55 = T(p.m55), m66 = T(p.m66);
  ds[kU] = (m22 * v * r - m33 * w * q - Damping(T(p.d11), T(p.d11q), u) + tau_applied[0] -
            tau_w[0]) / m11;
  ds[kV] = (-m11 * u * r - Damping(T(p.d22), T(p.d22q), v) - tau_w[1]) / m22;
  ds[kW] = (m11 * u * q - Damping(T(p.d33), T(p.d33q), w) - tau_w[2]) / m33;
  ds[kQ] = ((m33 - m11) * u * w - Damping(T(p.d55), T(p.d55q), q) -
            T(p.rho_g_nabla_gml) * sth + tau_applied[1] - tau_w[3]) / m55;
  ds[kR] = ((m11 - m22) * u * v - Damping(T(p.d66), T(p.d66q), r) + tau_applied[2] -
            tau_w[4]) / m66;
  return ds;
}

/// Applied torque τ_s = sat(τ_c), componentwise (theory §1).
template <class T>
Torque<T> Saturate(const Torque<T>& tau_c, const ActuatorLimits& lim) {
  return Torque<T>(math::Clamp(tau_c[0], -lim.tau_u, lim.tau_u),
                   math::Clamp(tau_c[1], -lim.tau_q, lim.tau_q),
                   math::Clamp(tau_c[2], -lim.tau_r, lim.tau_r));
}

/// Kinetic plus restoring energy E + P (theory §1 energy identity) [J].
/// P = ρg∇GM_L (1 − cθ) is evaluated as 2ρg∇GM_L sin²(θ/2), the same function without
/// the cancellation of 1 − cθ near θ = 0 (which costs all relative accuracy there).
template <class T, class TP>
T CalcMechanicalEnergy(const AuvParams<TP>& p, const PlantState<T>& s) {
  using namespace plant;
  const T kinetic = T(0.5) * (T(p.m11) * s[kU] * s[kU] + T(p.m22) * s[kV] * s[kV] +
                              T(p.m33) * s[kW] * s[kW] + T(p.m55) * s[kQ] * s[kQ] +
                              T(p.m66) * s[kR] * s[kR]);
  const T half_theta = T(0.5) * s[kTheta];
  const T potential = T(2.0) * T(p.rho_g_nabla_gml) * math::Square(math::sin(half_theta));
  return kinetic + potential;
}

/// Right-hand side of the energy identity d(E+P)/dt (theory §1) [W]: input power minus
/// damping dissipation minus disturbance power.
template <class T, class TP>
T CalcEnergyRate(const AuvParams<TP>& p, const PlantState<T>& s, const Torque<T>& tau_s,
                 const DisturbanceVec<T>& tau_w) {
  using namespace plant;
  const T& u = s[kU];
  const T& v = s[kV];
  const T& w = s[kW];
  const T& q = s[kQ];
  const T& r = s[kR];
  const T input = u * tau_s[0] + q * tau_s[1] + r * tau_s[2];
  const T dissipation = u * Damping(T(p.d11), T(p.d11q), u) + v * Damping(T(p.d22), T(p.d22q), v) +
                        w * Damping(T(p.d33), T(p.d33q), w) + q * Damping(T(p.d55), T(p.d55q), q) +
                        r * Damping(T(p.d66), T(p.d66q), r);
  const T disturbance = u * tau_w[0] + v * tau_w[1] + w * tau_w[2] + q * tau_w[3] + r * tau_w[4];
  return input - dissipation - disturbance;
}

}  // namespace auvform
