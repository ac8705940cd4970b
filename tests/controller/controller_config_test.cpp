/// @file
/// Bad controller configurations are rejected by the FormationController
/// constructor with a std::invalid_argument that names the vehicle and the problem.

#include <catch2/catch.hpp>

#include <functional>
#include <stdexcept>
#include <string>

#include "controller/gains.hpp"
#include "tests/controller/default_scenario.hpp"

namespace auvform {
namespace controller_config_test_file {

/// The message of the std::invalid_argument thrown by the constructor for the default
/// scenario modified by `edit`; fails the test if none is thrown.
std::string RejectionOf(const std::function<void(FormationConfig&)>& edit) {
  test::FormationScenario sc = test::DefaultScenario(10.0);
  edit(sc.formation);
  try {
    FormationController controller(sc.formation, sc.fleet);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  FAIL("the configuration was accepted");
  return "";
}

using Catch::Matchers::Contains;

TEST_CASE("the default configuration is accepted", "[controller][config]") {
  const test::FormationScenario sc = test::DefaultScenario(10.0);
  CHECK_NOTHROW(FormationController(sc.formation, sc.fleet));
}

TEST_CASE("negative or zero gains are rejected naming the vehicle and gain", "[controller][config]") {
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[2].kp[1] = -40.0; }),
             Contains("vehicle 2") && Contains("kp"));
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[1].kd[0] = 0.0; }),
             Contains("vehicle 1") && Contains("kd"));
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[3].lambda[2] = -0.4; }),
             Contains("vehicle 3") && Contains("lambda"));
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[0].gamma_w = -20.0; }),
             Contains("vehicle 0") && Contains("gamma_w"));
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[1].rho_max = -1.0; }),
             Contains("vehicle 1") && Contains("rho_max"));
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[2].epsilon = 0.0; }),
             Contains("vehicle 2") && Contains("epsilon"));
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[3].kappa_v = -0.01; }),
             Contains("vehicle 3") && Contains("kappa_v"));
}

TEST_CASE("L = 0 is rejected", "[controller][config]") {
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[1].L = 0.0; }),
             Contains("vehicle 1") && Contains("L must be > 0"));
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[0].L = -1.0; }),
             Contains("vehicle 0") && Contains("L must be > 0"));
}

TEST_CASE("a hidden layer of size 0 with the NN on is rejected, with the NN off accepted", "[controller][config]") {
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[2].hidden = 0; }),
             Contains("vehicle 2") && Contains("hidden"));
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[2].hidden = kMaxHidden + 1; }),
             Contains("vehicle 2") && Contains("hidden"));
  test::FormationScenario sc = test::DefaultScenario(10.0);
  sc.formation.vehicles[2].hidden = 0;
  sc.formation.vehicles[2].nn_enabled = false;
  CHECK_NOTHROW(FormationController(sc.formation, sc.fleet));
}

TEST_CASE("a leader index that does not exist, or the vehicle itself, is rejected", "[controller][config]") {
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[3].leader = 4; }),
             Contains("vehicle 3") && Contains("leader index 4 does not exist"));
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[1].leader = -2; }),
             Contains("vehicle 1") && Contains("leader index -2 does not exist"));
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles[2].leader = 2; }),
             Contains("vehicle 2") && Contains("own leader"));
}

TEST_CASE("a cycle in the formation graph is rejected naming it", "[controller][config]") {
  CHECK_THAT(RejectionOf([](FormationConfig& c) {
               c.vehicles[1].leader = 2;
               c.vehicles[2].leader = 1;
             }),
             Contains("cycle") && Contains("1 -> 2 -> 1"));
  // A longer cycle with vehicle 3 hanging off it (3 -> 1 -> 2 -> 0 -> 1), found from 0.
  CHECK_THAT(RejectionOf([](FormationConfig& c) {
               c.vehicles[0].leader = 1;
               c.vehicles[1].leader = 2;
               c.vehicles[2].leader = 0;
               c.vehicles[3].leader = 1;
             }),
             Contains("cycle") && Contains("0 -> 1 -> 2 -> 0"));
  // A chain without a cycle is fine: 3 -> 2 -> 1 -> 0 -> reference.
  test::FormationScenario sc = test::DefaultScenario(10.0);
  sc.formation.vehicles[2].leader = 1;
  sc.formation.vehicles[3].leader = 2;
  CHECK_NOTHROW(FormationController(sc.formation, sc.fleet));
}

TEST_CASE("a vehicle count that differs from the fleet's is rejected", "[controller][config]") {
  CHECK_THAT(RejectionOf([](FormationConfig& c) { c.vehicles.pop_back(); }),
             Contains("3 vehicles") && Contains("fleet has 4"));
}

TEST_CASE("an unusable waypoint reference is rejected", "[controller][config]") {
  CHECK_THAT(RejectionOf([](FormationConfig& c) {
               c.reference.kind = ReferenceConfig::Kind::kWaypoints;
               c.reference.waypoints = {Eigen::Vector3d(0, 0, 5)};
             }),
             Contains("at least 2 points"));
}

TEST_CASE("the gain list names each gain once, with one field, and tune's variables in a row", "[controller][config]") {
  const VehicleControlConfig defaults;
  int next_variable = 0;
  for (int i = 0; i < kGainCount; ++i) {
    const GainSpec& g = kGains[i];
    INFO(g.key);
    CHECK((g.scalar == nullptr) != (g.axes == nullptr));
    CHECK(FindGain(g.key) == &g);
    CHECK(g.tune_lo < g.tune_hi);
    // Changing this gain, and only it, is seen by SameGainValues.
    for (int a = 0; a < g.Width(); ++a) {
      VehicleControlConfig changed = defaults;
      GainField(changed, g, a) += 1.0;
      CHECK_FALSE(SameGainValues(defaults, changed));
      for (const GainSpec& other : kGains) {
        for (int b = 0; b < other.Width(); ++b) {
          if (&other != &g || b != a) CHECK(GainValue(changed, other, b) == GainValue(defaults, other, b));
        }
      }
    }
    // SetGainEverywhere sets every axis.
    VehicleControlConfig set = defaults;
    SetGainEverywhere(set, g, 7.25);
    for (int a = 0; a < g.Width(); ++a) CHECK(GainValue(set, g, a) == 7.25);
    if (g.Has(gain_use::kTuneVariable)) {
      CHECK(TuneVariableIndex(g) == next_variable);
      next_variable += g.Width();
    } else {
      CHECK(TuneVariableIndex(g) == -1);
    }
  }
  CHECK(TuneVariableCount() == next_variable);
  CHECK(SameGainValues(defaults, VehicleControlConfig{}));
  CHECK(FindGain("hidden") == nullptr);
}

}  // namespace controller_config_test_file
}  // namespace auvform
