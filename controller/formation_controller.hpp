#pragma once
/// @file
/// The leader–follower formation controller of theory §§3–4: formation errors e, ė, r,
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

/// NN input size n_x of theory §4.
inline constexpr int kNnInputs = 22;
/// Largest supported hidden layer (fixed storage, no heap in the control law).
inline constexpr int kMaxHidden = 64;

/// Target of one vehicle: ζ_d and ζ̇_d (theory §3).
template <class T>
struct FormationTarget {
  /// ζ_d, the point the vehicle's output point ζ should be at (earth frame) [m].
  Vec3<T> position;
  /// ζ̇_d, its velocity (earth frame) [m/s].
  Vec3<T> velocity;
};

/// Where Ŵ, V̂ and ρ̂ sit in one vehicle's controller state (theory §4): Ŵ
/// ((N_h+1)×3, column-major), then V̂ (n_x×N_h, column-major), then ρ̂; a block is absent
/// (offset −1, size 0) when its term is switched off. The only place that knows the
/// layout: every reader of the estimates goes through it.
struct EstimateLayout {
  int hidden{0};      ///< N_h
  bool nn{false};     ///< Ŵ and V̂ present
  bool robust{false}; ///< ρ̂ present

  /// Offset of Ŵ (0), or −1 without the NN.
  int w_offset() const { return nn ? 0 : -1; }
  /// Number of entries of Ŵ, 3 (N_h + 1), or 0.
  int w_size() const { return nn ? 3 * (hidden + 1) : 0; }
  /// Offset of V̂ (right after Ŵ), or −1 without the NN.
  int v_offset() const { return nn ? w_size() : -1; }
  /// Number of entries of V̂, n_x N_h, or 0.
  int v_size() const { return nn ? kNnInputs * hidden : 0; }
  /// Offset of ρ̂ (after Ŵ and V̂), or −1 without the robust term.
  int rho_offset() const { return robust ? w_size() + v_size() : -1; }
  /// Number of controller states of the vehicle.
  int size() const { return w_size() + v_size() + (robust ? 1 : 0); }
};

/// The hidden layer of theory §4 with the clamp factor s_V = min(1, V_M/‖V̂‖_F):
/// z = s_V V̂ᵀx̄, σ̄ = [1; σ(z)] and the σ̂′ entries σ(z)(1 − σ(z)). The one evaluation of
/// the hidden layer (the law and the Lyapunov module's fitted-weight check call it). The
/// outputs are sized by the caller: z and dsigma N_h, sigma_bar N_h + 1.
template <class VMatrix, class T, class Hidden, class HiddenBar>
void EvalHiddenLayer(const Eigen::MatrixBase<VMatrix>& v_hat, const T& v_scale,
                     const Eigen::Matrix<T, kNnInputs, 1>& xbar, Hidden* z,
                     HiddenBar* sigma_bar, Hidden* dsigma) {
  // z = s_V V̂ᵀx̄, σ̄ = [1; σ(z)], σ̂′ = [0; diag(σ(1 − σ))].
  z->noalias() = v_hat.transpose().lazyProduct(xbar);
  *z *= v_scale;
  (*sigma_bar)[0] = T(1.0);
  for (Eigen::Index k = 0; k < z->size(); ++k) {
    (*sigma_bar)[k + 1] = math::Sigmoid((*z)[k]);
    (*dsigma)[k] = (*sigma_bar)[k + 1] * (T(1.0) - (*sigma_bar)[k + 1]);
  }
}

/// The adaptive part of τ_ζ,c of one vehicle as the law applies it (theory §4).
template <class T>
struct AdaptiveTerms {
  Eigen::Matrix<T, kNnInputs, 1> xbar{Eigen::Matrix<T, kNnInputs, 1>::Zero()};  ///< x̄ (0 when the NN is off)
  Vec3<T> nn_output{Vec3<T>::Zero()};  ///< Ŵᵀσ̄(V̂ᵀx̄) with the clamped estimates [N]
  T rho_hat{0.0};                      ///< clamp(ρ̂, 0, ρ_M) [N]
  Vec3<T> tanh_r_eps{Vec3<T>::Zero()}; ///< tanh(r/ϵ) of the robust term (0 when it is off)
};

/// Everything the control law computes for one vehicle at one instant (theory §§2–4);
/// the Lyapunov module reuses it.
template <class T>
struct VehicleSignals {
  /// T₁ = R_z(ψ) R_y(θ), body to earth (docs/theory.md §1 eq. 2).
  Mat3<T> T1;
  /// @var zeta
  /// ζ = η₁ + L T₁e₁, the output point (earth frame) [m] (docs/theory.md §2).
  Vec3<T> zeta, zeta_dot;          ///< ζ [m], ζ̇ [m/s]
  FormationTarget<T> target;       ///< ζ_d, ζ̇_d
  /// @var e
  /// e = ζ − ζ_d, formation error (earth frame) [m] (docs/theory.md §3).
  /// @var e_dot
  /// ė = ζ̇ − ζ̇_d [m/s].
  Vec3<T> e, e_dot, r;             ///< e = ζ − ζ_d, ė, r = ė + Λ tanh e
  /// @var tanh_e
  /// s(e) = tanh e, componentwise.
  Vec3<T> tanh_e, tanh_r;          ///< s(e), s(r)
  Vec3<T> tau_zeta_c;              ///< commanded force in ζ-space [N]
  Torque<T> tau_c;                 ///< τ_c = Jᵀ τ_ζ,c [N, N·m, N·m]
  Vec3<T> nn_output{Vec3<T>::Zero()};  ///< Ŵᵀσ̄ [N]
  T rho_hat{0.0};                  ///< ρ̂ as used (clamped) [N]
};

/// The NN input x̄ = [1; s(e); ė; ζ̇_d; a_ff; sθ; cθ; sψ; cψ; u; v; w; q; r] of theory §4
/// (n_x = 22), a_ff = ζ̈_r: the one builder, used by the controller, the Lyapunov monitor
/// and the adversary alike. sθ, cθ, sψ, cψ are read off T₁ (exactly the same numbers).
template <class T>
Eigen::Matrix<T, kNnInputs, 1> BuildNnInput(const VehicleSignals<T>& signals,
                                            const PlantState<T>& x,
                                            const Eigen::Vector3d& a_ff);

/// The leader–follower formation controller of docs/theory.md §3–§4 for every vehicle of
/// a fleet; a Controller for controller/closed_loop.hpp.
class FormationController {
 public:
  /// Throws std::invalid_argument for an inconsistent configuration (vehicle count,
  /// leader indices, cycles, non-positive gains, N_h out of range).
  FormationController(FormationConfig config, const Fleet& fleet);

  // ---- controller concept of controller/closed_loop.hpp ----
  /// Number of controller states of vehicle i (EstimateLayout::size).
  int StateSize(int i) const { return Layout(i).size(); }
  /// Writes vehicle i's initial controller state: Ŵ(0) = 0, V̂(0) ~ U[−0.5, 0.5] from its
  /// seed, ρ̂(0) = 0 (docs/theory.md §4).
  void InitState(int i, double* out) const;
  /// After each step: ProjectEstimates on vehicle i's controller state.
  void PostStep(int i, double* state) const { ProjectEstimates(i, state); }
  /// Name of vehicle i's controller state k: "W_hat[j,c]", "V_hat[j,c]" or "rho_hat".
  std::string StateName(int i, int k) const;
  /// Commanded torque τ_c = Jᵀτ_ζ,c of vehicle i at time t [s] (N, N·m, N·m;
  /// docs/theory.md §4); writes the derivatives of Ŵ, V̂, ρ̂ into dy when non-null and the
  /// signals into probe when non-null.
  template <class T>
  Torque<T> CalcVehicle(int i, double t, const VecX<T>& y, const FleetLayout& layout,
                        VecX<T>* dy, VehicleProbe* probe) const;

  /// The signals of vehicle i (no state derivatives written).
  template <class T>
  VehicleSignals<T> CalcSignals(int i, double t, const VecX<T>& y,
                                const FleetLayout& layout) const {
    return CalcSignals(i, EvalReference(config_.reference, t), y, layout);
  }
  /// The signals of vehicle i for a given reference sample; tau_zeta_c holds only
  /// −K_p s(e) − K_d s(r) (CalcVehicle adds the NN and robust terms, then sets tau_c).
  template <class T>
  VehicleSignals<T> CalcSignals(int i, const ReferenceSample& ref, const VecX<T>& y,
                                const FleetLayout& layout) const;

  /// The after-step projection of theory §4 for any scalar: Ŵ and V̂ rescaled onto their
  /// balls when outside, ρ̂ clamped to [0, ρ_M]. AutoDiff differentiates the branch taken.
  /// `state` is vehicle i's controller state (EstimateLayout).
  template <class T>
  void ProjectEstimates(int i, T* state) const;

  /// x̄, Ŵᵀσ̄(V̂ᵀx̄) and ρ̂ of vehicle i at (ref, y) with the signals `s` of CalcSignals:
  /// the same code the law runs (the Lyapunov monitor re-evaluates the law with it).
  template <class T>
  AdaptiveTerms<T> CalcAdaptiveTerms(int i, const ReferenceSample& ref, const VecX<T>& y,
                                     const FleetLayout& layout, const VehicleSignals<T>& s) const;

  /// ζ_d, ζ̇_d of vehicle i from its leader's state or the reference (theory §3).
  template <class T>
  FormationTarget<T> CalcTarget(int i, const ReferenceSample& ref, const VecX<T>& y,
                                const FleetLayout& layout) const;

  /// The configuration it was built with.
  const FormationConfig& config() const { return config_; }
  /// The settings of vehicle i.
  const VehicleControlConfig& vehicle(int i) const {
    return config_.vehicles[static_cast<std::size_t>(i)];
  }
  /// The layout of vehicle i's controller state.
  EstimateLayout Layout(int i) const {
    const auto& v = vehicle(i);
    return {v.hidden, v.nn_enabled, v.robust_enabled};
  }
  /// Offsets of Ŵ, V̂, ρ̂ inside vehicle i's controller state (−1 when absent).
  int WOffset(int i) const { return Layout(i).w_offset(); }
  /// Offset of V̂ in vehicle i's controller state (−1 without the NN).
  int VOffset(int i) const { return Layout(i).v_offset(); }
  /// Offset of ρ̂ in vehicle i's controller state (−1 without the robust term).
  int RhoOffset(int i) const { return Layout(i).rho_offset(); }
  /// Number of NN states (entries of Ŵ and V̂) of vehicle i; 0 without the NN.
  int NnSize(int i) const { return Layout(i).w_size() + Layout(i).v_size(); }

 private:
  template <class T, int NH>
  Vec3<T> CalcNnTermSized(int i, const T* state, const Eigen::Matrix<T, kNnInputs, 1>& xbar,
                          const Vec3<T>& r, T* dstate) const;
  template <class T>
  Vec3<T> CalcNnTerm(int i, const T* state, const Eigen::Matrix<T, kNnInputs, 1>& xbar,
                     const Vec3<T>& r, T* dstate) const;
  template <class T>
  AdaptiveTerms<T> CalcAdaptive(int i, const ReferenceSample& ref, const VecX<T>& y,
                                const FleetLayout& layout, const VehicleSignals<T>& s,
                                T* dstate) const;
  template <class T>
  T CalcRobustRate(int i, const T& rho_used, const T& rho_raw, const Vec3<T>& r,
                   const Vec3<T>& tanh_r_eps) const;

  FormationConfig config_;
  std::vector<double> leader_L_;  ///< L of each vehicle's leader (for its ζ)
};

/// a ← a · min(1, max/‖a‖) over the n entries of a (theory §4 rescale after a step).
template <class T>
void RescaleToBall(T* a, int n, double max);

/// Fraction min(1, max/‖Â‖) that puts an estimate back on its ball (theory §4 clamp),
/// from ‖Â‖²_F. Interval: a sound enclosure of that fraction.
template <class T>
T BallScale(const T& norm2, double max);

}  // namespace auvform

