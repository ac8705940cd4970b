#pragma once
/// @file
/// The default scenario of theory §8 built directly in C++ (independent of the YAML
/// loader), and a runner that reduces one closed-loop simulation to the figures the
/// formation tests and the benchmark check: late formation error, settle time, peak
/// commanded torques and time spent saturated, per vehicle.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "controller/closed_loop.hpp"
#include "controller/formation_controller.hpp"
#include "model/simulator.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace test {

using FormationSystem = ClosedLoopSystem<FormationController>;

/// Fleet and controller configuration of one scenario.
struct FormationScenario {
  Fleet fleet;
  FormationConfig formation;
};

/// One sinusoid offset + a sin(ω t + φ) (theory §1 wave class).
inline SinusoidSignal Wave(double offset, double amplitude, double omega, double phase) {
  SinusoidSignal s;
  s.offset = offset;
  s.terms.push_back({amplitude, omega, phase});
  return s;
}

/// theory §8 disturbances: τ_wu = 10 + 5 sin 0.2t, τ_wv = 5 sin 0.1t, τ_ww = 5 cos 0.1t,
/// τ_wq = 2 sin 0.2t, τ_wr = 2 cos 0.2t, bounds d̄ = (15, 5, 5, 2, 2) (N, N, N, N·m, N·m).
inline VehicleDisturbance DefaultDisturbance(double horizon) {
  const double half_pi = 0.5 * M_PI;
  const SinusoidSignal channels[5] = {Wave(10, 5, 0.2, 0), Wave(0, 5, 0.1, 0),
                                      Wave(0, 5, 0.1, half_pi), Wave(0, 2, 0.2, 0),
                                      Wave(0, 2, 0.2, half_pi)};
  VehicleDisturbance d;
  d.bound << 15, 5, 5, 2, 2;
  for (int k = 0; k < 5; ++k) d.channel[k] = DisturbanceChannel(channels[k], d.bound[k], horizon);
  return d;
}

/// The theory §8 scenario: 4 AUVs, L = 1 m, helix reference (ReferenceConfig defaults),
/// earth-frame offsets Δ₁ = (−6, 6, 0), Δ₂ = (−6, −6, 0), Δ₃ = (−12, 0, 3) m from the
/// leader 0, initial centres slot_i + (3,−3,2), (−4,2,−1), (2,4,1), (−3,−3,−2) m with
/// slot_i = ζ_r(0) + Δ_i, ψ(0) = (0, 0.8, 2.0, −0.5) rad, default gains, seeds 1 + i.
inline FormationScenario DefaultScenario(double horizon = 400.0) {
  const char* const names[4] = {"leader", "follower1", "follower2", "follower3"};
  const Eigen::Vector3d offsets[4] = {{0, 0, 0}, {-6, 6, 0}, {-6, -6, 0}, {-12, 0, 3}};
  const Eigen::Vector3d slot_offsets[4] = {{3, -3, 2}, {-4, 2, -1}, {2, 4, 1}, {-3, -3, -2}};
  const double psi0[4] = {0.0, 0.8, 2.0, -0.5};
  FormationScenario sc;
  const Eigen::Vector3d zeta_r0 = EvalReference(sc.formation.reference, 0.0).position;
  for (int i = 0; i < 4; ++i) {
    VehicleConfig veh;
    veh.name = names[i];
    const Eigen::Vector3d centre = zeta_r0 + offsets[i] + slot_offsets[i];
    veh.initial = PlantState<double>::Zero();
    veh.initial.head<3>() = centre;
    veh.initial[plant::kPsi] = psi0[i];
    veh.disturbance = DefaultDisturbance(horizon);
    sc.fleet.push_back(veh);
    VehicleControlConfig control;
    control.leader = i == 0 ? -1 : 0;
    control.offset = offsets[i];
    control.seed = static_cast<std::uint64_t>(1 + i);
    sc.formation.vehicles.push_back(control);
  }
  return sc;
}

inline FormationSystem MakeSystem(const FormationScenario& sc) {
  return FormationSystem(sc.fleet, FormationController(sc.formation, sc.fleet));
}

/// RK4 with dt = 0.01 s (theory §8).
inline IntegratorSettings DefaultIntegrator(double t_final) {
  IntegratorSettings st;
  st.method = IntegratorSettings::Method::kRk4;
  st.dt = 0.01;
  st.t_final = t_final;
  st.output_dt = 1.0;
  return st;
}

/// Formation figures of one vehicle over a run.
struct VehicleFigures {
  double late_error{0.0};      ///< max ‖e‖ over t ≥ t_final/2 [m]
  double error_after_100{0.0}; ///< max ‖e‖ over t ≥ 100 s [m]
  double initial_error{0.0};   ///< ‖e(0)‖ [m]
  /// First time after which ‖e‖ < 0.5 m at every step; NaN if it never settles [s].
  double settle_time{std::numeric_limits<double>::quiet_NaN()};
  Eigen::Vector3d peak_tau{Eigen::Vector3d::Zero()};        ///< max |τ_c| per channel
  Eigen::Vector3d saturated_time{Eigen::Vector3d::Zero()};  ///< [s] with τ_s ≠ τ_c
  double max_abs_theta{0.0};   ///< [rad]
};

struct RunFigures {
  bool diverged{false};        ///< the run stopped with a SimulationError
  std::string failure;         ///< its message
  double t_end{0.0};
  std::vector<VehicleFigures> vehicles;
  Eigen::VectorXd final_state;

  double MaxLateError() const {
    double m = 0.0;
    for (const auto& v : vehicles) m = std::max(m, v.late_error);
    return m;
  }
};

/// Threshold of the settle time and of the tests [m].
inline constexpr double kFormationTolerance = 0.5;

/// Runs a closed loop (any System of model/simulator.hpp) for t_final seconds and reduces
/// every step to RunFigures.
template <class System>
RunFigures RunSystem(const System& sys, double t_final) {
  const IntegratorSettings st = DefaultIntegrator(t_final);
  const int n = sys.vehicle_count();
  RunFigures fig;
  fig.vehicles.resize(static_cast<std::size_t>(n));
  std::vector<double> last_violation(static_cast<std::size_t>(n), -1.0);
  double t_last = 0.0;
  auto observe = [&](double t, const Eigen::VectorXd& y, const FleetProbe& probe, bool) {
    t_last = t;
    for (int i = 0; i < n; ++i) {
      VehicleFigures& f = fig.vehicles[static_cast<std::size_t>(i)];
      const VehicleProbe& p = probe[static_cast<std::size_t>(i)];
      const double err = p.error.norm();
      if (t == 0.0) f.initial_error = err;
      if (t >= 0.5 * t_final) f.late_error = std::max(f.late_error, err);
      if (t >= 100.0) f.error_after_100 = std::max(f.error_after_100, err);
      if (!(err < kFormationTolerance)) last_violation[static_cast<std::size_t>(i)] = t;
      for (int k = 0; k < 3; ++k) {
        f.peak_tau[k] = std::max(f.peak_tau[k], std::fabs(p.tau_c[k]));
        if (p.tau_c[k] != p.tau_s[k]) f.saturated_time[k] += st.dt;
      }
      f.max_abs_theta = std::max(f.max_abs_theta, std::fabs(y[sys.PlantOffset(i) + plant::kTheta]));
    }
  };
  Eigen::VectorXd y = sys.InitialState();
  try {
    Simulate(sys, &y, st, observe);
  } catch (const SimulationError& e) {
    fig.diverged = true;
    fig.failure = e.what();
  }
  fig.t_end = t_last;
  fig.final_state = y;
  for (int i = 0; i < n; ++i) {
    const double lv = last_violation[static_cast<std::size_t>(i)];
    if (!fig.diverged && lv < t_last) fig.vehicles[static_cast<std::size_t>(i)].settle_time =
        lv < 0.0 ? 0.0 : lv + st.dt;
  }
  return fig;
}

/// RunSystem on the closed loop of `sc`.
inline RunFigures RunScenario(const FormationScenario& sc, double t_final) {
  return RunSystem(MakeSystem(sc), t_final);
}

/// Puts every vehicle's Ŵ and V̂ of the stacked state y at w_scale·W_M and v_scale·V_M
/// along their own directions (a scale of 1.5 puts one outside its ball, 0.5 inside, away
/// from the sphere where the derivative is one-sided; 0 leaves that estimate as it is);
/// returns how many estimates ended outside their balls.
template <class System>
int ScaleEstimates(const System& sys, double w_scale, double v_scale, Eigen::VectorXd* y) {
  int outside = 0;
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    const VehicleControlConfig& cfg = sys.controller().vehicle(i);
    const EstimateLayout l = sys.controller().Layout(i);
    if (!l.nn) continue;
    double* state = y->data() + sys.layout().ControllerOffset(i);
    Eigen::Map<Eigen::VectorXd> W(state + l.w_offset(), l.w_size());
    Eigen::Map<Eigen::VectorXd> V(state + l.v_offset(), l.v_size());
    if (w_scale > 0.0) W *= w_scale * cfg.w_max / W.norm();
    if (v_scale > 0.0) V *= v_scale * cfg.v_max / V.norm();
    outside += (W.norm() > cfg.w_max ? 1 : 0) + (V.norm() > cfg.v_max ? 1 : 0);
  }
  return outside;
}

}  // namespace test
}  // namespace auvform
