// Scenario loader: every kind of bad input gives one line with file:line:col, the key, the
// value and what was expected; good input maps to the right structs.
#include "scenario/scenario.hpp"

#include "controller/formation_controller.hpp"
#include "controller/gains.hpp"
#include "tests/common/cli_support.hpp"

namespace auvform {
namespace scenario_test_file {

using test::LineOf;

// A small valid formation scenario, one key per line so each error has its own line.
const std::string kBase = R"(name: test
controller: formation
integrator:
  method: rk4
  dt: 0.01
  t_final: 1
  output_dt: 0.1
reference:
  type: helix
vehicles:
  - name: lead
    initial:
      position: [0, 0, 0]
    control:
      kp: 40
      L: 1
  - name: wing
    initial:
      slot_offset: [1, 0, 0]
    control:
      leader: 0
      offset: [-6, 6, 0]
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

std::string ErrorOf(const std::string& text) {
  try {
    LoadScenarioText(text, "t.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

/// The error must start at line `line` of t.yaml and mention `key` and `expected`.
void CheckError(const std::string& text, int line, const std::string& key,
                const std::string& expected) {
  const std::string msg = ErrorOf(text);
  INFO(msg);
  REQUIRE(line > 0);
  CHECK(msg.rfind("t.yaml:" + std::to_string(line) + ":", 0) == 0);
  CHECK(msg.find("'" + key + "'") != std::string::npos);
  CHECK(msg.find(expected) != std::string::npos);
  CHECK(msg.find('\n') == std::string::npos);
}

TEST_CASE("the base scenario loads", "[scenario]") {
  const Scenario sc = LoadScenarioText(kBase, "t.yaml");
  REQUIRE(sc.fleet.size() == 2);
  CHECK(sc.controller == ControllerKind::kFormation);
  CHECK(sc.fleet[1].name == "wing");
  CHECK(sc.formation.vehicles[0].leader == -1);
  CHECK(sc.formation.vehicles[1].leader == 0);
  // Slot of theory §8: ζ_r(0) of the default helix is (20, 0, 10); slot_1 = ζ_r(0) + Δ_1.
  const Eigen::Vector3d expected(20.0 - 6.0 + 1.0, 0.0 + 6.0, 10.0);
  CHECK((sc.fleet[1].initial.head<3>() - expected).norm() < 1e-12);
  CHECK(sc.fleet[0].initial.head<3>().norm() == 0.0);
}

TEST_CASE("every gain of controller/gains.hpp is read from the control block under its key, with its sign", "[scenario]") {
  // Each gain its own value (per axis: three), all in the lead's control block.
  std::string block;
  auto value = [](int i, int axis) { return 1.0 + 0.5 * i + 0.125 * axis; };
  for (int i = 0; i < kGainCount; ++i) {
    const GainSpec& g = kGains[i];
    block += "      " + std::string(g.key) + ": ";
    if (g.PerAxis()) {
      block += "[" + std::to_string(value(i, 0)) + ", " + std::to_string(value(i, 1)) + ", " +
               std::to_string(value(i, 2)) + "]\n";
    } else {
      block += std::to_string(value(i, 0)) + "\n";
    }
  }
  const std::string text = Replace(kBase, "      kp: 40\n      L: 1\n", block);
  const Scenario sc = LoadScenarioText(text, "t.yaml");
  for (int i = 0; i < kGainCount; ++i) {
    const GainSpec& g = kGains[i];
    INFO(g.key);
    for (int a = 0; a < g.Width(); ++a) CHECK(GainValue(sc.formation.vehicles[0], g, a) == value(i, a));
    // The second vehicle keeps the default.
    for (int a = 0; a < g.Width(); ++a) {
      CHECK(GainValue(sc.formation.vehicles[1], g, a) == GainValue(VehicleControlConfig{}, g, a));
    }
  }
  // Zero: accepted for the leakages, rejected for every other gain; −1 rejected for all.
  auto with = [](const GainSpec& g, const std::string& v) {
    return Replace(kBase, "      kp: 40\n      L: 1\n", "      " + std::string(g.key) + ": " + v + "\n");
  };
  for (const GainSpec& g : kGains) {
    INFO(g.key);
    const std::string at_zero = ErrorOf(with(g, g.PerAxis() ? "[1, 0, 1]" : "0"));
    if (g.sign == GainSign::kNonNegative) {
      CHECK(at_zero == "(no error)");
    } else {
      CHECK(at_zero.find("'vehicles[0].control." + std::string(g.key)) != std::string::npos);
      CHECK(at_zero.find("expected a positive number (" + std::string(g.unit) + ")") != std::string::npos);
    }
    const std::string negative = ErrorOf(with(g, "-1"));
    CHECK(negative.find("'vehicles[0].control." + std::string(g.key)) != std::string::npos);
    CHECK(negative.find(g.sign == GainSign::kNonNegative ? "expected a number >= 0" : "expected a positive number") !=
          std::string::npos);
  }
}

TEST_CASE("an unknown control key lists the keys in their order", "[scenario]") {
  const std::string text = Replace(kBase, "      kp: 40\n", "      kp: 40\n      kq: 1\n");
  CHECK(ErrorOf(text).find("expected one of: leader, offset, rotating_offset, L, kp, kd, lambda, hidden, gamma_w, "
                           "kappa_w, w_max, gamma_v, kappa_v, v_max, gamma_rho, kappa_rho, rho_max, epsilon, seed, "
                           "nn, robust, compensation") != std::string::npos);
}

TEST_CASE("the nominal-model compensation is a word of the control block, off by default", "[scenario]") {
  const Scenario plain = LoadScenarioText(kBase, "t.yaml");
  for (const auto& v : plain.formation.vehicles) CHECK_FALSE(v.compensation);
  const std::string on = Replace(kBase, "      kp: 40\n", "      kp: 40\n      compensation: nominal\n");
  CHECK(LoadScenarioText(on, "t.yaml").formation.vehicles[0].compensation);
  const std::string none = Replace(kBase, "      kp: 40\n", "      kp: 40\n      compensation: none\n");
  CHECK_FALSE(LoadScenarioText(none, "t.yaml").formation.vehicles[0].compensation);
  const std::string bad = Replace(kBase, "      kp: 40\n", "      kp: 40\n      compensation: exact\n");
  CheckError(bad, LineOf(bad, "compensation: exact"), "vehicles[0].control.compensation",
             "expected one of: none, nominal");
}

TEST_CASE("params are the controller's nominal model, plant the simulated one inside the uncertainty class", "[scenario]") {
  const std::string with_class = Replace(kBase, "    initial:\n      position: [0, 0, 0]\n",
                                         "    uncertainty:\n      m11: 0.05\n      d11: [-0.2, 0.1]\n"
                                         "    plant:\n      m11: 220\n      d11: 60\n"
                                         "    initial:\n      position: [0, 0, 0]\n");
  const Scenario sc = LoadScenarioText(with_class, "t.yaml");
  const AuvParams<double> defaults;
  CHECK(sc.fleet[0].params.m11 == 220.0);  // the plant is simulated
  CHECK(sc.fleet[0].params.d11 == 60.0);
  CHECK(sc.fleet[0].params.m22 == defaults.m22);  // unlisted: the nominal value
  REQUIRE(sc.fleet[0].nominal.has_value());
  CHECK(sc.fleet[0].nominal->m11 == defaults.m11);
  CHECK(sc.fleet[0].uncertainty.lo[0] == -0.05);
  CHECK(sc.fleet[0].uncertainty.hi[0] == 0.05);
  CHECK(sc.fleet[0].uncertainty.lo[5] == -0.2);
  CHECK(sc.fleet[0].uncertainty.hi[5] == 0.1);
  CHECK(sc.fleet[0].uncertainty.Declared());
  CHECK_FALSE(sc.fleet[1].uncertainty.Declared());
  CHECK_FALSE(sc.fleet[1].nominal.has_value());
  // The controller compensates with the nominal model, the plant runs the stated one.
  CHECK(FormationController(sc.formation, sc.fleet).nominal_params(0).m11 == defaults.m11);
  // A plant value outside its class, or a changed parameter the class does not widen.
  const std::string outside = Replace(with_class, "      m11: 220\n", "      m11: 230\n");
  CheckError(outside, LineOf(outside, "m11: 230"), "vehicles[0].plant.m11",
             "expected a value in [204.25, 225.75] kg: params.m11 = 215 kg with uncertainty.m11 = [-0.05, 0.05]");
  const std::string unwidened = Replace(with_class, "      d11: 60\n", "      d11: 60\n      d22: 101\n");
  CheckError(unwidened, LineOf(unwidened, "d22: 101"), "vehicles[0].plant.d22", "expected a value in [100, 100] kg/s");
  // Widths: a half-width in [0, 1) or [lo, hi] around 0.
  for (const char* bad : {"m11: 1.5", "m11: -0.1", "m11: [0.1, 0.2]", "m11: [-1, 0.1]", "m11: [-0.1, 0.1, 0.2]"}) {
    const std::string text = Replace(with_class, "      m11: 0.05\n", std::string("      ") + bad + "\n");
    INFO(bad);
    CheckError(text, LineOf(text, bad), "vehicles[0].uncertainty.m11", "a relative half-width in [0, 1)");
  }
}

TEST_CASE("unknown keys are rejected with the allowed ones", "[scenario]") {
  const std::string text = Replace(kBase, "  t_final: 1\n", "  t_final: 1\n  t_finl: 2\n");
  CheckError(text, LineOf(text, "t_finl"), "integrator.t_finl",
             "expected one of: method, dt, t_final, output_dt, rtol, atol");
  const std::string top = Replace(kBase, "name: test\n", "name: test\nvehicle: []\n");
  CheckError(top, 2, "vehicle", "unknown key");
}

TEST_CASE("wrong types are rejected", "[scenario]") {
  const std::string text = Replace(kBase, "dt: 0.01", "dt: fast");
  CheckError(text, LineOf(text, "dt: fast"), "integrator.dt",
             "value 'fast' — expected a positive number (s)");
  const std::string quoted = Replace(kBase, "dt: 0.01", "dt: \"0.01\"");
  CheckError(quoted, LineOf(quoted, "dt: \""), "integrator.dt", "a positive number (s)");
  const std::string vec = Replace(kBase, "offset: [-6, 6, 0]", "offset: [-6, 6]");
  CheckError(vec, LineOf(vec, "offset: [-6, 6]"), "vehicles[1].control.offset",
             "a list of 3 numbers");
  const std::string boolean = Replace(kBase, "      L: 1\n", "      L: 1\n      nn: maybe\n");
  CheckError(boolean, LineOf(boolean, "nn: maybe"), "vehicles[0].control.nn", "true or false");
}

TEST_CASE("out-of-range values are rejected", "[scenario]") {
  const std::string theta = Replace(kBase, "controller: formation\n",
                                    "controller: formation\ntheta_max: 2\n");
  CheckError(theta, 3, "theta_max", "value '2' — expected a number in (0, 1.5708) (rad)");
  const std::string kp = Replace(kBase, "kp: 40", "kp: -3");
  CheckError(kp, LineOf(kp, "kp: -3"), "vehicles[0].control.kp",
             "value '-3' — expected a positive number (N)");
  const std::string L = Replace(kBase, "L: 1", "L: 0");
  CheckError(L, LineOf(L, "L: 0"), "vehicles[0].control.L", "expected a positive number (m)");
  const std::string pitch =
      Replace(kBase, "      position: [0, 0, 0]\n", "      position: [0, 0, 0]\n      theta: 1.4\n");
  CheckError(pitch, LineOf(pitch, "theta: 1.4"), "vehicles[0].initial.theta", "(-1.4, 1.4)");
}

TEST_CASE("missing required keys name the key and what was expected", "[scenario]") {
  const std::string text = Replace(kBase, "  t_final: 1\n", "");
  CheckError(text, LineOf(text, "integrator:"), "integrator.t_final",
             "missing required key 'integrator.t_final' — expected a positive number (s)");
  const std::string no_integrator =
      Replace(kBase, "integrator:\n  method: rk4\n  dt: 0.01\n  t_final: 1\n  output_dt: 0.1\n", "");
  CheckError(no_integrator, 1, "integrator", "missing required key 'integrator'");
  const std::string no_initial = Replace(kBase, "    initial:\n      position: [0, 0, 0]\n", "");
  CheckError(no_initial, LineOf(no_initial, "  - name: lead"), "vehicles[0].initial",
             "missing required key");
  CheckError("name: x\ncontroller: open_loop\nintegrator: {dt: 0.01, t_final: 1}\nvehicles: []\n",
             4, "vehicles", "at least one vehicle");
}

TEST_CASE("bad formation graphs are rejected", "[scenario]") {
  const std::string range = Replace(kBase, "leader: 0", "leader: 5");
  CheckError(range, LineOf(range, "leader: 5"), "vehicles[1].control.leader",
             "'reference' or the index of another vehicle (0..1)");
  const std::string self = Replace(kBase, "leader: 0", "leader: 1");
  CheckError(self, LineOf(self, "leader: 1"), "vehicles[1].control.leader",
             "cannot follow itself");
  const std::string cycle = Replace(kBase, "      kp: 40\n", "      kp: 40\n      leader: 1\n");
  CheckError(cycle, LineOf(cycle, "leader: 1"), "vehicles[0].control.leader",
             "found the cycle lead -> wing -> lead");
}

TEST_CASE("NN size 0 needs nn: false", "[scenario]") {
  const std::string on = Replace(kBase, "      L: 1\n", "      L: 1\n      hidden: 0\n");
  CheckError(on, LineOf(on, "hidden: 0"), "vehicles[0].control.hidden", "1..64");
  const std::string off =
      Replace(kBase, "      L: 1\n", "      L: 1\n      nn: false\n      hidden: 0\n");
  const Scenario sc = LoadScenarioText(off, "t.yaml");
  CHECK(sc.formation.vehicles[0].hidden == 0);
  CHECK_FALSE(sc.formation.vehicles[0].nn_enabled);
}

TEST_CASE("a disturbance above its bound is rejected", "[scenario]") {
  const std::string over = Replace(kBase, "  - name: wing\n",
                                   "    disturbance:\n      bound: [1, 1, 1, 1, 1]\n"
                                   "      u: {type: constant, value: 2}\n  - name: wing\n");
  CheckError(over, LineOf(over, "u: {type"), "vehicles[0].disturbance.u", "within its bound");
  const std::string no_bound = Replace(kBase, "  - name: wing\n",
                                       "    disturbance:\n      u: {type: constant, value: 2}\n"
                                       "  - name: wing\n");
  CheckError(no_bound, LineOf(no_bound, "disturbance:"), "vehicles[0].disturbance.bound",
             "missing required key");
}

TEST_CASE("output_dt and t_final must be multiples of the RK4 step", "[scenario]") {
  const std::string out = Replace(kBase, "output_dt: 0.1", "output_dt: 0.015");
  CheckError(out, LineOf(out, "output_dt"), "integrator.output_dt", "multiple of dt = 0.01 s");
  const std::string fin = Replace(kBase, "t_final: 1", "t_final: 1.005");
  CheckError(fin, LineOf(fin, "t_final"), "integrator.t_final", "multiple of dt");
  const std::string adaptive = Replace(out, "method: rk4", "method: adaptive");
  CHECK(LoadScenarioText(adaptive, "t.yaml").integrator.output_dt == 0.015);
}

TEST_CASE("sections of the other controller are rejected", "[scenario]") {
  const std::string text = Replace(kBase, "      kp: 40\n",
                                   "      kp: 40\n    open_loop:\n      tau_u: {type: constant, value: 1}\n");
  CheckError(text, LineOf(text, "open_loop:"), "vehicles[0].open_loop", "controller: open_loop");
  const std::string both = Replace(kBase, "      slot_offset: [1, 0, 0]\n",
                                   "      slot_offset: [1, 0, 0]\n      position: [0, 0, 0]\n");
  CheckError(both, LineOf(both, "slot_offset"), "vehicles[1].initial.slot_offset", "exactly one");
}

TEST_CASE("YAML syntax errors and unreadable files are one line", "[scenario]") {
  const std::string msg = ErrorOf("name: [a\n");
  CHECK(msg.rfind("t.yaml:", 0) == 0);
  CHECK(msg.find("YAML syntax error") != std::string::npos);
  try {
    LoadScenarioFile("/nonexistent/dir/x.yaml");
    FAIL("no error");
  } catch (const ScenarioError& e) {
    CHECK(std::string(e.what()).find("/nonexistent/dir/x.yaml:1:1: cannot open") == 0);
  }
}

TEST_CASE("defaults are overridden key by key, and seeds derive from the top-level seed",
          "[scenario]") {
  const std::string text = Replace(kBase, "vehicles:\n",
                                   "seed: 5\ndefaults:\n  control:\n    kp: 10\n    kd: [1, 2, 3]\n"
                                   "  limits: {tau_u: 100}\nvehicles:\n");
  const Scenario sc = LoadScenarioText(text, "t.yaml");
  CHECK(sc.formation.vehicles[0].kp == Eigen::Vector3d(40, 40, 40));
  CHECK(sc.formation.vehicles[1].kp == Eigen::Vector3d(10, 10, 10));
  CHECK(sc.formation.vehicles[1].kd == Eigen::Vector3d(1, 2, 3));
  CHECK(sc.fleet[1].limits.tau_u == 100.0);
  CHECK(sc.fleet[1].limits.tau_q == 150.0);
  CHECK(sc.formation.vehicles[0].seed == 5);
  CHECK(sc.formation.vehicles[1].seed == 6);
  const Scenario over = LoadScenarioText(text, "t.yaml", 11);
  CHECK(over.seed == 11);
  CHECK(over.formation.vehicles[1].seed == 12);
  const std::string kp_default = Replace(text, "    kp: 10\n", "    kp: 0\n");
  CheckError(kp_default, LineOf(kp_default, "kp: 0"), "defaults.control.kp", "positive");
}

TEST_CASE("open-loop torque signals are read", "[scenario]") {
  const std::string text = R"(name: ol
controller: open_loop
integrator: {dt: 0.01, t_final: 2}
vehicles:
  - initial: {position: [1, 2, 3], psi: 0.5}
    open_loop:
      tau_u: {type: step, time: 1, after: 100}
      tau_q: {type: sinusoid, amplitude: 5, frequency: 0.5}
      tau_r: {type: table, times: [0, 10, 20], values: [0, 5, 0]}
)";
  const Scenario sc = LoadScenarioText(text, "ol.yaml");
  CHECK(sc.fleet[0].name == "auv0");
  CHECK(sc.fleet[0].initial[plant::kPsi] == 0.5);
  const auto& v = sc.open_loop.vehicles[0];
  CHECK(EvalTorqueSignal(v.channel[0], 0.5) == 0.0);
  CHECK(EvalTorqueSignal(v.channel[0], 1.5) == 100.0);
  CHECK(EvalTorqueSignal(v.channel[1], 1.0) == Approx(5 * std::sin(0.5)));
  CHECK(EvalTorqueSignal(v.channel[2], 5.0) == Approx(2.5));
  CHECK(sc.integrator.output_dt == Approx(0.1));
  const std::string bad = Replace(text, "times: [0, 10, 20]", "times: [0, 10, 10]");
  CheckError(bad, LineOf(bad, "times:"), "vehicles[0].open_loop.tau_r.times[2]", "greater than");
  const std::string slot = Replace(text, "position: [1, 2, 3]", "slot_offset: [1, 2, 3]");
  CheckError(slot, LineOf(slot, "slot_offset"), "vehicles[0].initial.slot_offset",
             "controller: formation");
}

}  // namespace scenario_test_file
}  // namespace auvform
