#pragma once
/// @file
/// The internal dynamics of the output point (docs/theory.md §2.6, §6.10): given the
/// output point's velocity ζ̇, the plant's remaining states (θ, ψ, v, w) evolve by
///   θ̇ = (w − g₃)/L,  ψ̇ = (g₂ − v)/(L cθ),
///   m22 v̇ = −m11 g₁ (g₂ − v)/L − D_v(v) − τ_wv,  m33 ẇ = m11 g₁ (w − g₃)/L − D_w(w) − τ_ww,
/// g = T₁(θ, ψ)ᵀ ζ̇ (g = [u, v + L r, w − L q], controller/transformation.hpp). With the
/// relative heading β = ψ − χ_d of the target's horizontal heading χ_d and ζ̇ rotated into
/// that path frame, g = T₁(θ, β)ᵀ ζ̇_path and β̇ = ψ̇ − χ̇_d. One template over the scalar
/// (double, Interval, ArbInterval): u, q, r are recovered from g and the plant's own
/// derivative (model/auv_dynamics.hpp) gives θ̇, ψ̇, v̇, ẇ, so no formula is typed twice.

#include <array>

#include "controller/transformation.hpp"
#include "model/auv_dynamics.hpp"

namespace auvform {
namespace verification {

/// The internal state (θ, β, v, w) [rad, rad, m/s, m/s], in this order.
template <class T>
using InternalState = std::array<T, 4>;

/// Index of each internal coordinate.
namespace internal {
inline constexpr int kTheta = 0;  ///< pitch θ [rad]
inline constexpr int kBeta = 1;   ///< relative heading β = ψ − χ_d [rad]
inline constexpr int kV = 2;      ///< sway v [m/s]
inline constexpr int kW = 3;      ///< heave w [m/s]
/// Names as the certificate spells them.
inline const char* const kNames[4] = {"theta", "beta", "v", "w"};
}  // namespace internal

/// What drives the internal dynamics: ζ̇ in the path frame R_z(χ_d)ᵀζ̇ = (p, c, z) (along
/// the target's heading, across it, down) [m/s], the target's heading rate χ̇_d [rad/s]
/// and the sway and heave disturbances τ_wv, τ_ww [N].
template <class T>
struct InternalDrive {
  T along;         ///< R_z(χ_d)ᵀ ζ̇ along the target's heading [m/s]
  T across;        ///< the same across it [m/s]
  T down;          ///< the same down [m/s]
  T heading_rate;  ///< χ̇_d [rad/s]
  T tau_wv;        ///< sway disturbance τ_wv [N]
  T tau_ww;        ///< heave disturbance τ_ww [N]
};

/// The plant state whose output point moves with `drive` at internal state x: θ, ψ = β
/// (the path frame's heading is 0), v, w, and u = g₁, q = (w − g₃)/L, r = (g₂ − v)/L with
/// g = T₁(θ, β)ᵀ ζ̇_path (the position does not enter the dynamics and is left 0).
template <class T>
PlantState<T> PlantStateOfInternal(const InternalState<T>& x, const InternalDrive<T>& drive, const T& L) {
  using namespace plant;
  const Mat3<T> T1 = CalcRotationT1(x[internal::kTheta], x[internal::kBeta]);
  const Vec3<T> g = T1.transpose() * Vec3<T>(drive.along, drive.across, drive.down);
  PlantState<T> s = PlantState<T>::Constant(T(0.0));
  s[kTheta] = x[internal::kTheta];
  s[kPsi] = x[internal::kBeta];
  s[kU] = g[0];
  s[kV] = x[internal::kV];
  s[kW] = x[internal::kW];
  s[kQ] = (x[internal::kW] - g[2]) / L;
  s[kR] = (g[1] - x[internal::kV]) / L;
  return s;
}

/// d/dt (θ, β, v, w) at x under `drive` (docs/theory.md §2.6). The surge, pitch and yaw
/// equations do not enter (u, q, r are set by ζ̇), so the applied torque is irrelevant.
template <class T, class TP>
InternalState<T> CalcInternalDerivative(const AuvParams<TP>& params, const T& L, const InternalState<T>& x,
                                        const InternalDrive<T>& drive) {
  using namespace plant;
  const PlantState<T> s = PlantStateOfInternal(x, drive, L);
  DisturbanceVec<T> tau_w = DisturbanceVec<T>::Constant(T(0.0));
  tau_w[1] = drive.tau_wv;
  tau_w[2] = drive.tau_ww;
  const Torque<T> tau = Torque<T>::Constant(T(0.0));
  const PlantState<T> ds = CalcPlantDerivative(params, s, tau, tau_w);
  return {ds[kTheta], ds[kPsi] - drive.heading_rate, ds[kV], ds[kW]};
}

}  // namespace verification
}  // namespace auvform
