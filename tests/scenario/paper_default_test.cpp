// The shipped scenarios: paper_default.yaml holds exactly the theory §8 values, the
// built-in default is that file byte for byte, and open_loop_step.yaml is one AUV.
#include <cmath>

#include "tests/common/cli_support.hpp"
#include "scenario/scenario.hpp"
#include "common/sha256.hpp"
#include "controller/reference.hpp"

namespace auvform {
namespace paper_default_test_file {

const std::string kPaperDefault = test::SourcePath("scenarios/paper_default.yaml");

TEST_CASE("SHA-256 matches the FIPS 180-2 test vectors", "[scenario]") {
  CHECK(Sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(Sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST_CASE("the built-in default is scenarios/paper_default.yaml", "[scenario]") {
  const Scenario file = LoadScenarioFile(kPaperDefault);
  const Scenario builtin = LoadBuiltinScenario();
  CHECK(builtin.text == test::ReadText(kPaperDefault));
  CHECK(builtin.hash == file.hash);
  CHECK(builtin.hash == Sha256Hex(test::ReadText(kPaperDefault)));
  CHECK(builtin.display_path == "built-in:paper_default.yaml");
}

TEST_CASE("paper_default.yaml holds the docs/theory.md §8 values", "[scenario]") {
  const Scenario sc = LoadScenarioFile(kPaperDefault);
  REQUIRE(sc.fleet.size() == 4);
  CHECK(sc.controller == ControllerKind::kFormation);
  CHECK(sc.integrator.method == IntegratorSettings::Method::kRk4);
  CHECK(sc.integrator.dt == 0.01);
  CHECK(sc.integrator.t_final == 400.0);
  // ζ_r(t) = [20 cos 0.05t, 20 sin 0.05t, 10 + 0.05t].
  for (double t : {0.0, 37.0, 400.0}) {
    const Eigen::Vector3d zr = EvalReference(sc.formation.reference, t).position;
    CHECK(zr.x() == Approx(20 * std::cos(0.05 * t)).margin(1e-12));
    CHECK(zr.y() == Approx(20 * std::sin(0.05 * t)).margin(1e-12));
    CHECK(zr.z() == Approx(10 + 0.05 * t).margin(1e-12));
  }
  const Eigen::Vector3d delta[4] = {{0, 0, 0}, {-6, 6, 0}, {-6, -6, 0}, {-12, 0, 3}};
  const Eigen::Vector3d start[4] = {{3, -3, 2}, {-4, 2, -1}, {2, 4, 1}, {-3, -3, -2}};
  const double psi[4] = {0, 0.8, 2.0, -0.5};
  const Eigen::Vector3d zeta_r0(20, 0, 10);
  for (int i = 0; i < 4; ++i) {
    INFO("vehicle " << i);
    const VehicleConfig& v = sc.fleet[static_cast<std::size_t>(i)];
    const VehicleControlConfig& c = sc.formation.vehicles[static_cast<std::size_t>(i)];
    CHECK(c.leader == (i == 0 ? -1 : 0));
    CHECK(c.offset == delta[i]);
    CHECK_FALSE(c.rotating_offset);
    CHECK((v.initial.head<3>() - (zeta_r0 + delta[i] + start[i])).norm() < 1e-12);
    CHECK(v.initial[plant::kPsi] == psi[i]);
    CHECK(v.initial[plant::kTheta] == 0.0);
    CHECK(v.initial.tail<5>().norm() == 0.0);
    CHECK(c.L == 1.0);
    CHECK(c.kp == Eigen::Vector3d::Constant(40));
    CHECK(c.kd == Eigen::Vector3d::Constant(80));
    CHECK(c.lambda == Eigen::Vector3d::Constant(0.4));
    CHECK(c.hidden == 10);
    CHECK((c.gamma_w == 20 && c.kappa_w == 0.01 && c.w_max == 200));
    CHECK((c.gamma_v == 1 && c.kappa_v == 0.01 && c.v_max == 30));
    CHECK((c.gamma_rho == 5 && c.kappa_rho == 0.05 && c.rho_max == 60));
    CHECK(c.epsilon == 0.2);
    CHECK((c.nn_enabled && c.robust_enabled));
    CHECK((v.limits.tau_u == 300 && v.limits.tau_q == 150 && v.limits.tau_r == 150));
    CHECK((v.params.m11 == 215 && v.params.m22 == 265 && v.params.m33 == 265));
    CHECK((v.params.m55 == 80 && v.params.m66 == 80 && v.params.d11 == 70));
    CHECK((v.params.d22 == 100 && v.params.d33 == 100 && v.params.d55 == 50));
    CHECK((v.params.d66 == 50 && v.params.rho_g_nabla_gml == 36.26));
    CHECK(v.disturbance.bound == (DisturbanceVec<double>() << 15, 5, 5, 2, 2).finished());
    for (double t : {0.0, 3.3, 250.0}) {
      const DisturbanceVec<double> d = v.disturbance.Eval(t);
      CHECK(d[0] == Approx(10 + 5 * std::sin(0.2 * t)).margin(1e-12));
      CHECK(d[1] == Approx(5 * std::sin(0.1 * t)).margin(1e-12));
      CHECK(d[2] == Approx(5 * std::cos(0.1 * t)).margin(1e-12));
      CHECK(d[3] == Approx(2 * std::sin(0.2 * t)).margin(1e-12));
      CHECK(d[4] == Approx(2 * std::cos(0.2 * t)).margin(1e-12));
    }
  }
}

TEST_CASE("open_loop_step.yaml: one AUV with step torques, no disturbance", "[scenario]") {
  const Scenario sc = LoadScenarioFile(test::SourcePath("scenarios/open_loop_step.yaml"));
  REQUIRE(sc.fleet.size() == 1);
  CHECK(sc.controller == ControllerKind::kOpenLoop);
  CHECK(sc.fleet[0].disturbance.Eval(10.0).norm() == 0.0);
  const auto& ch = sc.open_loop.vehicles[0].channel;
  CHECK(EvalTorqueSignal(ch[0], 0.5) == 0.0);
  CHECK(EvalTorqueSignal(ch[0], 2.0) == 100.0);
  CHECK(EvalTorqueSignal(ch[2], 19.0) == 0.0);
  CHECK(EvalTorqueSignal(ch[2], 21.0) == 5.0);
}

}  // namespace paper_default_test_file
}  // namespace auvform
