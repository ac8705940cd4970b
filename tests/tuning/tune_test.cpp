/// @file
/// auvform tune (tuning/tune.hpp). A case whose optimum is known in closed form: only k_p
/// free, the pitch-torque bound binding. Frozen parameters stay as they were, and the tuned
/// scenario re-verifies as the solve claims (one test: one solve). Impossible limits give
/// the hand-checkable infeasibility argument. Bad `tune:` sections are rejected with
/// file:line:col. The CLI writes tune.json, and tuned.yaml only when a configuration exists.

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "run/budgeted_adversary.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_error.hpp"
#include "tests/common/cli_support.hpp"
#include "tuning/tune.hpp"
#include "tuning/tune_report.hpp"
#include "verification/inputs.hpp"
#include "verification/results.hpp"
#include "verification/run.hpp"

namespace auvform {
namespace tuning {
namespace tune_test_file {

using test::ReadText;

using test::ReplaceFirst;

/// tune.json as `tune` wrote it is the text of its typed form: FromJson then ToJson gives it back.
void CheckTypedRoundTrip(const std::string& text) {
  const TuneReport r = TuneReport::FromJson(nlohmann::ordered_json::parse(text));
  CHECK(r.ToJson().dump(2) + "\n" == text);
}

/// scenarios/semi_global.yaml with ρ_M = 40 N (above d_F), torque limits 3000/1500/1500 and
/// every design parameter frozen except k_p (range [1, 1000]).
std::string KpOnlyText() {
  std::string t = ReadText(std::string(AUVFORM_SOURCE_DIR) + "/scenarios/semi_global.yaml");
  t = ReplaceFirst(t, "rho_max: 10 ", "rho_max: 40 ");
  t = ReplaceFirst(t, "limits: {tau_u: 300, tau_q: 150, tau_r: 150}", "limits: {tau_u: 3000, tau_q: 1500, tau_r: 1500}");
  t += "\ntune:\n  freeze: [L, kd, lambda, gamma_w, kappa_w, w_max, gamma_v, kappa_v, v_max, gamma_rho,\n"
       "           kappa_rho, rho_max, epsilon]\n  ranges: {kp: [1, 1000]}\n";
  return t;
}

const TunedParameter& Param(const TuneResult& r, const std::string& name, int axis) {
  for (const auto& p : r.parameters) {
    if (p.name == name && p.axis == axis) return p;
  }
  FAIL("no parameter " << name);
  return r.parameters.front();
}

}  // namespace tune_test_file

using namespace tune_test_file;  // NOLINT(build/namespaces)

TEST_CASE("tune reaches a closed-form optimum, keeps frozen parameters and its tuned scenario re-verifies",
          "[tuning]") {
  // One solve (three starts per branch, the slow part) for both halves: the optimum, then its
  // re-verification from the tuned scenario text.
  const Scenario sc = LoadScenarioText(KpOnlyText(), "kp_only.yaml");
  const TuneResult r = RunTune(sc, 0.0);
  INFO(r.ipopt_status << " " << r.infeasibility);
  REQUIRE(r.solved);
  REQUIRE(r.feasible);
  // e_inf falls as k_p grows, so the optimum sits on the binding torque bound. With L = 1 and
  // theta_max = 1.4 > atan(sqrt 2): sup|tau_q| = sqrt(3) (k_p + k_d + rho_M) + W_M sqrt(N_h + 1)
  // = (1 - 0.02) tau_bar_q, the three axes alike.
  const double n = 30.0 * std::sqrt(11.0);
  const double kp_star = ((1.0 - 0.02) * 1500.0 - n) / std::sqrt(3.0) - 40.0 - 40.0;
  for (int axis = 0; axis < 3; ++axis) {
    CHECK(Param(r, "kp", axis).new_value == Approx(kp_star).epsilon(1e-6));
  }
  for (const auto& p : r.parameters) {
    if (p.name == "kp") continue;
    INFO(p.name);
    CHECK(p.frozen);
    CHECK(p.new_value == p.old_value);
  }
  // Every constraint holds, and the binding one is the pitch-torque bound.
  for (const auto& s : r.slacks) {
    INFO(s.name);
    CHECK(s.slack >= -1e-7);
    if (s.name == "sat_q") CHECK(std::fabs(s.slack) < 1e-7);
  }
  // The tuned scenario re-verifies as the solve claims: verify, from scratch on tuned.yaml's
  // text, proves O3.joint and certifies an e_inf no larger than the solve's.
  const std::string text = TunedScenarioText(sc, r);
  CHECK(text.find("# tuned by auvform tune, was [30, 30, 30]") != std::string::npos);
  const Scenario tuned = LoadScenarioText(text, "tuned.yaml");
  CHECK(tuned.formation.vehicles[0].kp[0] == Param(r, "kp", 0).new_value);
  CHECK(tuned.formation.vehicles[0].kd[0] == 40.0);
  const auto in = verification::MakeVerificationInputs(tuned.fleet, tuned.formation, tuned.integrator.theta_max);
  const verification::VerifyResult v = verification::RunAllObligations(in, verification::VerifyOptions{});
  bool saw_o4 = false;
  for (const auto& o : v.obligations) {
    INFO(o.id);
    if (o.id.rfind("O3.joint", 0) == 0) CHECK(o.verdict == Verdict::kProved);  // the variant tune uses
    if (o.recipe == verification::recipe::kO4UltimateBound) {
      saw_o4 = true;
      const verification::O4Claims c = verification::O4Claims::FromJson(o.claims);
      REQUIRE(c.e_inf.has_value());
      for (const auto& e : *c.e_inf) CHECK(e.hi <= r.design_e_inf * (1.0 + 1e-6));
      CHECK(c.criterion == Tribool::kTrue);
    }
  }
  CHECK(saw_o4);
}

TEST_CASE("tune's budgeted worst-case search starts from the scenario's own disturbance", "[tuning]") {
  Scenario sc = LoadScenarioFile(test::SourcePath("scenarios/paper_default.yaml"));
  sc.adversary.start = 2.0;  // a short search: surge of every vehicle on [2, 3] s
  sc.adversary.horizon = 3.0;
  sc.adversary.knot_dt = 0.5;
  sc.adversary.window = 0.5;
  sc.adversary.channels = {0};
  for (const int max_iter : {1, 3}) {
    INFO("max_iter " << max_iter);
    const BudgetedAdversary a = RunBudgetedAdversary(sc, 30.0, max_iter);
    REQUIRE(a.ran);
    CHECK(a.nominal_j > 0.0);
    CHECK(a.j_star >= a.nominal_j);  // a worst case never below the scenario's own
    CHECK(a.max_iter == max_iter);
  }
}

TEST_CASE("impossible torque limits give the infeasibility argument and no tuned scenario", "[tuning]") {
  // One start per branch: the saturation argument rules out every point of the ranges, so
  // no start ends feasible, and the argument is read from the ranges and limits, not from
  // where Ipopt ended.
  std::string t = KpOnlyText() + "  starts: 1\n";
  t = ReplaceFirst(t, "limits: {tau_u: 3000, tau_q: 1500, tau_r: 1500}", "limits: {tau_u: 3000, tau_q: 20, tau_r: 1500}");
  const Scenario sc = LoadScenarioText(t, "tiny_q.yaml");
  const TuneResult r = RunTune(sc, 0.0);
  CHECK_FALSE((r.solved && r.feasible));
  // The least sup|tau_q| is at k_p = 1: L (sqrt(3) (1 + 40 + 40) + 30 sqrt 11) = 239.795 N m.
  CHECK_THAT(r.infeasibility, Catch::Matchers::Contains("least achievable sup|tau_c,q|") &&
                                  Catch::Matchers::Contains("239.795"));
}

TEST_CASE("a bad tune section is rejected with its place and what was expected", "[tuning][scenario]") {
  const std::string base = ReadText(std::string(AUVFORM_SOURCE_DIR) + "/scenarios/semi_global.yaml");
  auto error_of = [&](const std::string& section) {
    try {
      LoadScenarioText(base + section, "bad.yaml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(error_of("\ntune:\n  ranges: {kp: [10, 5]}\n"),
             Catch::Matchers::Contains("bad.yaml:") && Catch::Matchers::Contains("tune.ranges.kp") &&
                 Catch::Matchers::Contains("lo < hi"));
  CHECK_THAT(error_of("\ntune:\n  freeze: [kq]\n"), Catch::Matchers::Contains("tune.freeze"));
  CHECK_THAT(error_of("\ntune:\n  ranges: {hidden: [1, 5]}\n"), Catch::Matchers::Contains("hidden"));
  CHECK_THAT(error_of("\ntune:\n  saturation_margin: 0.9\n"), Catch::Matchers::Contains("saturation_margin"));
  CHECK_THAT(error_of("\ntune:\n  starts: 0\n"),
             Catch::Matchers::Contains("tune.starts") && Catch::Matchers::Contains("1..64"));
  CHECK(LoadScenarioText(base + "\ntune:\n  starts: 5\n", "five.yaml").tune.starts == 5);
}

TEST_CASE("auvform tune writes tune.json, and tuned.yaml only when a configuration exists", "[tuning][cli]") {
  const test::TempDir dir;
  test::WriteText(dir / "kp_only.yaml", KpOnlyText());
  const test::CommandResult ok =
      test::RunAuvform("tune '" + (dir / "kp_only.yaml") + "' --out '" + (dir / "ok") + "' --budget 20 --adversary-time-limit 1 --evaluations 8", dir);
  INFO(ok.out << ok.err);
  REQUIRE(ok.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(test::ReadText(dir / "ok/tune.json"));
  CheckTypedRoundTrip(test::ReadText(dir / "ok/tune.json"));
  CHECK(j.at("solve").at("feasible").get<bool>());
  // O4's derivation holds, but A_NN and A0 are undecided there: its e_inf is conditional,
  // never reported as certified.
  CHECK(j.at("verify").at("conditional_e_inf_m").is_number());
  CHECK(j.at("verify").at("certified_e_inf_m").is_null());
  CHECK_THAT(ok.out, Catch::Matchers::Contains("certified e_inf none (O4 is INCONCLUSIVE: its derivation gives e_inf"));
  // Every INCONCLUSIVE obligation is named on the verify line and says why on a line of its
  // own, in the words tune.json keeps (verify's reason).
  int inconclusive = 0;
  for (const auto& o : j.at("verify").at("obligations")) {
    if (o.at("verdict") != "INCONCLUSIVE") continue;
    const std::string id = o.at("id"), reason = o.at("reason");
    INFO(id);
    ++inconclusive;
    CHECK(reason.size() > 10);
    CHECK_THAT(ok.out, Catch::Matchers::Contains(id + " INCONCLUSIVE") &&
                           Catch::Matchers::Contains("\n  " + id + " INCONCLUSIVE: " + reason + "\n"));
  }
  CHECK(inconclusive >= 1);  // O4.ultimate_bound at least
  CHECK(std::ifstream(dir / "ok/tuned.yaml").good());
  CHECK(std::ifstream(dir / "ok/certificate.json").good());
  test::WriteText(dir / "tiny.yaml", ReplaceFirst(KpOnlyText(), "tau_q: 1500", "tau_q: 20"));
  const test::CommandResult no =
      test::RunAuvform("tune '" + (dir / "tiny.yaml") + "' --out '" + (dir / "no") + "'", dir);
  INFO(no.out << no.err);
  CHECK(no.exit_code == 0);
  CHECK(no.out.find("no configuration found") != std::string::npos);
  CHECK_FALSE(std::ifstream(dir / "no/tuned.yaml").good());
  CHECK(nlohmann::json::parse(test::ReadText(dir / "no/tune.json")).at("tuned_yaml").is_null());
  CheckTypedRoundTrip(test::ReadText(dir / "no/tune.json"));
  // The fitted ||W*||_F as a floor of W_M (--w-star-floor): no configuration under the
  // limits, and the argument names the W_M it needs.
  const test::CommandResult floor =
      test::RunAuvform("tune '" + (dir / "kp_only.yaml") + "' --w-star-floor --out '" + (dir / "floor") + "'", dir);
  INFO(floor.out << floor.err);
  CHECK(floor.exit_code == 0);
  CHECK(floor.out.find("no configuration found") != std::string::npos);
  const nlohmann::json f = nlohmann::json::parse(test::ReadText(dir / "floor/tune.json"));
  CheckTypedRoundTrip(test::ReadText(dir / "floor/tune.json"));
  const double w_star = f.at("w_star_fitted_before").get<double>();
  CHECK(f.at("w_star_floor_in_solve").get<double>() == w_star);
  CHECK(w_star > 30.0);  // above the scenario's W_M: the floor binds
  CHECK(f.at("solve").at("constraint_slacks").at("w_star").get<double>() < 0.0);
  CHECK_FALSE(std::ifstream(dir / "floor/tuned.yaml").good());
}

}  // namespace tuning
}  // namespace auvform
