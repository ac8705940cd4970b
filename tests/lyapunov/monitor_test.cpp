// The O5 verdicts of one run and their JSON/CSV plumbing: the semi-global
// verdict with its numbers, the envelope (PROVED / REFUTED / INCONCLUSIVE), saturation
// events, A0 and the CSV columns, checked against the theory §5 formulas written out here.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "lyapunov/monitor_output.hpp"
#include "tests/lyapunov/lyapunov_fixtures.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace monitor_test_file {

using Json = nlohmann::ordered_json;

std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

double RelErr(double a, double b) { return std::fabs(a - b) / std::max({std::fabs(a), std::fabs(b), 1e-300}); }

TEST_CASE("default gains: the semi-global condition fails, so there is no envelope") {
  const test::MonitoredRun run = test::RunMonitored(test::DefaultScenario(5.0), 5.0);
  const Json j = lyapunov::MonitorJson(run.result);
  // c = ½κ_W W_M² + ½κ_V V_M² + ½κ_ρ ρ_M² + 0.8355 ρ_M ϵ at the §8 gains (theory §5).
  const double c = 0.5 * 0.01 * 200 * 200 + 0.5 * 0.01 * 30 * 30 + 0.5 * 0.05 * 60 * 60 + 0.8355 * 60 * 0.2;
  for (const Json& v : j["vehicles"]) {
    INFO(v["name"].get<std::string>());
    CHECK(v["semi_global"]["verdict"] == "INCONCLUSIVE");
    CHECK(RelErr(v["semi_global"]["c"].get<double>(), c) < 1e-14);
    CHECK(v["semi_global"]["threshold"].get<double>() == Approx(0.4 * 40).epsilon(1e-14));
    CHECK(v["envelope"]["verdict"] == "INCONCLUSIVE");
    CHECK(v["r_inf"].is_null());
    CHECK(v["e_inf"].is_null());
    CHECK(v["tightness_ratio"].is_null());
    CHECK(v["F_residual_max"].get<double>() <= lyapunov::kIdentityTolerance);
    CHECK(v["dVdt_residual_max"].get<double>() <= lyapunov::kIdentityTolerance);
  }
  // No envelope: the V_env and e_env_bound cells are empty; the two dV_e/dt columns agree.
  const auto rows = ParseCsv(lyapunov::MonitorCsv(run.result));
  REQUIRE(rows.size() == 1 + 51);
  REQUIRE(rows[0].size() == 1 + 8 * 4);
  CHECK(rows[0][4] == "leader.V_env[J;empty=n/a]");
  for (std::size_t n = 1; n < rows.size(); ++n) {
    REQUIRE(rows[n].size() == rows[0].size());
    CHECK(rows[n][4].empty());
    CHECK(rows[n][5].empty());
    CHECK(RelErr(std::stod(rows[n][2]), std::stod(rows[n][3])) < 1e-9);
  }
}

TEST_CASE("semi-global gains: the JSON numbers satisfy the docs/theory.md §5 formulas") {
  const test::MonitoredRun run = test::RunMonitored(test::SemiGlobalScenario(5.0), 5.0);
  REQUIRE_FALSE(run.failed);
  const Json j = lyapunov::MonitorJson(run.result);
  const double c = 0.5 * 0.01 * 30 * 30 + 0.5 * 0.1 * 10 * 10 + 0.5 * 0.05 * 10 * 10 + 0.8355 * 10 * 0.2;
  const double m1 = 80.0, m2 = 215.0;  // min/max of (m11, m66/L², m55/L²), L = 1 (theory §2)
  const auto rows = ParseCsv(lyapunov::MonitorCsv(run.result));
  for (std::size_t i = 0; i < 4; ++i) {
    const Json& v = j["vehicles"][i];
    const Json& sg = v["semi_global"];
    INFO(v["name"].get<std::string>());
    REQUIRE(sg["verdict"] == "NOT REFUTED");  // the condition holds, in floating point
    CHECK(RelErr(sg["c"].get<double>(), c) < 1e-14);
    CHECK(sg["threshold"].get<double>() == Approx(18.0).epsilon(1e-14));
    const double v_bar = sg["V_bar"].get<double>(), alpha = sg["alpha"].get<double>();
    CHECK(v_bar >= sg["V_bar0"].get<double>());
    // α(V̄) = min{β(ē)λ, 2k_d tanh(r̄)/(r̄ m₂), κ_Wγ_W, κ_Vγ_V, κ_ργ}, ē, r̄ of the level V̄.
    auto alpha_at = [m1, m2](double level) {
      const double e_bar = std::acosh(std::exp(level / 30.0)), r_bar = std::sqrt(2.0 * level / m1);
      const double beta = std::pow(std::tanh(e_bar), 2) / std::log(std::cosh(e_bar));
      return std::min({beta * 0.6, 2.0 * 40.0 * std::tanh(r_bar) / (r_bar * m2), 0.01 * 5.0,
                       0.1 * 10.0, 0.05 * 5.0});
    };
    CHECK(RelErr(alpha, alpha_at(v_bar)) < 1e-9);
    CHECK(c <= alpha * v_bar);  // {V ≤ V̄} is invariant
    // The ultimate bounds use the rate at V̄*, the certified root of α(V̄)V̄ = c (§5.8).
    const double v_star = sg["V_bar_star"].get<double>(), alpha_star = sg["alpha_star"].get<double>();
    CHECK(v_star <= v_bar);
    CHECK(RelErr(alpha_star, alpha_at(v_star)) < 1e-9);
    CHECK(c <= alpha_star * v_star);
    CHECK(c > alpha_at(0.999 * v_star) * 0.999 * v_star);  // V̄* is the root, not far above it
    CHECK(alpha_star >= alpha);  // α is non-increasing in V̄
    auto e_bound = [c](double rate, double r_inf) {
      double e = std::acosh(std::exp(c / (rate * 30.0)));
      if (r_inf < 0.6) e = std::min(e, std::atanh(r_inf / 0.6));
      return e;
    };
    const double r_inf = std::sqrt(2.0 * c / (alpha_star * m1));
    CHECK(RelErr(v["r_inf"].get<double>(), r_inf) < 1e-12);
    const double e_inf = e_bound(alpha_star, r_inf);
    const double e_inf_at_v_bar = e_bound(alpha, std::sqrt(2.0 * c / (alpha * m1)));
    for (int k = 0; k < 3; ++k) {
      CHECK(RelErr(v["e_inf"][k].get<double>(), e_inf) < 1e-12);
      CHECK(RelErr(sg["e_inf_at_V_bar"][k].get<double>(), e_inf_at_v_bar) < 1e-12);
    }
    CHECK(e_inf <= e_inf_at_v_bar);
    double late = 0.0;
    for (int k = 0; k < 3; ++k) late = std::max(late, v["late_abs_error_max"][k].get<double>());
    CHECK(RelErr(v["tightness_ratio"].get<double>(), late / e_inf) < 1e-12);
    // V_env(t) = V̄e^{−αt} + (c/α)(1 − e^{−αt}), its error bound arccosh(exp(V_env/k_p)).
    for (std::size_t n = 1; n < rows.size(); ++n) {
      const double t = std::stod(rows[n][0]);
      const double v_env = v_bar * std::exp(-alpha * t) + c / alpha * (1.0 - std::exp(-alpha * t));
      CHECK(RelErr(std::stod(rows[n][1 + 8 * i + 3]), v_env) < 1e-12);
      CHECK(RelErr(std::stod(rows[n][1 + 8 * i + 4]), std::acosh(std::exp(v_env / 30.0))) < 1e-9);
      CHECK(std::stod(rows[n][1 + 8 * i]) <= v_env);
    }
    CHECK(v["envelope"]["verdict"] == "NOT REFUTED");
    CHECK(v["envelope"]["max_ratio_V_e_over_V_env"].get<double>() < 1.0);
  }
  CHECK(j["H_sat"]["verdict"] == "NOT REFUTED");  // sampled on this run: the vocabulary's word
  CHECK(lyapunov::SummarizeFleet(run.result).h_sat == Verdict::kNotRefuted);
}

TEST_CASE("a surge disturbance beyond rho_M refutes the envelope and names the hypothesis") {
  // |τ_ζ,c| ≤ k_p + k_d + W_M√(N_h+1) + ρ_M ≈ 180 N at these gains, so a constant 450 N
  // surge push cannot be compensated: the formation error grows until V_e leaves V_env.
  const double horizon = 40.0;
  test::FormationScenario sc = test::SemiGlobalScenario(horizon);
  VehicleDisturbance& d = sc.fleet[0].disturbance;
  d.bound[0] = 450.0;
  d.channel[0] = DisturbanceChannel(ConstantSignal{450.0}, 450.0, horizon);
  const test::MonitoredRun run = test::RunMonitored(sc, horizon);
  const lyapunov::VehicleResult& leader = run.result.vehicles[0];
  CHECK(leader.semi_global.verdict == Verdict::kNotRefuted);  // floating point: never PROVED
  REQUIRE(leader.envelope.verdict == Verdict::kRefuted);
  CHECK(leader.envelope.v_e_at > leader.envelope.v_env_at);
  CHECK(leader.envelope.t_violation > 0.0);
  CHECK(leader.assumptions.rho_needed > 400.0);
  CHECK_FALSE(leader.assumptions.rho_held);
  const Json j = lyapunov::MonitorJson(run.result);
  const Json& env = j["vehicles"][0]["envelope"];
  CHECK(env["verdict"] == "REFUTED");
  CHECK(env["first_violation"]["t"].get<double>() == leader.envelope.t_violation);
  CHECK(env["first_violation"]["state"].contains("theta"));
  const Json& voided = env["hypotheses_not_met_on_this_run"];
  CHECK(std::any_of(voided.begin(), voided.end(), [](const Json& s) {
    return s.get<std::string>().rfind("rho <= rho_M", 0) == 0;
  }));
}

TEST_CASE("saturation events are counted and void H_sat in the JSON") {
  test::FormationScenario sc = test::DefaultScenario(5.0);
  for (auto& veh : sc.fleet) veh.limits.tau_r = 40.0;  // N·m, far below the start's demand
  const test::MonitoredRun run = test::RunMonitored(sc, 5.0);
  const Json j = lyapunov::MonitorJson(run.result);
  CHECK(j["H_sat"]["verdict"] == "REFUTED");
  CHECK(lyapunov::SummarizeFleet(run.result).h_sat == Verdict::kRefuted);
  for (std::size_t i = 0; i < 4; ++i) {
    const lyapunov::SaturationResult& s = run.result.vehicles[i].saturation;
    CHECK(s.events[2] >= 1);
    CHECK(s.time[2] > 0.0);
    CHECK(s.peak[2] > 40.0);
    CHECK(j["vehicles"][i]["saturation"]["total_events"].get<int>() == s.events.sum());
    CHECK(j["vehicles"][i]["saturation"]["verdict"] == "REFUTED");
    CHECK(j["vehicles"][i]["saturation"]["H_sat"].get<std::string>().rfind("REFUTED (sampled): ", 0) == 0);
    // The identities hold with saturation too: the §5 RHS carries rᵀJ⁻ᵀ(τ_s − τ_c).
    CHECK(run.result.vehicles[i].dvdt_check.verdict == Verdict::kNotRefuted);
  }
}

TEST_CASE("a vehicle without the NN: W = V = 0 declared, c, alpha and V_bar0 without weight terms, all of F "
          "left to rho") {
  test::FormationScenario sc = test::SemiGlobalScenario(5.0);
  sc.formation.vehicles[1].nn_enabled = false;
  const test::MonitoredRun run = test::RunMonitored(sc, 5.0);
  const lyapunov::VehicleResult& v = run.result.vehicles[1];
  const lyapunov::VehicleResult& full = run.result.vehicles[0];
  REQUIRE(full.semi_global.verdict == Verdict::kNotRefuted);
  // The same gains as vehicle 0: c loses exactly 1/2 kappa_W W_M^2 + 1/2 kappa_V V_M^2.
  const VehicleControlConfig& g = sc.formation.vehicles[1];
  const double weights = 0.5 * g.kappa_w * g.w_max * g.w_max + 0.5 * g.kappa_v * g.v_max * g.v_max;
  REQUIRE(weights > 0.0);
  CHECK(v.semi_global.bounds.c == Approx(full.semi_global.bounds.c - weights).epsilon(1e-12));
  CHECK(v.semi_global.bounds.c == Approx(0.5 * g.kappa_rho * g.rho_max * g.rho_max +
                                         3 * 0.2785 * g.rho_max * g.epsilon).epsilon(1e-12));
  // V_bar0 loses at least 1/2 W_M^2 / gamma_W against the same vehicle with its NN on (same V_e(0)).
  const test::MonitoredRun on = test::RunMonitored(test::SemiGlobalScenario(5.0), 5.0);
  const lyapunov::VehicleResult& v_on = on.result.vehicles[1];
  CHECK(v.semi_global.bounds.v_bar0 <= v_on.semi_global.bounds.v_bar0 - 0.5 * g.w_max * g.w_max / g.gamma_w);
  CHECK(v.semi_global.bounds.c == Approx(v_on.semi_global.bounds.c - weights).epsilon(1e-12));
  CHECK(v.semi_global.verdict == Verdict::kNotRefuted);
  CHECK(v.envelope.verdict != Verdict::kInconclusive);  // the envelope is checked on the run
  CHECK_FALSE(v.assumptions.nn_fitted);
  CHECK(v.dvdt_check.verdict == Verdict::kNotRefuted);
  const Json j = lyapunov::MonitorJson(run.result);
  CHECK(j["vehicles"][1]["assumptions"]["W"].is_null());
  CHECK(j["vehicles"][1]["assumptions"]["rho"]["needed"].get<double>() > 0.0);
}

TEST_CASE("a vehicle without the robust term: the theorem does not apply") {
  test::FormationScenario sc = test::SemiGlobalScenario(5.0);
  sc.formation.vehicles[1].robust_enabled = false;
  const test::MonitoredRun run = test::RunMonitored(sc, 5.0);
  const lyapunov::VehicleResult& v = run.result.vehicles[1];
  CHECK(v.semi_global.verdict == Verdict::kInconclusive);
  CHECK(v.semi_global.reason.find("needs the robust term") != std::string::npos);
  CHECK(v.envelope.verdict == Verdict::kInconclusive);
  CHECK(run.result.vehicles[0].semi_global.verdict == Verdict::kNotRefuted);
}

TEST_CASE("A0 maxima and saturation time agree with an independent pass over the run") {
  const test::FormationScenario sc = test::DefaultScenario(5.0);
  const IntegratorSettings st = test::ShortIntegrator(5.0);
  lyapunov::TrajectoryMonitor monitor(sc.fleet, sc.formation, st);
  const test::FormationSystem sys = test::MakeSystem(sc);
  std::vector<double> theta(4, 0.0), sat_time(4, 0.0);
  auto observe = [&](double t, const Eigen::VectorXd& y, const FleetProbe& probe, bool output) {
    monitor.Observe(t, y, probe, output);
    for (int i = 0; i < 4; ++i) {
      theta[i] = std::max(theta[i], std::fabs(y[sys.PlantOffset(i) + plant::kTheta]));
      const VehicleProbe& p = probe[static_cast<std::size_t>(i)];
      const Eigen::Vector3d lim = sc.fleet[i].limits.AsVector();
      for (int k = 0; k < 3; ++k) {
        if (t < 5.0 && std::fabs(p.tau_c[k]) > lim[k]) sat_time[i] += st.dt;
      }
    }
  };
  Eigen::VectorXd y = sys.InitialState();
  Simulate(sys, &y, st, observe);
  const lyapunov::MonitorResult r = monitor.Finish(true);
  for (int i = 0; i < 4; ++i) {
    CHECK(r.vehicles[i].a0.theta.value == theta[i]);
    CHECK(r.vehicles[i].a0.held);
    CHECK(r.vehicles[i].saturation.time.sum() == Approx(sat_time[i]).margin(1e-9));
  }
}

TEST_CASE("the weight-independent budget test refutes A_NN on a sample beyond W_M sqrt(N_h+1) + rho_M") {
  VehicleControlConfig cfg;
  cfg.nn_enabled = false;  // no fit: the cover is 0 and all of F_free is left to rho_M
  cfg.rho_max = 60.0;
  std::vector<lyapunov::FitSample> samples(3);
  samples[0].t = 0.0;
  samples[0].f_free = Eigen::Vector3d(30.0, 0.0, 40.0);  // 50 N
  samples[1].t = 0.5;
  samples[1].f_free = Eigen::Vector3d(0.0, 59.0, 0.0);
  samples[2].t = 1.0;
  samples[2].f_free = Eigen::Vector3d(36.0, 48.0, 0.0);  // 60 N: on the budget, not beyond
  const lyapunov::OmegaBox box{1.0, 1.0, "V_bar0"};
  lyapunov::AssumptionCheck a = lyapunov::CheckAssumptions(samples, cfg, Eigen::MatrixXd(), box, 0.5);
  CHECK_FALSE(a.budget.refutes);
  CHECK(a.budget.excess == Approx(0.0).margin(1e-12));
  samples[1].f_free = Eigen::Vector3d(0.0, 61.5, 0.0);
  a = lyapunov::CheckAssumptions(samples, cfg, Eigen::MatrixXd(), box, 0.5);
  CHECK(a.budget.refutes);
  CHECK(a.budget.t == 0.5);
  CHECK(a.budget.free_force_norm == Approx(61.5));
  CHECK(a.budget.excess == Approx(1.5));
  cfg.robust_enabled = false;  // nothing left: every nonzero F_free refutes
  a = lyapunov::CheckAssumptions(samples, cfg, Eigen::MatrixXd(), box, 0.5);
  CHECK(a.budget.rho_max == 0.0);
  CHECK(a.budget.excess == Approx(61.5));
}

}  // namespace monitor_test_file
}  // namespace auvform
