#pragma once
/// @file
/// The assumptions of the §5 theorem measured a posteriori on one run (theory §5, O5 of
/// §6), labelled "sampled": ideal output weights W* fitted by linear least squares of the
/// disturbance-free part of F on σ̄(V̂ᵀx̄) with V̂ frozen at its final value, the
/// approximation error ε_N that fit achieves, ‖W*‖_F against W_M, the ρ that the
/// residual plus the disturbances needed against ρ_M, and the fraction of samples
/// inside Ω̄ = {|e_k| ≤ ē, |r_k| ≤ r̄}.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "controller/formation_config.hpp"
#include "lyapunov/nn_features.hpp"

namespace auvform {
namespace lyapunov {

/// One output sample of one vehicle.
struct FitSample {
  double t{0.0};
  NnInput xbar{NnInput::Zero()};
  /// F − F̂ with the run's disturbances: what the NN and robust term face (F̂, the
  /// nominal-model compensation, is 0 without it; docs/theory.md §4.10) [N].
  Eigen::Vector3d f_model{Eigen::Vector3d::Zero()};
  /// F_free − F̂, the same with τ_w ≡ 0 [N].
  Eigen::Vector3d f_free{Eigen::Vector3d::Zero()};
  Eigen::Vector3d e{Eigen::Vector3d::Zero()};        ///< [m]
  Eigen::Vector3d r{Eigen::Vector3d::Zero()};        ///< [m/s]
};

/// The box Ω̄ the fraction is measured on, and where it came from.
struct OmegaBox {
  double e_bar{0.0};    ///< [m]
  double r_bar{0.0};    ///< [m/s]
  std::string source;   ///< "V_bar" (the invariant level) or "V_bar0" (no admissible V̄)
};

/// One fitted W and what it leaves over the samples.
struct WeightFit {
  Eigen::MatrixXd w;        ///< (N_h+1)×3
  double frobenius{0.0};    ///< ‖W‖_F
  double eps_n_inf{0.0};    ///< max over samples of ‖F_free − Wᵀσ̄‖_∞ [N]
  double eps_n_2{0.0};      ///< max over samples of ‖F_free − Wᵀσ̄‖₂ [N]
  /// max over samples of ‖F − Wᵀσ̄‖_∞ = ‖(F_free − Wᵀσ̄) + F_dist‖_∞ [N]
  double rho_needed{0.0};
  double rho_needed_time{0.0};  ///< the sample time of that maximum [s]
  double rho_needed_late{0.0};  ///< the same maximum over samples with t ≥ late_start [N]
};

/// The sample with the largest ‖F_free‖₂ − W_M√(N_h+1) − ρ_M (AssumptionCheck::budget).
struct BudgetTest {
  double t{0.0};                ///< its time [s]
  double free_force_norm{0.0};  ///< ‖F_free‖₂ there [N]
  double nn_cover{0.0};         ///< W_M√(N_h+1), 0 with the NN off [N]
  double rho_max{0.0};          ///< ρ_M, 0 with the robust term off [N]
  double excess{0.0};           ///< ‖F_free‖₂ − W_M√(N_h+1) − ρ_M [N]
  bool refutes{false};          ///< excess > 0
  /// "at t = 12.5 s leader has ||F_free|| = 40 N > W_M sqrt(N_h+1) + rho_M = 0.0001 N + 36 N"
  /// (%.4g): the refutation in the words `auvform lyapunov`, campaign and report print it.
  std::string Text(const std::string& vehicle) const;
};

struct AssumptionCheck {
  int samples{0};
  bool nn_fitted{false};     ///< false when the NN is off (no σ̄ to fit on)
  /// W*: the minimum-norm least-squares fit (SVD), theory §5's "ideal weights" on this run.
  WeightFit w_star;
  /// The least-squares fit subject to ‖W‖_F ≤ W_M (Tikhonov path, bisection on the
  /// multiplier): equal to W* when ‖W*‖_F ≤ W_M. The ρ verdict uses this one, since it is
  /// the best-fitting W that also satisfies the W assumption.
  WeightFit w_bounded;
  double condition_number{0.0};  ///< s_max/s_min of the σ̄ sample matrix
  int rank{0};                   ///< its numerical rank (SVD default threshold)
  double w_max{0.0};             ///< W_M
  bool w_held{false};            ///< ‖W*‖_F ≤ W_M
  double v_final_norm{0.0};      ///< ‖V̂(t_end)‖_F (the frozen V), ≤ V_M by the clamp
  double v_max{0.0};             ///< V_M
  /// NN on: w_bounded.rho_needed; NN off: max ‖F‖_∞ (all of F is left to ρ) [N].
  double rho_needed{0.0};
  double rho_needed_time{0.0};
  double rho_needed_late{0.0};   ///< the same over t ≥ late_start [N]
  double rho_max{0.0};           ///< ρ_M [N]
  bool rho_held{false};          ///< ρ_needed ≤ ρ_M and the robust term is on
  /// The weight-independent test of A_NN with the budget A_rho leaves it (docs/theory.md
  /// §5.1): at any point ‖ε‖ ≥ ‖F_free‖₂ − W_M√(N_h+1), and the budget ρ_M − d̄_F is at most
  /// ρ_M, so a sample with ‖F_free‖₂ − W_M√(N_h+1) > ρ_M refutes the pair for every W
  /// within W_M and every d̄_F ≥ 0 (sampled: the states are the run's).
  BudgetTest budget;
  OmegaBox omega;
  double omega_fraction{0.0};    ///< fraction of samples in Ω̄
  bool omega_held{false};        ///< every sample in Ω̄
};

/// Fits W* and measures the assumptions over `samples` (at least one).
/// @param v_hat_final V̂ at the end of the run (n_x × N_h), ignored when the NN is off
/// @param late_start start of the late window (t_final/2) for rho_needed_late [s]
AssumptionCheck CheckAssumptions(const std::vector<FitSample>& samples,
                                 const VehicleControlConfig& gains,
                                 const Eigen::MatrixXd& v_hat_final, const OmegaBox& omega,
                                 double late_start);

}  // namespace lyapunov
}  // namespace auvform
