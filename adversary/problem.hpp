#pragma once
/// @file
/// The decision vector of the worst-case disturbance search and J(p) (theory §7).
///
/// p = [control points | initial offsets | parameter perturbations]:
///  * for each selected vehicle i and channel k, K+1 control points of a piecewise-linear
///    τ_w,k at t = start + jΔt_k, bounded by |p| ≤ d̄_k,i (so the signal respects d̄: it is
///    a convex combination of the points); from `start` on they replace the scenario's own
///    disturbance on that channel, which acts everywhere else;
///  * optionally, per selected vehicle, the offsets δx, δy, δz of its initial centre [m];
///  * optionally, per selected vehicle, relative perturbations δ of m11, m22, m33, m55, m66,
///    d11, d22, d33, d55, d66 (the plant uses m(1+δ); the controller does not know them).
/// J(p) runs the closed loop of theory §§1–4 with fixed-step RK4 from t = 0 to T_h. When
/// p only acts from `start` on, the state one step before `start` (the last RK4 stage of
/// the step ending at `start` already sees p) does not depend on p and is computed once. Evaluate<double> gives J, Evaluate<AutoDiff> J with exact derivatives; saturation
/// (clip) and projection/rescale switches are differentiated along the branch taken.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <array>
#include <vector>

#include "controller/formation_config.hpp"
#include "model/fleet.hpp"
#include "model/simulator.hpp"
#include "adversary/config.hpp"

namespace auvform {
class FormationController;  // controller/formation_controller.hpp
template <class Controller, class DisturbanceSource>
class ClosedLoopSystem;  // controller/closed_loop.hpp

namespace adversary {

template <class TP>
struct AdversarySource;  // adversary/simulation.hpp
template <class T>
class WindowObjective;   // adversary/simulation.hpp
struct StepHooks;        // adversary/simulation.hpp
template <class TP>
using AdversarialSystem = ClosedLoopSystem<FormationController, AdversarySource<TP>>;

/// One entry of p.
struct Variable {
  enum class Kind { kKnot, kInitialOffset, kParameter };
  Kind kind{Kind::kKnot};
  int vehicle{0};
  int index{0};       ///< channel (knot), axis x/y/z (offset) or parameter number
  int knot{0};        ///< knot number j (kKnot only)
  std::string name;   ///< "leader.u[3]", "follower1.dx0", "follower2.m11_rel"
  std::string unit;   ///< "N", "N*m", "m", "-"
  double lower{0.0}, upper{0.0};
};

/// A selected (vehicle, channel) pair and where its control points sit in p.
struct SelectedChannel {
  int vehicle{0};
  int channel{0};
  double bound{0.0};  ///< d̄ [N or N·m]
  int offset{0};      ///< index of its first control point in p
};

/// Measured along the witness run (double), from t = 0 to T_h, for O6 (theory §6).
/// Per-vehicle entries are indexed like the fleet.
struct WitnessRun {
  double J{0.0};                   ///< [m²]
  bool saturated{false};           ///< some |τ_c,k| > τ̄_k at a step (H_sat violated)
  std::vector<long> saturated_steps;  ///< steps with a saturated channel, per vehicle
  std::vector<double> max_rho_hat;    ///< max ρ̂ over the steps [N]
  /// max over the steps of the ∞-norm of the disturbance part of F
  /// (lyapunov::CalcDisturbancePartsOfF: F_dist for the leader, plus the leader's term for
  /// a follower): the sampled size of what the §5 hypothesis asks ρ to cover [N].
  std::vector<double> needed_rho_lower_bound;
  double max_abs_theta{0.0};       ///< [rad]
  /// max over the window's steps and the vehicles of ‖e_i‖, what O4's e_bound_window bounds [m].
  double window_max_error{0.0};
  /// max over steps and selected channels of |τ_w,k| / d̄_k (≤ 1 when the bounds hold).
  double max_bound_ratio{0.0};
  long steps{0};                   ///< steps integrated
  /// A fingerprint of the branches the run took: per step and vehicle, which torque
  /// channels saturated, whether ‖Ŵ‖_F ≥ W_M or ‖V̂‖_F ≥ V_M (projection and rescale), and
  /// whether ρ̂ sat at ρ_M (its clamp). Two runs with the same fingerprint took the
  /// same branches at every step start (the gradient check compares p ± h with p).
  std::uint64_t branch_signature{14695981039346656037ull};
  long branch_steps{0};            ///< vehicle-steps on which some branch was on
};

/// What one reverse-mode gradient used (AdversaryProblem::ReverseGradient).
struct ReverseStats {
  long blocks{0};              ///< tapes recorded and swept (checkpoint intervals)
  long steps_per_block{0};     ///< RK4 steps per tape
  long max_tape_operations{0}; ///< operations on the largest tape
  double tape_memory_mb{0.0};  ///< ADOL-C buffers of the largest tape + stored states [MB]
};

/// What one hand-derived adjoint gradient used (AdversaryProblem::AdjointGradient).
struct AdjointStats {
  long blocks{0};           ///< stretches of stored stage states (1: no recomputation)
  long steps_per_block{0};  ///< RK4 steps per stretch
  double stored_mb{0.0};    ///< stage states of one stretch + block-start states [MB]
};
class AdversaryProblem {
 public:
  /// Throws std::invalid_argument if CheckConfig reports a problem, or the controller
  /// rejects the configuration.
  AdversaryProblem(Fleet fleet, FormationConfig formation, IntegratorSettings integrator,
                   AdversaryConfig config);

  int size() const { return static_cast<int>(variables_.size()); }
  const std::vector<Variable>& variables() const { return variables_; }
  const std::vector<SelectedChannel>& channels() const { return channels_; }
  Eigen::VectorXd Lower() const;
  Eigen::VectorXd Upper() const;
  /// Clamps p into [Lower, Upper].
  Eigen::VectorXd Project(const Eigen::VectorXd& p) const;
  /// With a rate limit: p clamped into the box, then each channel's knots in order clamped
  /// to within KnotStepLimit of the previous one (always possible: the previous knot is in
  /// both ranges), so the result respects d̄ and the rate limit. Without one: Project(p).
  /// What the derivative-free baselines evaluate, and Ipopt's start points.
  Eigen::VectorXd Repair(const Eigen::VectorXd& p) const;
  /// Whether p is in the box and every knot step within its limit.
  bool WithinLimits(const Eigen::VectorXd& p) const;
  bool HasRateLimit() const { return !config_.rate_limit.empty(); }
  /// The knot steps p_{j+1} − p_j of every selected channel, in the order of p: what the
  /// rate limit bounds by ±KnotStepLimit (RateRows() of them).
  Eigen::VectorXd KnotSteps(const Eigen::VectorXd& p) const;
  int RateRows() const;

  /// J(p) [m²]. Throws SimulationError when the run stops (pitch guard, non-finite state).
  template <class T>
  T Evaluate(const VecX<T>& p) const;
  /// J(p) [m²] and its exact gradient ∇J (*grad, the size of p) by reverse mode: the
  /// discrete adjoint of the RK4 run, taped with ADOL-C and swept backwards, one block of
  /// `checkpoint_steps` steps at a time from states stored on a first double run
  /// (checkpointing: memory holds one block's tape and the block-start states). 0 tapes
  /// the whole run at once. Same arithmetic, branches and value as Evaluate<double>; the
  /// derivative is that of the branch taken (theory §7). Throws SimulationError like
  /// Evaluate. Serialised by a process-wide lock (ADOL-C's tapes are global).
  double ReverseGradient(const Eigen::VectorXd& p, Eigen::VectorXd* grad,
                         long checkpoint_steps = kDefaultCheckpointSteps,
                         ReverseStats* stats = nullptr) const;
  /// J(p) [m²] and its exact gradient ∇J by the hand-derived discrete adjoint of the RK4
  /// run (docs/theory.md §7.3): the stage states of a first double run (of the same
  /// arithmetic, branches and value as Evaluate<double>) are swept backwards through the
  /// transposed Jacobians of each stage; `block_steps` > 0 stores them that many steps at a
  /// time (recomputing each block from its stored start), 0 as many as 512 MB hold.
  /// Throws std::invalid_argument when p perturbs parameters (!AdjointSupported()) and
  /// SimulationError like Evaluate.
  double AdjointGradient(const Eigen::VectorXd& p, Eigen::VectorXd* grad, long block_steps = 0,
                         AdjointStats* stats = nullptr) const;
  /// Whether AdjointGradient covers p: every variable but parameter perturbations.
  bool AdjointSupported() const;
  /// The closed loop J(p) integrates: the fleet, the controller and p's disturbances.
  AdversarialSystem<double> MakeSystem(const Eigen::VectorXd& p) const;
  /// J with the scenario's own disturbance on every channel (p ignored) [m²].
  double EvaluateNominal() const;
  /// The scenario's own disturbance as a point of the search: each selected channel's
  /// knots at that disturbance's value at start + j·knot_dt (within ±d̄: a scenario's
  /// disturbance respects its bound), no offsets, no parameter perturbations. Every method
  /// of the search starts from it (its Repair when there is a rate limit). Its J is
  /// EvaluateNominal's when that disturbance is piecewise linear on the knots (NominalFit).
  Eigen::VectorXd NominalPoint() const;
  /// How well NominalPoint represents the scenario's own disturbance (measured at the half
  /// steps of [start, T_h], where RK4 evaluates it).
  struct NominalFit {
    double max_deviation{0.0};  ///< max |τ_w(t) − interpolant(t)| / d̄ over the channels [-]
    int channel{-1};            ///< index into channels() of that maximum (−1: no channel)
    double deviation{0.0};      ///< that channel's max |τ_w(t) − interpolant(t)| [N or N·m]
    bool repaired{false};       ///< the knots break the rate limit: the start is their Repair
    /// Whether the search's class contains the scenario's disturbance (to 1e-12 d̄, not repaired).
    bool InClass() const { return max_deviation <= 1e-12 && !repaired; }
  };
  NominalFit FitNominal() const;
  /// J(p) again from t = 0 with the diagnostics of O6 (same arithmetic as Evaluate).
  WitnessRun RunWitness(const Eigen::VectorXd& p) const;

  /// The fleet as p sets it up: perturbed parameters and offset initial centres (the
  /// disturbances stay the scenario's).
  Fleet WitnessFleet(const Eigen::VectorXd& p) const;
  /// The value of channel `c` at time t for p [N or N·m].
  double ChannelValue(const Eigen::VectorXd& p, int c, double t) const;
  /// True when p reaches the state at `start` (offsets or parameters are searched).
  bool SearchesFromZero() const { return !cache_prefix_; }

  const AdversaryConfig& config() const { return config_; }
  const Fleet& fleet() const { return fleet_; }
  const FormationConfig& formation() const { return formation_; }
  const IntegratorSettings& integrator() const { return integrator_; }
  long start_step() const { return start_step_; }
  long window_first_step() const { return window_first_step_; }
  long horizon_step() const { return horizon_step_; }

 private:
  void BuildVariables();
  template <class T>
  AdversarySource<T> MakeSource(const VecX<T>& p, bool nominal) const;
  template <class T>
  T Run(const VecX<T>& p, bool nominal, WitnessRun* diagnostics) const;
  /// Throws std::invalid_argument unless p has size().
  void CheckSize(Eigen::Index n) const;
  /// y at the first integrated step *n0: the cached state (from_cache and no offsets or
  /// parameters searched) or y(0) with p's initial offsets added.
  template <class T, class System>
  VecX<T> StartState(const System& sys, const VecX<T>& p, bool from_cache, long* n0) const;
  /// Steps n_from..n_to of J(p)'s double run from *y (the same calls as Evaluate<double>),
  /// adding E(t_n) to *objective when it is given and calling `hooks` at every step.
  void IntegrateObserved(const AdversarialSystem<double>& sys, long n_from, long n_to,
                         Eigen::VectorXd* y, WindowObjective<double>* objective,
                         const StepHooks& hooks) const;
  /// The double run of ReverseGradient: J, and y at n0 + b·every for each block b (n0 the
  /// first integrated step); *sum_weight is dJ/dΣ (Σ the objective's accumulated sum) and
  /// *scale the objective's scale.
  double RunCheckpointed(const Eigen::VectorXd& p, long every, std::vector<Eigen::VectorXd>* states,
                         long* n0, double* sum_weight, double* scale) const;
  /// ADOL-C's tape of steps first..last of ReverseGradient's run at p: from `start` (y at
  /// step `first`, the tape's independents after p's), or from y(0) when start is null;
  /// the dependents are y at `last` and the objective's block sum at `scale`. The tape's
  /// four buffers are `buffers`; ADOL-C's counts are written to counts[0..STAT_SIZE).
  void TapeBlock(const Eigen::VectorXd& p, const Eigen::VectorXd* start, long first, long last,
                 double scale, const std::array<unsigned, 4>& buffers, std::size_t* counts) const;

  Fleet fleet_;
  FormationConfig formation_;
  IntegratorSettings integrator_;
  AdversaryConfig config_;
  std::vector<Variable> variables_;
  std::vector<SelectedChannel> channels_;
  int offset_first_{0}, parameter_first_{0};  ///< where the optional blocks start in p
  long start_step_{0}, window_first_step_{0}, horizon_step_{0};
  bool cache_prefix_{true};
  long cached_step_{0};          ///< max(0, start_step − 1)
  Eigen::VectorXd cached_state_; ///< y at cached_step under the scenario's disturbance
};

/// Names of the parameters a perturbation acts on, in the order of p.
extern const char* const kPerturbedParameters[10];

}  // namespace adversary
}  // namespace auvform
