/// @file
/// The closed loop evaluates one τ_w(t) for all vehicles under bit for bit the same
/// disturbance (controller/closed_loop.hpp): which vehicles share, and that the derivative
/// and the probes are exactly those of evaluating every vehicle's own disturbance.

#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "tests/controller/default_scenario.hpp"

namespace auvform {
namespace closed_loop_test_file {

/// The default source under another type: the closed loop then evaluates every vehicle's
/// disturbance itself, the reference the shared evaluation must reproduce.
struct OwnEvaluationSource : FleetDisturbanceSource {};

std::vector<int> Sharing(const ClosedLoopSystem<FormationController>& sys) {
  std::vector<int> out;
  for (int i = 0; i < sys.vehicle_count(); ++i) out.push_back(sys.DisturbanceOf(i));
  return out;
}

TEST_CASE("vehicles under the same disturbance share one evaluation, with the same derivative", "[controller]") {
  test::FormationScenario sc = test::DefaultScenario(60.0);
  {
    const ClosedLoopSystem<FormationController> sys(sc.fleet, FormationController(sc.formation, sc.fleet));
    CHECK(Sharing(sys) == std::vector<int>{0, 0, 0, 0});  // one sea for the fleet
  }
  // Vehicle 2's surge wave a quarter period later: it has its own; 3 still shares 0's.
  SinusoidSignal shifted = test::Wave(10, 5, 0.2, 0.5 * M_PI);
  sc.fleet[2].disturbance.channel[0] = DisturbanceChannel(shifted, 15.0, 60.0);
  const FormationController controller(sc.formation, sc.fleet);
  const ClosedLoopSystem<FormationController> shared(sc.fleet, controller);
  const ClosedLoopSystem<FormationController, OwnEvaluationSource> own(sc.fleet, controller);
  CHECK(Sharing(shared) == std::vector<int>{0, 0, 2, 0});
  for (int i = 0; i < own.vehicle_count(); ++i) CHECK(own.DisturbanceOf(i) == i);
  // A state well into the run, then one derivative with the probes, at several times.
  Eigen::VectorXd y = shared.InitialState();
  IntegratorSettings settings;
  settings.t_final = 5.0;
  Simulate(shared, &y, settings, nullptr);
  for (const double t : {5.0, 5.005, 17.3}) {
    Eigen::VectorXd dy_shared(y.size()), dy_own(y.size());
    FleetProbe probe_shared(4), probe_own(4);
    shared.CalcDerivative(t, y, &dy_shared, &probe_shared);
    own.CalcDerivative(t, y, &dy_own, &probe_own);
    CHECK(std::memcmp(dy_shared.data(), dy_own.data(), sizeof(double) * static_cast<std::size_t>(y.size())) == 0);
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 5; ++k) CHECK(probe_shared[i].tau_w[k] == probe_own[i].tau_w[k]);
    }
    CHECK(probe_shared[2].tau_w[0] != probe_shared[3].tau_w[0]);  // 2 did not take 0's surge
  }
}

}  // namespace closed_loop_test_file
}  // namespace auvform
