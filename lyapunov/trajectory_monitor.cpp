#include "lyapunov/trajectory_monitor.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace auvform {
namespace lyapunov {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Number(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

/// The semi-global verdict of §5 from the floating-point bounds.
void JudgeSemiGlobal(const VehicleControlConfig& cfg, SemiGlobalResult* sg) {
  const SemiGlobalBounds<double>& b = sg->bounds;
  if (!cfg.robust_enabled) {
    sg->verdict = Verdict::kInconclusive;
    sg->reason = "the theorem of docs/theory.md §5 needs the robust term (it covers the disturbance part "
                 "of F); this vehicle has it switched off";
  } else if (b.exists != Tribool::kTrue) {
    sg->verdict = Verdict::kInconclusive;
    sg->reason = "c = " + Number(b.c) + " >= min lambda * min k_p = " + Number(b.threshold) +
                 ": no level V_bar satisfies c < alpha(V_bar) V_bar, the theorem does not "
                 "apply to these gains";
  } else if (!b.level_certified) {
    sg->verdict = Verdict::kInconclusive;
    sg->reason = "c < min lambda * min k_p but no finite V_bar with c <= alpha(V_bar) V_bar "
                 "was found";
  } else {
    sg->verdict = Verdict::kNotRefuted;  // floating point: never PROVED (its rigorous form is O4)
    sg->reason = "c = " + Number(b.c) + " < min lambda * min k_p = " + Number(b.threshold) +
                 " (floating point); {V <= V_bar} is invariant, conditional on H_sat and the "
                 "NN approximation assumptions of docs/theory.md §5";
  }
}

/// The envelope verdict: INCONCLUSIVE without the semi-global condition, else REFUTED at
/// the first violation or NOT REFUTED (sampled at every step: never a proof).
void JudgeEnvelope(const SemiGlobalResult& sg, EnvelopeResult* env) {
  if (!sg.Holds()) {
    env->verdict = Verdict::kInconclusive;
    env->reason = "no envelope, since semi_global is INCONCLUSIVE: " + sg.reason;
  } else if (env->violated) {
    env->verdict = Verdict::kRefuted;
    env->reason = "V_e(t) > V_env(t) first at t = " + Number(env->t_violation) + " s";
  } else {
    env->verdict = Verdict::kNotRefuted;
    env->reason = "V_e(t) <= V_env(t) at every integrator step (sampled, floating point)";
  }
}

}  // namespace

void MaxRecord::Update(double v, double time, const PlantState<double>& x) {
  if (v > value || std::isnan(v)) {
    value = v;
    t = time;
    state = x;
  }
}

TrajectoryMonitor::TrajectoryMonitor(const Fleet& fleet, const FormationConfig& config,
                                     const IntegratorSettings& integrator,
                                     SecondOrderModelFn model)
    : evaluator_(fleet, config, model), integrator_(integrator) {
  const int n = evaluator_.system().vehicle_count();
  results_.resize(static_cast<std::size_t>(n));
  saturated_.assign(static_cast<std::size_t>(n), {false, false, false});
  samples_.resize(static_cast<std::size_t>(n));
  InitBounds();
}

void TrajectoryMonitor::InitBounds() {
  const FormationSystem& sys = evaluator_.system();
  const Eigen::VectorXd y0 = sys.InitialState();
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    const VehicleConfig& veh = sys.fleet()[static_cast<std::size_t>(i)];
    const VehicleControlConfig& cfg = evaluator_.controller().vehicle(i);
    VehicleResult& res = results_[static_cast<std::size_t>(i)];
    res.name = veh.name;
    res.late_window_start = 0.5 * integrator_.t_final;
    res.saturation.limit = veh.limits.AsVector();
    const BoundInputs<double> in = MakeBoundInputs<double>(cfg, veh.params);
    bound_inputs_.push_back(in);
    const double v_e0 = evaluator_.CalcVe(i, 0.0, y0);
    const double vhat0 =
        cfg.nn_enabled ? ReadInputWeights(evaluator_.controller(), i, y0, evaluator_.layout()).norm()
                       : 0.0;
    SemiGlobalResult& sg = res.semi_global;
    sg.bounds = CalcSemiGlobalBounds(in, v_e0, vhat0);
    JudgeSemiGlobal(cfg, &sg);
    // For scale only: the rate at the start's level and the bounds it would give.
    sg.formal_alpha = CalcRateAtLevel(in, sg.bounds.v_bar0);
    sg.formal_r_inf = CalcUltimateFilteredError(sg.bounds.c, sg.formal_alpha, in.m1);
    for (int k = 0; k < 3; ++k) {
      sg.formal_e_inf[k] = CalcUltimateError(sg.bounds.c, sg.formal_alpha, in.kp[k],
                                             sg.formal_r_inf, in.lambda[k]);
    }
  }
}

double TrajectoryMonitor::EnvelopeAt(int i, double t) const {
  const SemiGlobalResult& sg = results_[static_cast<std::size_t>(i)].semi_global;
  if (!sg.Holds()) return kNaN;
  return CalcEnvelope(sg.bounds.v_bar, sg.bounds.alpha, sg.bounds.c, t);
}

void TrajectoryMonitor::Observe(double t, const Eigen::VectorXd& y, const FleetProbe& probe,
                                bool output) {
  const InstantInputs in = evaluator_.Prepare(t, y, probe);
  const int n = evaluator_.system().vehicle_count();
  if (output) {
    row_times_.push_back(t);
    rows_.emplace_back(static_cast<std::size_t>(n));
  }
  for (int i = 0; i < n; ++i) {
    const PointCheck pc = evaluator_.Evaluate(i, in);
    const PlantState<double> x = y.segment<kPlantSize>(evaluator_.layout().PlantOffset(i));
    ObserveVehicle(i, t, pc, x, probe[static_cast<std::size_t>(i)], output);
  }
  last_y_ = y;
  last_t_ = t;
  steps_++;
}

StepObserver TrajectoryMonitor::AsObserver() {
  return [this](double t, const Eigen::VectorXd& y, const FleetProbe& probe, bool output) {
    Observe(t, y, probe, output);
  };
}

void TrajectoryMonitor::ObserveVehicle(int i, double t, const PointCheck& pc,
                                       const PlantState<double>& x, const VehicleProbe& probe,
                                       bool output) {
  VehicleResult& res = results_[static_cast<std::size_t>(i)];
  res.f_check.residual.Update(pc.f_residual, t, x);
  res.dvdt_check.residual.Update(pc.dvdt_residual, t, x);
  const double v_env = EnvelopeAt(i, t);
  if (!std::isnan(v_env)) UpdateEnvelope(t, pc.v_e, v_env, x, &res.envelope);
  // A0 (theory §2): |θ| < π/2, v, w bounded.
  res.a0.theta.Update(std::fabs(x[plant::kTheta]), t, x);
  res.a0.v.Update(std::fabs(x[plant::kV]), t, x);
  res.a0.w.Update(std::fabs(x[plant::kW]), t, x);
  res.a0.psi.Update(std::fabs(x[plant::kPsi]), t, x);
  UpdateSaturation(t, probe, &saturated_[static_cast<std::size_t>(i)], &res.saturation);
  if (t >= res.late_window_start) {
    res.late_window_reached = true;
    res.late_error_max = std::max(res.late_error_max, pc.signals.e.norm());
    res.late_abs_error = res.late_abs_error.cwiseMax(pc.signals.e.cwiseAbs());
  }
  if (!output) return;
  FitSample sample;
  sample.t = t;
  sample.xbar = pc.adaptive.xbar;
  sample.f_model = pc.f_model - pc.compensation;
  sample.f_free = pc.f_free - pc.compensation;
  sample.e = pc.signals.e;
  sample.r = pc.signals.r;
  samples_[static_cast<std::size_t>(i)].push_back(sample);
  const double kp_min = bound_inputs_[static_cast<std::size_t>(i)].kp.minCoeff();
  rows_.back()[static_cast<std::size_t>(i)] = VehicleRow{
      pc.v_e, pc.dvdt_ad, pc.identity.Sum(), v_env,
      std::isnan(v_env) ? kNaN : CalcEnvelopeErrorBound(v_env, kp_min),
      pc.signals.e.cwiseAbs().maxCoeff(), pc.f_residual, pc.dvdt_residual};
}

void TrajectoryMonitor::UpdateEnvelope(double t, double v_e, double v_env,
                                       const PlantState<double>& x, EnvelopeResult* env) {
  // Finite-time envelope V_e(t) ≤ V_env(t) of theory §5.
  const double ratio = v_e / v_env;
  if (ratio > env->max_ratio) {
    env->max_ratio = ratio;
    env->max_ratio_t = t;
  }
  if (v_e > v_env && !env->violated) {
    env->violated = true;
    env->t_violation = t;
    env->v_e_at = v_e;
    env->v_env_at = v_env;
    env->state_at = x;
  }
}

void TrajectoryMonitor::UpdateSaturation(double t, const VehicleProbe& probe,
                                         std::array<bool, 3>* prev, SaturationResult* sat) const {
  // Events: τ_c beyond τ̄ (rising edges); the time counts the steps that start saturated.
  for (std::size_t k = 0; k < 3; ++k) {
    const int c = static_cast<int>(k);
    const double mag = std::fabs(probe.tau_c[c]);
    const bool now = mag > sat->limit[c];
    if (steps_ > 0 && (*prev)[k]) sat->time[c] += t - last_t_;
    if (now && !(*prev)[k]) sat->events[c]++;
    (*prev)[k] = now;
    sat->peak[c] = std::max(sat->peak[c], mag);
  }
}

AssumptionCheck TrajectoryMonitor::FitAssumptions(int i, const VehicleResult& res) const {
  const VehicleControlConfig& cfg = evaluator_.controller().vehicle(i);
  const SemiGlobalBounds<double>& b = res.semi_global.bounds;
  OmegaBox box;
  if (res.semi_global.Holds()) {
    box = {b.e_bar, b.r_bar, "V_bar"};
  } else {  // no admissible V̄: the box of the start's level V̄₀
    const LevelBox<double> lb = CalcLevelBox(bound_inputs_[static_cast<std::size_t>(i)], b.v_bar0);
    box = {lb.e_bar, lb.r_bar, "V_bar0"};
  }
  const Eigen::MatrixXd v_hat =
      cfg.nn_enabled ? ReadInputWeights(evaluator_.controller(), i, last_y_, evaluator_.layout())
                     : Eigen::MatrixXd();
  return CheckAssumptions(samples_[static_cast<std::size_t>(i)], cfg, v_hat, box,
                          res.late_window_start);
}

FleetVerdicts SummarizeFleet(const MonitorResult& result) {
  FleetVerdicts f;
  auto refute_if = [](bool held, Verdict* v) {
    if (!held) *v = Verdict::kRefuted;
  };
  for (const VehicleResult& v : result.vehicles) {
    if (v.envelope.verdict == Verdict::kRefuted) f.envelope = Verdict::kRefuted;
    if (v.envelope.verdict == Verdict::kInconclusive && f.envelope != Verdict::kRefuted) {
      f.envelope = Verdict::kInconclusive;
      if (f.envelope_reason.empty()) f.envelope_reason = v.name + ": " + v.envelope.reason;
    }
    if (f.envelope != Verdict::kInconclusive) f.envelope_reason.clear();
    refute_if(!v.saturation.any(), &f.h_sat);
    refute_if(v.a0.held, &f.a0);
    refute_if(v.assumptions.w_held, &f.a_nn);
    refute_if(!v.assumptions.budget.refutes, &f.a_nn);
    if (v.assumptions.budget.refutes && (f.budget_vehicle.empty() || v.assumptions.budget.excess > f.budget.excess)) {
      f.budget = v.assumptions.budget;
      f.budget_vehicle = v.name;
    }
    refute_if(v.assumptions.rho_held, &f.a_rho);
  }
  return f;
}

MonitorResult TrajectoryMonitor::Finish(bool completed) const {
  MonitorResult out;
  out.vehicles = results_;
  out.row_times = row_times_;
  out.rows = rows_;
  out.steps = steps_;
  out.t_end = last_t_;
  out.completed = completed;
  for (std::size_t i = 0; i < out.vehicles.size(); ++i) {
    VehicleResult& res = out.vehicles[i];
    for (IdentityCheck* c : {&res.f_check, &res.dvdt_check}) {
      c->verdict = c->residual.value <= kIdentityTolerance ? Verdict::kNotRefuted : Verdict::kRefuted;
    }
    JudgeEnvelope(res.semi_global, &res.envelope);
    res.a0.held = completed && res.a0.theta.value < 0.5 * M_PI;
    if (!samples_[i].empty()) res.assumptions = FitAssumptions(static_cast<int>(i), res);
  }
  return out;
}

}  // namespace lyapunov
}  // namespace auvform
