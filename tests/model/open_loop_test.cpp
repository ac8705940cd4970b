/// @file
/// The open-loop controller's torque signals (controller/open_loop.hpp) at points worked
/// out by hand, and the per-vehicle, per-channel routing through CalcVehicle.

#include <catch2/catch.hpp>

#include <cmath>

#include "controller/open_loop.hpp"

namespace auvform {
namespace open_loop_test_file {

TEST_CASE("step, table and sinusoid torque signals at hand-computed points", "[model][open_loop]") {
  const TorqueSignal step = StepSignal{2.0, 1.0, 5.0};
  CHECK(EvalTorqueSignal(step, 0.0) == 1.0);
  CHECK(EvalTorqueSignal(step, 1.999) == 1.0);
  CHECK(EvalTorqueSignal(step, 2.0) == 5.0);  // 'after' from the step time on
  CHECK(EvalTorqueSignal(step, 100.0) == 5.0);

  const TorqueSignal table = TableSignal{{0.0, 1.0, 3.0}, {0.0, 10.0, -10.0}};
  CHECK(EvalTorqueSignal(table, -1.0) == 0.0);             // held before the first time
  CHECK(EvalTorqueSignal(table, 0.5) == Approx(5.0));      // halfway 0 → 10
  CHECK(EvalTorqueSignal(table, 1.0) == Approx(10.0));
  CHECK(EvalTorqueSignal(table, 2.0) == Approx(0.0));      // halfway 10 → −10
  CHECK(EvalTorqueSignal(table, 2.5) == Approx(-5.0));     // three quarters 10 → −10
  CHECK(EvalTorqueSignal(table, 4.0) == -10.0);            // held after the last time

  // 1 + 2 sin(π/2·t) + 0.5 sin(π t + π/2)
  const TorqueSignal sine = SinusoidSignal{1.0, {{2.0, M_PI / 2, 0.0}, {0.5, M_PI, M_PI / 2}}};
  CHECK(EvalTorqueSignal(sine, 0.0) == Approx(1.5));             // 1 + 0 + 0.5
  CHECK(EvalTorqueSignal(sine, 1.0) == Approx(2.5));             // 1 + 2 − 0.5
  CHECK(EvalTorqueSignal(sine, 3.0) == Approx(-1.5));            // 1 − 2 − 0.5
  CHECK(EvalTorqueSignal(ConstantSignal{-7.0}, 12.0) == -7.0);
}

TEST_CASE("the open-loop controller routes signals per vehicle and channel", "[model][open_loop]") {
  OpenLoopController c;
  c.vehicles.resize(2);
  c.vehicles[0].channel[0] = ConstantSignal{100.0};
  c.vehicles[1].channel[1] = StepSignal{1.0, -3.0, 3.0};
  c.vehicles[1].channel[2] = TableSignal{{0.0, 2.0}, {0.0, 8.0}};
  const FleetLayout layout = FleetLayout::Make({0, 0});
  const VecX<double> y = VecX<double>::Zero(20);
  const Torque<double> t0 = c.CalcVehicle<double>(0, 1.5, y, layout, nullptr, nullptr);
  const Torque<double> t1 = c.CalcVehicle<double>(1, 1.5, y, layout, nullptr, nullptr);
  CHECK(t0 == Torque<double>(100.0, 0.0, 0.0));
  CHECK(t1[0] == 0.0);
  CHECK(t1[1] == 3.0);
  CHECK(t1[2] == Approx(6.0));  // 1.5/2 of the way to 8
  CHECK(c.StateSize(1) == 0);
}

}  // namespace open_loop_test_file
}  // namespace auvform
