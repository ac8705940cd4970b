#pragma once
/// @file
/// Shared fixtures of the Lyapunov tests: a formation scenario run with the
/// TrajectoryMonitor attached, and the gains of scenarios/semi_global.yaml in C++.

#include <string>

#include "lyapunov/trajectory_monitor.hpp"
#include "tests/controller/default_scenario.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace test {

/// RK4 at dt = 0.01 s for `horizon` seconds, output every 0.1 s.
inline IntegratorSettings ShortIntegrator(double horizon) {
  IntegratorSettings st = DefaultIntegrator(horizon);
  st.output_dt = 0.1;
  return st;
}

struct MonitoredRun {
  lyapunov::MonitorResult result;
  bool failed{false};
  std::string error;
};

/// Simulates the closed loop `sys` (that of `sc`, or in the tests one with a deliberately
/// wrong law) with the monitor of `sc` observing every step; `model` is the monitor's
/// second-order model. A SimulationError ends the run early; the checks up to it are kept.
template <class System>
MonitoredRun RunMonitoredSystem(const FormationScenario& sc, const System& sys, double horizon,
                                lyapunov::SecondOrderModelFn model) {
  const IntegratorSettings st = ShortIntegrator(horizon);
  lyapunov::TrajectoryMonitor monitor(sc.fleet, sc.formation, st, model);
  Eigen::VectorXd y = sys.InitialState();
  MonitoredRun run;
  try {
    Simulate(sys, &y, st, monitor.AsObserver());
  } catch (const SimulationError& e) {
    run.failed = true;
    run.error = e.what();
  }
  run.result = monitor.Finish(!run.failed);
  return run;
}

/// RunMonitoredSystem on the closed loop of `sc` itself.
inline MonitoredRun RunMonitored(
    const FormationScenario& sc, double horizon,
    lyapunov::SecondOrderModelFn model = &lyapunov::CalcSecondOrderModel) {
  return RunMonitoredSystem(sc, MakeSystem(sc), horizon, model);
}

/// The control block of scenarios/semi_global.yaml: c = 13.671 < 0.6·30 = 18.
inline void UseSemiGlobalGains(VehicleControlConfig* v) {
  v->kp.setConstant(30.0);
  v->kd.setConstant(40.0);
  v->lambda.setConstant(0.6);
  v->gamma_w = 5.0;
  v->kappa_w = 0.01;
  v->w_max = 30.0;
  v->gamma_v = 10.0;
  v->kappa_v = 0.1;
  v->v_max = 10.0;
  v->gamma_rho = 5.0;
  v->kappa_rho = 0.05;
  v->rho_max = 10.0;
  v->epsilon = 0.2;
}

inline FormationScenario SemiGlobalScenario(double horizon) {
  FormationScenario sc = DefaultScenario(horizon);
  for (auto& v : sc.formation.vehicles) UseSemiGlobalGains(&v);
  return sc;
}

}  // namespace test
}  // namespace auvform
