#pragma once
/// @file
/// The leader–follower formation controller of SPEC.md §§3–4: formation errors e, ė, r,
/// the saturated control law τ_ζ,c = −K_p s(e) − K_d s(r) + Ŵᵀσ̄(V̂ᵀx̄) − ρ̂ tanh(r/ϵ),
/// τ_c = Jᵀτ_ζ,c, and the tuning laws of Ŵ, V̂, ρ̂ with projection. The estimates are
/// controller states integrated with the plant. Templated over the scalar.
///
/// Controller-state layout of one vehicle: [Ŵ ((N_h+1)×3, column-major) | V̂ (n_x×N_h,
/// column-major) | ρ̂]; Ŵ and V̂ are absent when the NN is off, ρ̂ when the robust term is.

#include <string>
#include <vector>

#include "common/math.hpp"
#include "controller/formation_config.hpp"
#include "controller/reference.hpp"
#include "controller/transformation.hpp"
#include "model/fleet.hpp"
#include "model/fleet_layout.hpp"
#include "model/simulator.hpp"

namespace auvform {

/// NN input size n_x of SPEC.md §4.
inline constexpr int kNnInputs = 22;
/// Largest supported hidden layer (fixed storage, no heap in the control law).
inline constexpr int kMaxHidden = 64;

/// Target of one vehicle: ζ_d and ζ̇_d (SPEC.md §3).
template <class T>
struct FormationTarget {
  Vec3<T> position;
  Vec3<T> velocity;
};

/// Everything the control law computes for one vehicle at one instant (SPEC.md §§2–4);
/// the Lyapunov module reuses it.
template <class T>
struct VehicleSignals {
  Mat3<T> T1;
  Vec3<T> zeta, zeta_dot;          ///< ζ [m], ζ̇ [m/s]
  FormationTarget<T> target;       ///< ζ_d, ζ̇_d
  Vec3<T> e, e_dot, r;             ///< e = ζ − ζ_d, ė, r = ė + Λ tanh e
  Vec3<T> tanh_e, tanh_r;          ///< s(e), s(r)
  Vec3<T> tau_zeta_c;              ///< commanded force in ζ-space [N]
  Torque<T> tau_c;                 ///< τ_c = Jᵀ τ_ζ,c [N, N·m, N·m]
  Vec3<T> nn_output{Vec3<T>::Zero()};  ///< Ŵᵀσ̄ [N]
  T rho_hat{0.0};                  ///< ρ̂ as used (clamped) [N]
};

class FormationController {
 public:
  /// Throws std::invalid_argument for an inconsistent configuration (vehicle count,
  /// leader indices, cycles, non-positive gains, N_h out of range).
  FormationController(FormationConfig config, const Fleet& fleet);

  // ---- controller concept of controller/closed_loop.hpp ----
  int StateSize(int i) const;
  void InitState(int i, double* out) const;
  void PostStep(int i, double* state) const;
  std::string StateName(int i, int k) const;
  template <class T>
  Torque<T> CalcVehicle(int i, double t, const VecX<T>& y, const FleetLayout& layout,
                        VecX<T>* dy, VehicleProbe* probe) const;

  /// The signals of vehicle i (no state derivatives written).
  template <class T>
  VehicleSignals<T> CalcSignals(int i, double t, const VecX<T>& y,
                                const FleetLayout& layout) const {
    return CalcSignals(i, EvalReference(config_.reference, t), y, layout);
  }
  template <class T>
  VehicleSignals<T> CalcSignals(int i, const ReferenceSample& ref, const VecX<T>& y,
                                const FleetLayout& layout) const;

  /// ζ_d, ζ̇_d of vehicle i from its leader's state or the reference (SPEC.md §3).
  template <class T>
  FormationTarget<T> CalcTarget(int i, const ReferenceSample& ref, const VecX<T>& y,
                                const FleetLayout& layout) const;

  const FormationConfig& config() const { return config_; }
  const VehicleControlConfig& vehicle(int i) const {
    return config_.vehicles[static_cast<std::size_t>(i)];
  }
  /// Offsets of Ŵ, V̂, ρ̂ inside vehicle i's controller state (−1 when absent).
  int WOffset(int i) const { return vehicle(i).nn_enabled ? 0 : -1; }
  int VOffset(int i) const { return vehicle(i).nn_enabled ? 3 * (vehicle(i).hidden + 1) : -1; }
  int RhoOffset(int i) const { return vehicle(i).robust_enabled ? NnSize(i) : -1; }
  int NnSize(int i) const {
    const auto& v = vehicle(i);
    return v.nn_enabled ? 3 * (v.hidden + 1) + kNnInputs * v.hidden : 0;
  }

 private:
  template <class T, int NH>
  Vec3<T> CalcNnTermSized(int i, const T* state, const Eigen::Matrix<T, kNnInputs, 1>& xbar,
                          const Vec3<T>& r, T* dstate) const;
  template <class T>
  Vec3<T> CalcNnTerm(int i, const T* state, const Eigen::Matrix<T, kNnInputs, 1>& xbar,
                     const Vec3<T>& r, T* dstate) const;
  template <class T>
  T CalcRobustRate(int i, const T& rho_used, const T& rho_raw, const Vec3<T>& r,
                   const Vec3<T>& tanh_r_eps) const;

  FormationConfig config_;
  std::vector<double> leader_L_;  ///< L of each vehicle's leader (for its ζ)
};

/// Fraction min(1, max/‖Â‖) that puts an estimate back on its ball (SPEC.md §4 clamp),
/// from ‖Â‖²_F. Interval: a sound enclosure of that fraction.
template <class T>
T BallScale(const T& norm2, double max);

}  // namespace auvform

#include "controller/formation_controller-inl.hpp"
