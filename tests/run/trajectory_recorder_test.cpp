// TrajectoryRecorder: statistics over every step, computed independently here.
#include "run/trajectory_recorder.hpp"

#include <cmath>
#include <cstdlib>

#include "tests/common/cli_support.hpp"
#include "run/run_scenario.hpp"

namespace auvform {
namespace trajectory_recorder_test_file {

std::string OpenLoopText(const std::string& method, const std::string& tau_u) {
  return "name: sat\ncontroller: open_loop\nintegrator: {method: " + method +
         ", dt: 0.01, t_final: 2, output_dt: 0.5}\nvehicles:\n"
         "  - initial: {position: [0, 0, 0]}\n    open_loop:\n      tau_u: " + tau_u + "\n";
}

TEST_CASE("saturated time and peaks of an open-loop run above the limit", "[recorder]") {
  for (const std::string method : {"rk4", "adaptive"}) {
    INFO(method);
    const Scenario sc =
        LoadScenarioText(OpenLoopText(method, "{type: constant, value: 400}"), "sat.yaml");
    const RunResult r = RunScenario(sc);
    REQUIRE_FALSE(r.failed);
    const VehicleRunStats& s = r.recorder->stats(0);
    CHECK(s.saturated_time[0] == Approx(2.0).margin(1e-9));  // τ_c = 400 N > τ̄_u = 300 N always
    CHECK(s.saturated_time[1] == 0.0);
    CHECK(s.saturated_time[2] == 0.0);
    CHECK(s.peak_tau_commanded[0] == 400.0);
    CHECK(s.peak_tau_applied[0] == 300.0);
    CHECK_FALSE(s.late_error_max.has_value());
    CHECK(r.recorder->row_count() == 5);  // t = 0, 0.5, 1, 1.5, 2
  }
  const Scenario step = LoadScenarioText(
      OpenLoopText("rk4", "{type: step, time: 0.5, before: 0, after: -301}"), "step.yaml");
  const RunResult r = RunScenario(step);
  CHECK(r.recorder->stats(0).saturated_time[0] == Approx(1.5).margin(0.01 + 1e-9));
  CHECK(r.recorder->stats(0).peak_tau_applied[0] == 300.0);
}

TEST_CASE("final state is the last step's state and rows are bit-exact", "[recorder]") {
  const Scenario sc =
      LoadScenarioText(OpenLoopText("rk4", "{type: constant, value: 50}"), "c.yaml");
  const RunResult r = RunScenario(sc);
  const auto& cols = r.recorder->columns();
  REQUIRE(cols.size() == 1 + 21);
  CHECK(cols[0] == "t[s]");
  CHECK(cols[1] == "auv0.x[m]");
  CHECK(cols[6] == "auv0.u[m/s]");
  CHECK(cols[11] == "auv0.tau_c_u[N]");
  CHECK(cols[15] == "auv0.tau_s_q[N*m]");
  CHECK(cols[21] == "auv0.tau_w_r[N*m]");
  const std::size_t n = cols.size();
  const std::size_t last = r.recorder->row_count() - 1;
  const auto& data = r.recorder->data();
  CHECK(data[last * n] == 2.0);
  for (int k = 0; k < kPlantSize; ++k) {
    CHECK(data[last * n + 1 + static_cast<std::size_t>(k)] == r.recorder->stats(0).final_state[k]);
  }
  // Every CSV number reads back to the same double.
  const auto lines = test::Lines(r.recorder->Csv());
  REQUIRE(lines.size() == r.recorder->row_count() + 1);
  for (std::size_t row = 0; row + 1 < lines.size(); ++row) {
    std::stringstream cells(lines[row + 1]);
    std::size_t col = 0;
    for (std::string cell; std::getline(cells, cell, ','); ++col) {
      REQUIRE(col < n);
      CHECK(std::strtod(cell.c_str(), nullptr) == data[row * n + col]);
    }
    CHECK(col == n);
  }
}

TEST_CASE("late error and settle time of a synthetic formation error", "[recorder]") {
  Fleet fleet(1);
  fleet[0].name = "v";
  TrajectoryRecorder rec(fleet, true, 10.0, 0.5);
  CHECK(rec.columns().size() == 1 + 39);
  CHECK(rec.columns()[22] == "v.zeta_x[m]");
  CHECK(rec.columns()[33] == "v.rfilt_z[m/s]");
  CHECK(rec.columns()[34] == "v.W_norm[-]");
  CHECK(rec.columns()[39] == "v.sat_r[0/1]");
  Eigen::VectorXd y = Eigen::VectorXd::Zero(kPlantSize);
  FleetProbe probe(1);
  double late_max = 0.0;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.5 * k;
    const double e = 2.0 * std::exp(-t);  // ≥ 0.5 exactly for t ≤ ln 4 ≈ 1.386
    probe[0].error = Eigen::Vector3d(0.6 * e, 0.0, 0.8 * e);
    if (t >= 5.0) late_max = std::max(late_max, e);
    rec.Observe(t, y, probe, true);
  }
  CHECK(rec.stats(0).settle_time.value() == 1.5);  // first sample after t = 1.0
  CHECK(rec.stats(0).late_error_max.value() == Approx(late_max).epsilon(1e-14));
  CHECK(rec.stats(0).peak_error == Approx(2.0));
  probe[0].error = Eigen::Vector3d(0.5, 0.0, 0.0);  // back on the threshold at the end
  rec.Observe(10.5, y, probe, false);
  CHECK_FALSE(rec.stats(0).settle_time.has_value());
  CHECK(rec.VehiclesJson()[0]["settle_time"].is_null());
  CHECK(rec.row_count() == 21);
}

}  // namespace trajectory_recorder_test_file
}  // namespace auvform
