#pragma once
// Implementation of model/simulator.hpp (templates).

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include <cmath>
#include <sstream>

#include "common/interrupt.hpp"
#include "model/rk4.hpp"
#include "model/simulator.hpp"

namespace auvform {
namespace simulator_detail {

template <class System>
std::string DescribeVehicleState(const System& sys, const Eigen::VectorXd& y, int vehicle) {
  std::ostringstream s;
  s.precision(6);
  const int off = sys.PlantOffset(vehicle);
  for (int k = 0; k < kPlantSize; ++k) {
    s << (k ? ", " : "") << plant::kNames[k] << " = " << y[off + k] << " " << plant::kUnits[k];
  }
  return s.str();
}

inline std::int64_t StepsPerOutput(const IntegratorSettings& st) {
  const double ratio = st.output_dt / st.dt;
  const auto n = static_cast<std::int64_t>(std::llround(ratio));
  if (n < 1 || std::fabs(ratio - static_cast<double>(n)) > 1e-9 * ratio) {
    throw std::invalid_argument("output_dt must be a positive multiple of dt for RK4");
  }
  return n;
}

}  // namespace simulator_detail

template <class System>
void CheckState(const System& sys, const Eigen::VectorXd& y, double t, double theta_max) {
  ThrowIfInterrupted(t);  // Ctrl-C: every simulation stops here (common/interrupt.hpp)
  // A NaN or inf makes the (vectorised) sum non-finite; only then scan to name the
  // culprit (a finite sum that overflows merely triggers a scan that finds nothing).
  const bool all_finite = std::isfinite(y.sum());
  for (Eigen::Index i = 0; !all_finite && i < y.size(); ++i) {
    if (!std::isfinite(y[i])) {
      std::ostringstream s;
      s << "non-finite value " << y[i] << " in " << sys.StateName(static_cast<int>(i))
        << " at t = " << t << " s";
      throw SimulationError(s.str(), t);
    }
  }
  CheckPitch(sys, y, t, theta_max, "");
}

template <class System, class T>
void CheckPitch(const System& sys, const VecX<T>& y, double t, double theta_max, const char* where) {
  for (int v = 0; v < sys.vehicle_count(); ++v) {
    const double theta = math::Value(y[sys.PlantOffset(v) + plant::kTheta]);
    if (!(std::fabs(theta) < theta_max) && std::isfinite(theta)) {
      Eigen::VectorXd values(y.size());
      for (Eigen::Index j = 0; j < y.size(); ++j) values[j] = math::Value(y[j]);
      std::ostringstream s;
      s << sys.StateName(sys.PlantOffset(v) + plant::kTheta) << ": pitch |theta| = "
        << std::fabs(theta) << " rad reached theta_max = " << theta_max << " rad"
        << (*where ? std::string(" at ") + where : std::string()) << " at t = " << t
        << " s (the kinematics are singular at pi/2); state: "
        << simulator_detail::DescribeVehicleState(sys, values, v);
      throw SimulationError(s.str(), t);
    }
  }
}

namespace simulator_detail {

template <class System>
SimulationStats SimulateRk4(const System& sys, Eigen::VectorXd* y, const IntegratorSettings& st,
                            const StepObserver& observe) {
  const std::int64_t per_output = StepsPerOutput(st);
  const auto n_steps = static_cast<std::int64_t>(std::llround(st.t_final / st.dt));
  FleetProbe probe(sys.vehicle_count());
  Eigen::VectorXd k[4], tmp;
  for (auto& ki : k) ki.resize(y->size());
  tmp.resize(y->size());
  SimulationStats stats;
  CheckState(sys, *y, 0.0, st.theta_max);
  for (std::int64_t n = 0; n < n_steps; ++n) {
    const double t = static_cast<double>(n) * st.dt;
    sys.CalcDerivative(t, *y, &k[0], &probe);
    if (observe) observe(t, *y, probe, n % per_output == 0);
    Rk4FinishStep(sys, t, st.dt, y, k, &tmp, [&](double ts, const Eigen::VectorXd& x) {
      CheckPitch(sys, x, ts, st.theta_max, "an RK stage");
    });
    sys.PostStep(y);
    CheckState(sys, *y, static_cast<double>(n + 1) * st.dt, st.theta_max);
    stats.steps++;
  }
  const double t_end = static_cast<double>(n_steps) * st.dt;
  sys.CalcDerivative(t_end, *y, &k[0], &probe);
  if (observe) observe(t_end, *y, probe, n_steps % per_output == 0);
  stats.rhs_evaluations = 4 * stats.steps + 1;
  stats.t_end = t_end;
  return stats;
}

template <class System>
SimulationStats SimulateAdaptive(const System& sys, Eigen::VectorXd* y,
                                 const IntegratorSettings& st, const StepObserver& observe) {
  namespace odeint = boost::numeric::odeint;
  using State = Eigen::VectorXd;
  using Stepper = odeint::runge_kutta_dopri5<State, double, State, double,
                                             odeint::vector_space_algebra>;
  auto stepper = odeint::make_controlled(st.atol, st.rtol, Stepper());
  SimulationStats stats;
  // The pitch guard at every stage: the law is never evaluated outside the envelope.
  auto rhs = [&](const State& x, State& dx, double t) {
    CheckPitch(sys, x, t, st.theta_max, "a Dormand-Prince stage");
    stats.rhs_evaluations++;
    sys.CalcDerivative(t, x, &dx, nullptr);
  };
  FleetProbe probe(sys.vehicle_count());
  State scratch(y->size());
  auto observe_at = [&](double t, bool output) {
    sys.CalcDerivative(t, *y, &scratch, &probe);
    if (observe) observe(t, *y, probe, output);
  };
  CheckState(sys, *y, 0.0, st.theta_max);
  double t = 0.0, dt = st.dt;
  std::int64_t next_output = 1;
  observe_at(0.0, true);
  int rejected_in_a_row = 0;
  while (t < st.t_final) {
    const double t_out = std::min(st.t_final, static_cast<double>(next_output) * st.output_dt);
    double h = std::min(dt, t_out - t);
    const double h_try = h;
    if (stepper.try_step(rhs, *y, t, h) == odeint::fail) {
      dt = h;
      if (++rejected_in_a_row > 1000 || dt < 1e-12) {
        std::ostringstream s;
        s << "adaptive integrator cannot meet rtol = " << st.rtol << ", atol = " << st.atol
          << " at t = " << t << " s (step shrank to " << dt << " s)";
        throw SimulationError(s.str(), t);
      }
      continue;
    }
    rejected_in_a_row = 0;
    // try_step advanced t and proposed the next step in h; when this step was shortened
    // only to land on an output time, the proposal may be too timid: keep the old step.
    dt = h_try < dt ? std::max(h, dt) : h;
    sys.PostStep(y);
    CheckState(sys, *y, t, st.theta_max);
    stats.steps++;
    const bool output = std::fabs(t - t_out) <= 1e-12 * std::max(1.0, t_out);
    if (output) {
      t = t_out;
      next_output++;
    }
    observe_at(t, output);
  }
  stats.t_end = t;
  return stats;
}

}  // namespace simulator_detail

template <class System>
SimulationStats Simulate(const System& sys, Eigen::VectorXd* y, const IntegratorSettings& st,
                         const StepObserver& observe) {
  if (st.method == IntegratorSettings::Method::kRk4) {
    return simulator_detail::SimulateRk4(sys, y, st, observe);
  }
  return simulator_detail::SimulateAdaptive(sys, y, st, observe);
}

}  // namespace auvform
