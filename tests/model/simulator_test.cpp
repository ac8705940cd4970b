/// @file
/// The simulator of model/simulator.hpp: RK4 converges with order 4 on a smooth open-loop
/// run, the adaptive Dormand–Prince method agrees with it, and the pitch guard and the
/// NaN/inf check stop a run with a message naming the vehicle, the time and the state.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "tests/model/model_fixtures.hpp"

namespace auvform {
namespace simulator_test_file {

Eigen::VectorXd EndState(const test::OpenLoopSystem& sys, const IntegratorSettings& st,
                         SimulationStats* stats = nullptr) {
  Eigen::VectorXd y = sys.InitialState();
  const SimulationStats s = Simulate(sys, &y, st, nullptr);
  if (stats) *stats = s;
  return y;
}

TEST_CASE("RK4 converges with order 4 on a smooth open-loop run", "[model][simulator]") {
  const double t_final = 10.0, dt = 0.08;
  const test::OpenLoopSystem sys = test::MakeOpenLoop(2, 1.0, t_final);
  const Eigen::VectorXd reference = EndState(sys, test::Rk4(dt / 16, t_final));
  double error[3];
  for (int level = 0; level < 3; ++level) {
    const double h = dt / (1 << level);
    error[level] = (EndState(sys, test::Rk4(h, t_final)) - reference).lpNorm<Eigen::Infinity>();
  }
  // The reference has error ≈ error[2]/4^4 = error[2]/256, so it barely biases the orders.
  const double order_1 = std::log2(error[0] / error[1]);
  const double order_2 = std::log2(error[1] / error[2]);
  INFO("errors " << error[0] << ", " << error[1] << ", " << error[2] << "; orders " << order_1 << ", "
                 << order_2);
  CHECK(error[2] > 1e-11);  // well above rounding (≈ 1e-13 here), so the order is meaningful
  CHECK(order_1 >= 3.7);
  CHECK(order_1 <= 4.3);
  CHECK(order_2 >= 3.7);
  CHECK(order_2 <= 4.3);
}

TEST_CASE("the adaptive integrator agrees with fine-step RK4", "[model][simulator]") {
  const double t_final = 10.0, dt = 0.005;
  const test::OpenLoopSystem sys = test::MakeOpenLoop(2, 1.0, t_final);
  const Eigen::VectorXd rk4_fine = EndState(sys, test::Rk4(dt, t_final));
  const Eigen::VectorXd rk4_half = EndState(sys, test::Rk4(2 * dt, t_final));
  // Richardson: the error of the dt run is about (rk4_half − rk4_fine)/15.
  const double rk4_error = (rk4_half - rk4_fine).lpNorm<Eigen::Infinity>() / 15.0;

  IntegratorSettings st = test::Rk4(0.01, t_final);
  st.method = IntegratorSettings::Method::kAdaptive;
  st.rtol = st.atol = 1e-10;
  SimulationStats stats;
  const Eigen::VectorXd adaptive = EndState(sys, st, &stats);
  const double max_state = rk4_fine.lpNorm<Eigen::Infinity>();
  // Each accepted step commits a local error ≤ tol·(1 + |y| + dt|ẏ|) (odeint's error
  // norm); with damping the plant does not amplify errors, the positions add them up, so
  // the global error is at most steps·tol·(2 + |y|max) — about 1e-7 here, far above the
  // ≈ 1e-9 one actually sees, but a bound the method guarantees rather than a fit.
  const double adaptive_bound = static_cast<double>(stats.steps) * 1e-10 * (2.0 + max_state);
  const double difference = (adaptive - rk4_fine).lpNorm<Eigen::Infinity>();
  INFO("adaptive steps " << stats.steps << ", |adaptive - rk4| = " << difference << ", rk4 error "
                         << rk4_error << ", bound " << adaptive_bound + rk4_error);
  CHECK(stats.steps > 10);
  CHECK(stats.t_end == t_final);
  CHECK(difference <= adaptive_bound + rk4_error);
  // And a loose adaptive run really is less accurate (the tolerances are honoured).
  st.rtol = st.atol = 1e-4;
  const double loose = (EndState(sys, st) - rk4_fine).lpNorm<Eigen::Infinity>();
  CHECK(loose > difference);
}

test::OpenLoopSystem PitchingSystem() {
  OpenLoopController controller;
  OpenLoopController::Vehicle torques;
  torques.channel[1] = ConstantSignal{150.0};  // τ_q at its limit: ρg∇GM_L sθ ≤ 36 N·m cannot hold it
  controller.vehicles.push_back(torques);
  VehicleConfig veh;
  veh.name = "diver";
  veh.initial[plant::kU] = 1.0;
  return test::OpenLoopSystem(Fleet{veh}, controller);
}

IntegratorSettings BothMethods(int which, double t_final) {
  IntegratorSettings st = test::Rk4(0.01, t_final);
  if (which == 1) st.method = IntegratorSettings::Method::kAdaptive;
  return st;
}

TEST_CASE("pitching beyond theta_max stops with the vehicle, the time and the state", "[model][simulator]") {
  for (int which = 0; which < 2; ++which) {
    INFO((which == 0 ? "RK4" : "adaptive"));
    IntegratorSettings st = BothMethods(which, 30.0);
    st.theta_max = 0.5;
    const test::OpenLoopSystem sys = PitchingSystem();
    Eigen::VectorXd y = sys.InitialState();
    double last_theta = 0.0;
    try {
      Simulate(sys, &y, st, [&](double, const Eigen::VectorXd& yt, const FleetProbe&, bool) {
        last_theta = yt[plant::kTheta];
      });
      FAIL("the run did not stop");
    } catch (const SimulationError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find("vehicle 0") != std::string::npos);
      CHECK(what.find("diver") != std::string::npos);
      CHECK(what.find("theta") != std::string::npos);
      CHECK(what.find("t = ") != std::string::npos);
      CHECK(what.find("u = 1") == std::string::npos);  // the state at the stop, not the initial one
      CHECK(what.find("q = ") != std::string::npos);
      CHECK(e.time() > 0.0);
      CHECK(e.time() < 30.0);
      CHECK(last_theta < 0.5);           // every observed state was inside the guard
      // The offending state: the step end the run left in y, or a stage beyond the guard
      // (then y is the last step inside it).
      const bool at_stage = what.find("stage") != std::string::npos;
      CHECK((at_stage ? y[plant::kTheta] < 0.5 : y[plant::kTheta] >= 0.5));
    }
  }
}

/// The open-loop system with a pitch rate of +a at each step start (the evaluation that
/// records the probe) and −a/5 at the three later RK4 stages: the step ends keep θ where it
/// was (dt/6 (a − 5 a/5) = 0), while the second stage reaches θ + a dt/2.
struct StageSpikeSystem {
  test::OpenLoopSystem inner;
  double a;
  int vehicle_count() const { return inner.vehicle_count(); }
  int PlantOffset(int i) const { return inner.PlantOffset(i); }
  std::string StateName(int i) const { return inner.StateName(i); }
  void PostStep(Eigen::VectorXd* y) const { inner.PostStep(y); }
  template <class T>
  void CalcDerivative(double t, const VecX<T>& y, VecX<T>* dy, FleetProbe* probe) const {
    inner.CalcDerivative(t, y, dy, probe);
    (*dy)[plant::kTheta] = T(probe != nullptr ? a : -a / 5.0);
  }
};

TEST_CASE("an RK stage beyond theta_max stops the run although every step end is inside", "[model][simulator]") {
  // θ(0) = 0, θ_max = 0.5, a = 120 rad/s, dt = 0.01 s: stage 2 sits at θ = 0.6 while every
  // step end stays at θ = 0 — the guard at step ends alone never fires.
  const StageSpikeSystem sys{PitchingSystem(), 120.0};
  IntegratorSettings st = test::Rk4(0.01, 1.0);
  st.theta_max = 0.5;
  Eigen::VectorXd y = sys.inner.InitialState();
  double max_theta = 0.0;
  try {
    Simulate(sys, &y, st, [&](double, const Eigen::VectorXd& yt, const FleetProbe&, bool) {
      max_theta = std::max(max_theta, std::fabs(yt[plant::kTheta]));
    });
    FAIL("the run did not stop at the stage outside the envelope");
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("at an RK stage") != std::string::npos);
    CHECK(what.find("theta = 0.6") != std::string::npos);  // the stage state is described
    CHECK(e.time() == Approx(0.005));                        // t_0 + dt/2: the first step
    CHECK(max_theta < 0.5);
    CHECK(std::fabs(y[plant::kTheta]) < 0.5);  // y is the last step inside the envelope
  }
}

TEST_CASE("a NaN from the torques or the parameters stops with the state named", "[model][simulator]") {
  for (int which = 0; which < 2; ++which) {
    INFO((which == 0 ? "RK4" : "adaptive"));
    SECTION("a torque table producing NaN after t = 1 s") {
      OpenLoopController controller;
      OpenLoopController::Vehicle torques;
      torques.channel[2] = TableSignal{{0.0, 1.0, 2.0}, {0.0, 0.0, std::numeric_limits<double>::quiet_NaN()}};
      controller.vehicles.push_back(torques);
      VehicleConfig veh;
      veh.name = "probe";
      veh.initial[plant::kU] = 1.0;
      const test::OpenLoopSystem sys(Fleet{veh}, controller);
      Eigen::VectorXd y = sys.InitialState();
      try {
        Simulate(sys, &y, BothMethods(which, 5.0), nullptr);
        FAIL("the run did not stop");
      } catch (const SimulationError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find("non-finite") != std::string::npos);
        CHECK(what.find("vehicle 0 (probe) state '") != std::string::npos);
        CHECK(what.find("t = ") != std::string::npos);
        // The table is NaN from t = 1 s on; RK4 meets it in the step ending at 1 s or
        // the next one, the adaptive method in the step that first reaches past 1 s.
        CHECK(e.time() >= 1.0);
        CHECK(e.time() <= (which == 0 ? 1.015 : 3.0));
      }
    }
    SECTION("a NaN surge mass") {
      VehicleConfig veh;
      veh.name = "broken";
      veh.params.m11 = std::numeric_limits<double>::quiet_NaN();
      veh.initial[plant::kU] = 1.0;
      OpenLoopController controller;
      controller.vehicles.resize(2);  // zero torques
      const test::OpenLoopSystem sys(Fleet{VehicleConfig{}, veh}, controller);
      Eigen::VectorXd y = sys.InitialState();
      try {
        Simulate(sys, &y, BothMethods(which, 5.0), nullptr);
        FAIL("the run did not stop");
      } catch (const SimulationError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find("non-finite") != std::string::npos);
        CHECK(what.find("vehicle 1 (broken) state '") != std::string::npos);
        CHECK(what.find("t = ") != std::string::npos);
      }
    }
  }
}

}  // namespace simulator_test_file
}  // namespace auvform
