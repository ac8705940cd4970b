#pragma once
/// @file
/// Obligation O5 of theory §6 on one formation run: a StepObserver that evaluates, at
/// every integrator step and for every vehicle, the F and dV_e/dt identities
/// (lyapunov/point_check.hpp), the finite-time envelope V_e(t) ≤ V_env(t) of §5, the
/// standing assumption A0, saturation events and the late formation error; at every
/// output sample it keeps a CSV row and a sample for the a-posteriori assumption fit
/// (lyapunov/assumptions.hpp). Finish() turns it into verdicts.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lyapunov/assumptions.hpp"
#include "lyapunov/bounds.hpp"
#include "lyapunov/point_check.hpp"
#include "model/simulator.hpp"
#include "common/verdict.hpp"

namespace auvform {
namespace lyapunov {


/// Relative residual above which an identity check is REFUTED: rounding level with room
/// for the ~10³ operations of one evaluation (observed maxima are ~10⁻¹⁴).
inline constexpr double kIdentityTolerance = 1e-10;

/// The largest value of a per-step quantity and where it occurred.
struct MaxRecord {
  double value{0.0};
  double t{0.0};
  PlantState<double> state{PlantState<double>::Zero()};
  void Update(double v, double time, const PlantState<double>& x);
};

/// An identity check: NOT REFUTED when the max relative residual is ≤ kIdentityTolerance
/// at every step (floating point, sampled: never PROVED), REFUTED with the worst step
/// otherwise.
struct IdentityCheck {
  MaxRecord residual;
  Verdict verdict{Verdict::kNotRefuted};
};

/// The semi-global condition c < min λ · min k_p with its level V̄, evaluated in floating
/// point: NOT REFUTED (floating point) when it holds, INCONCLUSIVE when the theorem does
/// not apply. Never PROVED: its rigorous form is obligation O4.
struct SemiGlobalResult {
  Verdict verdict{Verdict::kInconclusive};
  std::string reason;
  /// Whether the condition holds, so that the envelope and the ultimate bounds exist.
  bool Holds() const { return verdict == Verdict::kNotRefuted; }
  SemiGlobalBounds<double> bounds;  ///< c, threshold, V̄, α, ē, r̄, r_∞, e_∞ (floating)
  /// α at the level V̄₀ of the start and the r_∞, e_∞ it would give: NOT implied by the
  /// theorem when the semi-global condition fails, reported for scale only.
  double formal_alpha{0.0}, formal_r_inf{0.0};
  Eigen::Vector3d formal_e_inf{Eigen::Vector3d::Zero()};
};

struct EnvelopeResult {
  Verdict verdict{Verdict::kInconclusive};
  std::string reason;
  bool violated{false};
  double t_violation{0.0};          ///< first step with V_e > V_env [s]
  double v_e_at{0.0}, v_env_at{0.0};///< at that step [J]
  PlantState<double> state_at{PlantState<double>::Zero()};
  double max_ratio{0.0};            ///< max V_e/V_env over the run
  double max_ratio_t{0.0};
};

struct A0Result {
  MaxRecord theta, v, w, psi;       ///< max |θ| [rad], |v|, |w| [m/s], |ψ| [rad]
  bool held{false};                 ///< |θ| < π/2 at every step and the run completed
};

struct SaturationResult {
  Eigen::Vector3i events{Eigen::Vector3i::Zero()};  ///< rising edges of |τ_c,k| > τ̄_k
  Eigen::Vector3d time{Eigen::Vector3d::Zero()};    ///< Σ step lengths starting saturated [s]
  Eigen::Vector3d peak{Eigen::Vector3d::Zero()};    ///< max |τ_c,k| [N, N·m, N·m]
  Eigen::Vector3d limit{Eigen::Vector3d::Zero()};   ///< τ̄
  bool any() const { return events.sum() > 0; }
};

/// One CSV row of one vehicle (an output sample).
struct VehicleRow {
  double v_e, dvdt_ad, dvdt_identity, v_env, e_env_bound, e_abs_max, f_residual, dvdt_residual;
};

struct VehicleResult {
  std::string name;
  IdentityCheck f_check, dvdt_check;
  SemiGlobalResult semi_global;
  EnvelopeResult envelope;
  A0Result a0;
  SaturationResult saturation;
  double late_window_start{0.0};    ///< t_final/2 [s]
  bool late_window_reached{false};
  double late_error_max{0.0};       ///< max ‖e‖₂ over t ≥ t_final/2 [m]
  Eigen::Vector3d late_abs_error{Eigen::Vector3d::Zero()};  ///< max |e_k| there [m]
  AssumptionCheck assumptions;
};

struct MonitorResult {
  std::vector<VehicleResult> vehicles;
  std::vector<double> row_times;                 ///< output sample times [s]
  std::vector<std::vector<VehicleRow>> rows;     ///< rows[n][i]
  std::int64_t steps{0};                         ///< observed steps
  double t_end{0.0};
  bool completed{false};                         ///< the run reached t_final
};

/// The fleet's sampled checks, the verdicts `auvform lyapunov` prints under its table and a
/// campaign counts per sample: the envelope REFUTED if one vehicle's is, else INCONCLUSIVE
/// if one vehicle's is (no envelope), else NOT REFUTED; A0, A_NN (‖W*‖_F ≤ W_M), A_ρ
/// (ρ needed ≤ ρ_M) and H_sat (no commanded torque beyond its limit) NOT REFUTED on every
/// vehicle, else REFUTED; A_NN is REFUTED too where
/// the weight-independent budget test refutes it (AssumptionCheck::budget), and `budget`
/// is then the sample that does, of the vehicle `budget_vehicle` with the largest excess.
struct FleetVerdicts {
  Verdict envelope{Verdict::kNotRefuted};
  Verdict a0{Verdict::kNotRefuted};
  Verdict a_nn{Verdict::kNotRefuted};
  Verdict a_rho{Verdict::kNotRefuted};
  Verdict h_sat{Verdict::kNotRefuted};  ///< REFUTED when a vehicle commanded beyond a limit
  /// Why the envelope is INCONCLUSIVE ("VEHICLE: reason" of the first such vehicle); "" else.
  std::string envelope_reason;
  BudgetTest budget;           ///< the refuting sample (budget_vehicle non-empty) [s, N]
  std::string budget_vehicle;  ///< "" when no sample refutes the budget
};
FleetVerdicts SummarizeFleet(const MonitorResult& result);

class TrajectoryMonitor {
 public:
  /// Throws std::invalid_argument for a configuration the controller rejects.
  TrajectoryMonitor(const Fleet& fleet, const FormationConfig& config,
                    const IntegratorSettings& integrator,
                    SecondOrderModelFn model = &CalcSecondOrderModel);

  /// The StepObserver of model/simulator.hpp.
  void Observe(double t, const Eigen::VectorXd& y, const FleetProbe& probe, bool output);
  StepObserver AsObserver();

  /// Verdicts and fitted assumptions; `completed`: the run reached t_final.
  MonitorResult Finish(bool completed) const;

  const PointEvaluator& evaluator() const { return evaluator_; }

 private:
  void InitBounds();
  void ObserveVehicle(int i, double t, const PointCheck& pc, const PlantState<double>& x,
                      const VehicleProbe& probe, bool output);
  double EnvelopeAt(int i, double t) const;
  AssumptionCheck FitAssumptions(int i, const VehicleResult& res) const;
  static void UpdateEnvelope(double t, double v_e, double v_env, const PlantState<double>& x,
                             EnvelopeResult* env);
  void UpdateSaturation(double t, const VehicleProbe& probe, std::array<bool, 3>* prev,
                        SaturationResult* sat) const;

  PointEvaluator evaluator_;
  IntegratorSettings integrator_;
  std::vector<VehicleResult> results_;
  std::vector<std::array<bool, 3>> saturated_;  ///< |τ_c,k| > τ̄_k at the previous step
  std::vector<BoundInputs<double>> bound_inputs_;
  std::vector<std::vector<FitSample>> samples_;
  std::vector<double> row_times_;
  std::vector<std::vector<VehicleRow>> rows_;
  Eigen::VectorXd last_y_;
  double last_t_{0.0};
  std::int64_t steps_{0};
};

}  // namespace lyapunov
}  // namespace auvform
