#pragma once
/// @file
/// Configuration of the leader–follower formation controller (theory §§2–4, §8): the
/// leader's reference, the formation graph and each vehicle's gains and NN settings.
/// Defaults are the theory §8 values.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace auvform {

/// The leader's reference ζ_r(t) [m] (theory §3, §8).
struct ReferenceConfig {
  /// Shape of ζ_r(t): helix, straight line or waypoint polyline.
  enum class Kind { kHelix, kLine, kWaypoints };
  /// Which shape; only that shape's fields below are used.
  Kind kind{Kind::kHelix};
  // Helix: ζ_r = [c_x + R cos(ω t + φ), c_y + R sin(ω t + φ), z0 + v_z t].
  Eigen::Vector3d center{0.0, 0.0, 10.0};  ///< [c_x, c_y, z0] [m]
  double radius{20.0};                     ///< R [m]
  double angular_rate{0.05};               ///< ω [rad/s]
  double phase{0.0};                       ///< φ [rad]
  double climb_rate{0.05};                 ///< v_z [m/s]
  // Line: ζ_r = start + velocity t.
  Eigen::Vector3d start{0.0, 0.0, 0.0};    ///< [m]
  Eigen::Vector3d velocity{1.0, 0.0, 0.0}; ///< [m/s]
  // Waypoints: a polyline traversed at `speed`, corners rounded by a smooth-step blend
  // of duration `blend_time` so the velocity is continuous.
  std::vector<Eigen::Vector3d> waypoints;  ///< [m]
  double speed{1.0};                       ///< [m/s]
  double blend_time{5.0};                  ///< [s]
};

/// Per-vehicle controller settings (theory §4).
struct VehicleControlConfig {
  int leader{-1};                    ///< index of the vehicle it follows; −1: the reference
  Eigen::Vector3d offset{0, 0, 0};   ///< Δ (earth frame, or leader body-yaw frame) [m]
  bool rotating_offset{false};       ///< Δ(t) = R_z(ψ_j) Δ^b (theory §3)
  double L{1.0};                     ///< output-point distance [m]
  Eigen::Vector3d kp{40, 40, 40};    ///< K_p [N]
  Eigen::Vector3d kd{80, 80, 80};    ///< K_d [N]
  Eigen::Vector3d lambda{0.4, 0.4, 0.4};  ///< Λ [1/s]
  int hidden{10};                    ///< N_h
  /// @var gamma_w
  /// γ_W, adaptation gain of the Ŵ tuning law (docs/theory.md §4).
  /// @var kappa_w
  /// κ_W, leakage (σ-modification) coefficient of the Ŵ law (docs/theory.md §4).
  double gamma_w{20.0}, kappa_w{0.01}, w_max{200.0};  ///< γ_W, κ_W, W_M
  /// @var gamma_v
  /// γ_V, adaptation gain of the V̂ tuning law (docs/theory.md §4).
  /// @var kappa_v
  /// κ_V, leakage coefficient of the V̂ law (docs/theory.md §4).
  double gamma_v{1.0}, kappa_v{0.01}, v_max{30.0};    ///< γ_V, κ_V, V_M
  /// @var gamma_rho
  /// γ, adaptation gain of the ρ̂ law ρ̂̇ = γ [rᵀ tanh(r/ϵ) − κ_ρ ρ̂] (docs/theory.md §4).
  /// @var kappa_rho
  /// κ_ρ, leakage coefficient of the ρ̂ law (docs/theory.md §4).
  double gamma_rho{5.0}, kappa_rho{0.05}, rho_max{60.0};  ///< γ, κ_ρ, ρ_M
  double epsilon{0.2};               ///< ϵ, robust-term width [m/s]
  std::uint64_t seed{1};             ///< seed of V̂(0) ~ U[−0.5, 0.5]
  /// Whether the NN term Ŵᵀσ̄(V̂ᵀx̄) (and its states Ŵ, V̂) is used.
  bool nn_enabled{true};
  /// Whether the robust term −ρ̂ tanh(r/ϵ) (and its state ρ̂) is used.
  bool robust_enabled{true};
  /// Whether τ_ζ,c also carries F̂, the nominal-model compensation of docs/theory.md §4.10:
  /// the F of theory §3 that the controller's nominal model (the scenario's vehicle
  /// parameters) predicts on the measured state with τ_w = 0; a follower's uses its
  /// leader's measured state and applied torque. Off by default (the paper's law).
  bool compensation{false};
};

/// The whole formation-controller configuration (docs/theory.md §3, §4, §8).
struct FormationConfig {
  /// The leader's reference ζ_r(t).
  ReferenceConfig reference;
  /// One entry per vehicle, in fleet order.
  std::vector<VehicleControlConfig> vehicles;
};

}  // namespace auvform
