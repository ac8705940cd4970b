#pragma once
/// @file
/// The leader–follower formation controller of theory §§3–4: formation errors e, ė, r,
/// the saturated control law τ_ζ,c = −K_p s(e) − K_d s(r) + Ŵᵀσ̄(V̂ᵀx̄) − ρ̂ tanh(r/ϵ),
/// τ_c = Jᵀτ_ζ,c, and the tuning laws of Ŵ, V̂, ρ̂ with projection. The estimates are
/// controller states integrated with the plant. Templated over the scalar.
///
/// Controller-state layout of one vehicle: [Ŵ ((N_h+1)×3, column-major) | V̂ (n_x×N_h,
/// column-major) | ρ̂]; Ŵ and V̂ are absent when the NN is off, ρ̂ when the robust term is.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/math.hpp"
#include "controller/formation_config.hpp"
#include "controller/nn_term.hpp"
#include "controller/reference.hpp"
#include "controller/robust_term.hpp"
#include "controller/second_order_terms.hpp"
#include "controller/transformation.hpp"
#include "model/fleet.hpp"
#include "model/fleet_layout.hpp"
#include "model/simulator.hpp"

namespace auvform {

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
  /// F̂, the nominal-model compensation in τ_ζ,c (docs/theory.md §4.10) [N]; 0 when off.
  Vec3<T> compensation{Vec3<T>::Zero()};
};

/// The NN input x̄ = [1; s(e); ė; ζ̇_d; a_ff; sθ; cθ; sψ; cψ; u; v; w; q; r] of theory §4
/// (n_x = 22), a_ff = ζ̈_r: the one builder, used by the controller, the Lyapunov monitor
/// and the adversary alike. sθ, cθ, sψ, cψ are read off T₁ (exactly the same numbers).
template <class T>
Eigen::Matrix<T, kNnInputs, 1> BuildNnInput(const VehicleSignals<T>& signals,
                                            const PlantState<T>& x,
                                            const Eigen::Vector3d& a_ff);

/// Everything the law computes for one vehicle at one instant, kept for its
/// vector–Jacobian product (FormationController::ForwardVehicle): the signals with the
/// whole commanded force in s.tau_zeta_c and τ_c in s.tau_c, the adaptive terms, and the
/// NN and robust terms' forwards. The NN forward holds views of the state y it was
/// evaluated at: the record must not outlive y.
template <class T>
struct VehicleForward {
  /// A record holding the signals; every other member starts at its own default (a
  /// constructor, not aggregate initialisation, which would also zero the disengaged
  /// optionals' bounded storage, 2.7 kB per vehicle and stage).
  explicit VehicleForward(const VehicleSignals<T>& signals) : s(signals) {}

  VehicleSignals<T> s;                               ///< signals, τ_ζ,c and τ_c
  ReferenceSample ref;                               ///< the reference sample it ran at
  AdaptiveTerms<T> adaptive;                         ///< x̄, NN output, ρ̂, tanh(r/ϵ)
  std::optional<NnTermForward<T, 10>> nn10;          ///< the NN term when N_h = 10
  std::optional<NnTermForward<T, Eigen::Dynamic>> nnd;  ///< the NN term for other N_h
  RobustTermForward<T> robust;                       ///< the robust term (when on)
  /// A follower's compensation: its leader's law at the same (ref, y) (null otherwise).
  std::shared_ptr<const VehicleForward<T>> leader;
  /// A follower's compensation: the leader's applied torque sat(τ_c,j) it reads.
  Torque<T> leader_tau_applied{Torque<T>::Zero()};
};

/// F̂ of the nominal-model compensation (docs/theory.md §4.10): the F of theory §3 with the
/// parameters p, τ_w = 0 and the given ζ̈_d, on the measured state x with the law's
/// signals s (the sway and heave accelerations from p with no torque, which they do not
/// depend on) [N].
template <class T>
Vec3<T> CalcNominalForce(const AuvParams<double>& p, const VehicleControlConfig& cfg,
                         const VehicleSignals<T>& s, const PlantState<T>& x,
                         const Vec3<T>& target_acceleration) {
  DisturbanceVec<T> none;
  for (int k = 0; k < 5; ++k) none[k] = T(0.0);
  Torque<T> no_torque;
  for (int k = 0; k < 3; ++k) no_torque[k] = T(0.0);
  const PlantState<T> x_dot = CalcPlantDerivative(p, x, no_torque, none);
  return CalcSecondOrderTerms<T>(p, cfg, s, x, x_dot[plant::kV], x_dot[plant::kW], none,
                                 target_acceleration).F;
}

/// Adjoints of the outputs of FormationController::CalcSignals that the rest of the law
/// reads, for AddSignalsVjp (all zero to start with).
struct SignalsBar {
  Eigen::Vector3d tau_zeta_pd{Eigen::Vector3d::Zero()};  ///< of −K_p s(e) − K_d s(r)
  Eigen::Vector3d tanh_e{Eigen::Vector3d::Zero()};       ///< of s(e)
  Eigen::Vector3d tanh_r{Eigen::Vector3d::Zero()};       ///< of s(r)
  Eigen::Vector3d r{Eigen::Vector3d::Zero()};            ///< of r
  Eigen::Vector3d e_dot{Eigen::Vector3d::Zero()};        ///< of ė
  Eigen::Vector3d target_velocity{Eigen::Vector3d::Zero()};  ///< of ζ̇_d
  Eigen::Matrix3d T1{Eigen::Matrix3d::Zero()};           ///< of T₁
};

/// Adds to the signals' adjoints the vector–Jacobian product of BuildNnInput given x̄'s
/// adjoint: s(e), ė, ζ̇_d, T₁'s entries cθ, sθ, cψ, sψ, and the plant's u, v, w, q, r
/// (onto x_bar, the vehicle's plant adjoint). The only other reader of x̄'s layout.
void AddNnInputVjp(const NnInput<double>& xbar_bar, SignalsBar* s_bar, double* x_bar);

/// What the after-step projection did to one vehicle's estimates (for its adjoint).
struct ProjectionRecord {
  double w_factor{0.0};      ///< W_M/‖Ŵ‖ when Ŵ was rescaled onto its ball, else 0
  double v_factor{0.0};      ///< the same for V̂
  bool rho_clamped{false};   ///< ρ̂ was outside [0, ρ_M] and clamped
};

/// The leader–follower formation controller of docs/theory.md §3–§4 for every vehicle of
/// a fleet; a Controller for controller/closed_loop.hpp.
class FormationController {
 public:
  /// Throws std::invalid_argument for an inconsistent configuration (vehicle count,
  /// leader indices, cycles, non-positive gains, N_h out of range). The fleet's nominal
  /// parameters (VehicleConfig::nominal, else its params) and limits are the controller's
  /// model (docs/theory.md §4.10).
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

  /// The law of vehicle i at (ref, y) as its pieces compute it (the signals, the NN and
  /// robust terms, τ_ζ,c and τ_c) and, when dstate is non-null, the estimates' rates
  /// written there (vehicle i's block of ẏ): CalcVehicle runs it, and the adjoint keeps
  /// the record for AddVehicleVjp.
  template <class T>
  VehicleForward<T> ForwardVehicle(int i, const ReferenceSample& ref, const VecX<T>& y,
                                   const FleetLayout& layout, T* dstate = nullptr) const;

  // ---- vector–Jacobian products (double; formation_controller_derivatives.cpp) ----
  /// ȳ += (∂τ_c/∂y)ᵀ τ̄_c + (∂ẏ_c/∂y)ᵀ k̄_c for vehicle i at the forward record f of y:
  /// τ̄_c = tau_c_bar, k̄_c = dstate_bar (the adjoint of vehicle i's controller-state
  /// rates, EstimateLayout); x_bar is the adjoint of vehicle i's plant state gathered so
  /// far (e.g. from the plant's own VJP), added to ȳ here with the law's part.
  void AddVehicleVjp(int i, const VehicleForward<double>& f, const VecX<double>& y,
                     const FleetLayout& layout, const Torque<double>& tau_c_bar,
                     const double* dstate_bar, double* x_bar, double* ybar) const;
  /// ȳ += (∂/∂y)ᵀ of CalcSignals' outputs given their adjoints `bar`, at its result s.
  void AddSignalsVjp(int i, const VecX<double>& y, const FleetLayout& layout,
                     const VehicleSignals<double>& s, const SignalsBar& bar,
                     double* ybar) const;
  /// ȳ += ēᵀ ∂e_i/∂y for vehicle i's error e_i = ζ_i − ζ_d,i at y (s: its signals there).
  void AddErrorVjp(int i, const VecX<double>& y, const FleetLayout& layout,
                   const VehicleSignals<double>& s, const Eigen::Vector3d& e_bar,
                   double* ybar) const;
  /// ȳ += (∂ζ_d/∂y)ᵀ ζ̄_d + (∂ζ̇_d/∂y)ᵀ ζ̇̄_d of CalcTarget (the leader's plant state; nothing
  /// when the target is the reference's).
  void AddTargetVjp(int i, const VecX<double>& y, const FleetLayout& layout,
                    const Eigen::Vector3d& position_bar, const Eigen::Vector3d& velocity_bar,
                    double* ybar) const;
  /// ȳ += (∂F̂/∂y)ᵀ F̂_bar for vehicle i's nominal-model compensation at the forward record
  /// f (docs/theory.md §4.10): onto its own plant state through x_bar, onto its leader's
  /// plant state and, through the leader's applied torque, the leader's whole law.
  void AddCompensationVjp(int i, const VehicleForward<double>& f, const VecX<double>& y,
                          const FleetLayout& layout, const Eigen::Vector3d& compensation_bar,
                          double* x_bar, double* ybar) const;
  /// What ProjectEstimates is about to do to vehicle i's controller state `state`.
  ProjectionRecord RecordProjection(int i, const double* state) const;
  /// λ ← (∂P/∂state)ᵀ λ in place for vehicle i's after-step projection P, given its
  /// record and the state after it (state_after); lambda is vehicle i's block.
  void AddProjectionVjp(int i, const ProjectionRecord& rec, const double* state_after,
                        double* lambda) const;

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
  /// The controller's nominal model of vehicle i (its compensation's parameters).
  const AuvParams<double>& nominal_params(int i) const {
    return nominal_[static_cast<std::size_t>(i)];
  }
  /// The actuator limits of vehicle i the controller knows (a leader's applied torque).
  const ActuatorLimits& limits(int i) const { return limits_[static_cast<std::size_t>(i)]; }

  /// F̂ of vehicle i at (ref, y) with its signals s (docs/theory.md §4.10); a follower's
  /// ζ̈_d from its leader's state and the applied torque *leader_tau (which the caller
  /// computed from the leader's law). Computed whatever the switch says.
  template <class T>
  Vec3<T> CalcCompensation(int i, const ReferenceSample& ref, const VecX<T>& y,
                           const FleetLayout& layout, const VehicleSignals<T>& s,
                           const Torque<T>& leader_tau) const;

 private:
  template <class T>
  void ForwardAdaptive(int i, const ReferenceSample& ref, const VecX<T>& y,
                       const FleetLayout& layout, VehicleForward<T>* f, T* dstate) const;

  FormationConfig config_;
  std::vector<double> leader_L_;  ///< L of each vehicle's leader (for its ζ)
  std::vector<AuvParams<double>> nominal_;  ///< the nominal model of each vehicle
  std::vector<ActuatorLimits> limits_;      ///< each vehicle's actuator limits
};

/// a ← a · min(1, max/‖a‖) over the n entries of a (theory §4 rescale after a step).
template <class T>
void RescaleToBall(T* a, int n, double max);

}  // namespace auvform

