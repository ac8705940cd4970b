/// @file
/// The outer search of auvform tune (tuning/search.hpp): the objective's ordering, the
/// Pareto filter, A0 as a constraint on a short run of the default scenario (its
/// certified optimum leaves the attitude envelope before the run ends), the candidate's certified
/// e_inf against O4 on its tuned scenario, and the CLI's --objective tracking and --sweep
/// (its figure and table: tests/reports/tune_figure_test.cpp).

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <string>

#include "run/run_scenario.hpp"
#include "scenario/scenario.hpp"
#include "tests/common/cli_support.hpp"
#include "tuning/search.hpp"
#include "tuning/tune_report.hpp"

namespace auvform {
namespace tuning {
namespace search_test_file {

using test::ReplaceFirst;

/// scenarios/paper_default.yaml over 20 s (the adversary on [10, 20] s).
std::string ShortDefaultText();

/// The same with gains whose certified configuration keeps the envelope (the `keeps` point
/// of the A0 test as the scenario's own values), L frozen (no L scan: a quicker test).
std::string ShortKeepingText() {
  std::string t = ShortDefaultText();
  t = ReplaceFirst(t, "L: 1 ", "L: 0.7 ");
  t = ReplaceFirst(t, "kp: 40 ", "kp: 29.2 ");
  t = ReplaceFirst(t, "kd: 80 ", "kd: 27.4 ");
  t = ReplaceFirst(t, "lambda: 0.4 ", "lambda: 10 ");
  t = ReplaceFirst(t, "epsilon: 0.2 ", "epsilon: 0.144 ");
  return t + "\ntune:\n  freeze: [L]\n";
}

std::string ShortDefaultText() {
  std::string t = test::ReadText(std::string(AUVFORM_SOURCE_DIR) + "/scenarios/paper_default.yaml");
  t = ReplaceFirst(t, "t_final: 400 ", "t_final: 20 ");
  t = ReplaceFirst(t, "start: 40 ", "start: 10 ");
  t = ReplaceFirst(t, "horizon: 80 ", "horizon: 20 ");
  return t;
}

Candidate Counted(double e, double late) {
  Candidate c;
  c.certified = true;
  c.ran = true;
  c.certified_e_inf = e;
  c.late_error = late;
  return c;
}

}  // namespace search_test_file

using namespace search_test_file;  // NOLINT(build/namespaces)

TEST_CASE("the weighted objective ranks counted points below failed runs below uncertified ones", "[tuning]") {
  const Candidate good = Counted(0.5, 0.2), better_e = Counted(0.1, 0.4);
  Candidate early, late, none;
  early.certified = late.certified = true;
  early.ran = late.ran = true;
  early.run_failed = late.run_failed = true;
  early.fail_time = 2.0;
  late.fail_time = 15.0;
  none.violation = 0.3;
  CHECK(WeightedObjective(good, 1.0) == Approx(std::log(0.5)));
  CHECK(WeightedObjective(good, 0.0) == Approx(std::log(0.2)));
  CHECK(WeightedObjective(better_e, 1.0) < WeightedObjective(good, 1.0));
  CHECK(WeightedObjective(better_e, 0.0) > WeightedObjective(good, 0.0));
  CHECK(WeightedObjective(late, 0.5) < WeightedObjective(early, 0.5));  // a later failure is better
  CHECK(WeightedObjective(good, 0.5) < WeightedObjective(late, 0.5));
  CHECK(WeightedObjective(early, 0.5) < WeightedObjective(none, 0.5));
}

TEST_CASE("the Pareto front keeps the non-dominated points that count, sorted by e_inf", "[tuning]") {
  std::vector<Candidate> cs = {Counted(1.0, 0.1), Counted(0.5, 0.5), Counted(0.7, 0.6),  // [2] dominated by [1]
                               Counted(0.2, 0.9), Counted(0.5, 0.5),                      // [4] equal to [1]
                               Counted(0.05, 5.0)};
  Candidate failed = Counted(0.01, 0.01);
  failed.run_failed = true;  // would dominate all, but does not count
  cs.push_back(failed);
  const std::vector<int> front = ParetoFront(cs);
  CHECK(front == std::vector<int>{5, 3, 1, 0});
}

TEST_CASE("A0 is a constraint: a certified point whose run leaves the envelope loses to one that stays",
          "[tuning]") {
  // L frozen at 0.7 m: no L scan. One start (the scenario's values) per branch: the
  // certified optimum below is the scenario start's end, which wins the default three-start
  // solve too (the two spread starts cost two thirds of it and change no value the test
  // uses). The outer search's own solves have one start whatever the scenario says.
  const Scenario sc = LoadScenarioText(ReplaceFirst(ShortDefaultText(), "    L: 1 ", "    L: 0.7 ") +
                                           "\ntune:\n  freeze: [L]\n  starts: 1\n",
                                       "short_default.yaml");
  OuterSearch search(sc, 0.0);
  CHECK(search.names() == std::vector<std::string>{"kp", "kd", "lambda", "epsilon"});
  // The point of the certified solve (k_p ≈ 57, k_d ≈ 28, λ ≈ 8.7, ϵ = 0.05): its run
  // reaches the pitch guard before the run ends. And one that keeps the envelope (k_p = 29.2,
  // k_d = 27.4, λ = 10, ϵ = 0.144, from a tracking run on this scenario; the start-state
  // budget of O4.nn_budget is a constraint of the solve, which rules out k_d = 48 there).
  const TuneResult full = RunTune(sc, 0.0);
  REQUIRE((full.solved && full.feasible));
  const std::vector<double> leaves = search.PointOf(full), keeps = {0.73, 0.3425, 25.0, 0.72};
  const Candidate s = search.evaluated()[static_cast<std::size_t>(search.Evaluate(leaves))];
  REQUIRE(s.certified);
  REQUIRE(s.run_failed);  // the pitch guard stops the run
  CHECK_THAT(s.run_error, Catch::Matchers::Contains("theta_max"));
  // A budget of 2 new evaluations: `keeps`, then one Sbplx step from the best start (its
  // first call is the start itself, cached). With 4, the two further steps were points with
  // no feasible certified solve (Ipopt's slowest ends, most of the search's time), which
  // only the penalty ordering tested above ranks.
  const SearchOutcome o = search.Minimise(1.0, {leaves, keeps}, 0, 1, 2);
  REQUIRE(o.best >= 0);
  const Candidate& best = search.evaluated()[static_cast<std::size_t>(o.best)];
  for (const Candidate& c : search.evaluated()) {
    UNSCOPED_INFO("candidate: certified " << c.certified << ", nn_budget excess " << c.nn_budget_excess
                  << " N, violation " << c.violation << ", ran " << c.ran << ", run error " << c.run_error);
    for (const auto& sl : c.solve.slacks) {
      if (sl.slack < 0.0) UNSCOPED_INFO("  violated " << sl.name << " by " << sl.slack);
    }
  }
  REQUIRE(best.counts());
  // `leaves` was cached: `keeps` alone used one of the 2, so Sbplx ran and spent the other.
  CHECK(o.evaluations == 2);
  CHECK(o.status == "MAXEVAL_REACHED");
  // Re-run and re-certify the chosen gains from scratch: they stay in the envelope, and
  // O4 certifies the e_inf the candidate carries.
  const Scenario tuned = search.TunedScenario(best);
  const RunResult rr = RunScenario(tuned);
  CHECK_FALSE(rr.failed);
  CHECK(CertifiedEInf(tuned) == best.certified_e_inf);
  // Every constraint of the certified solve holds at the chosen point.
  for (const auto& slack : best.solve.slacks) {
    INFO(slack.name);
    CHECK(slack.slack >= -1e-7 * (1.0 + std::fabs(slack.slack)));
  }
  // Stated against the scenario: old values are the scenario's, L is listed.
  const TuneResult r = search.ResultOf(best);
  REQUIRE(r.parameters.front().name == "L");
  CHECK(r.parameters.front().frozen);
  CHECK(r.parameters.front().old_value == 0.7);
  CHECK(r.parameters.front().new_value == tuned.formation.vehicles[0].L);
  for (const auto& p : r.parameters) {
    if (p.name == "kp") CHECK(p.old_value == 40.0);
  }
  // The counted optimum is no worse than any counted point evaluated.
  for (const auto& c : search.evaluated()) {
    if (c.counts()) CHECK(best.certified_e_inf <= c.certified_e_inf);
  }
}

TEST_CASE("frozen outer parameters leave the outer search", "[tuning]") {
  const Scenario sc =
      LoadScenarioText(ShortDefaultText() + "\ntune:\n  freeze: [L, kd, epsilon]\n  ranges: {lambda: [0.1, 2]}\n",
                       "frozen.yaml");
  const OuterSearch search(sc, 0.0);
  CHECK(search.names() == std::vector<std::string>{"kp", "lambda"});
  // lambda = 0.4 on every axis: its scale may go from 0.1/0.4 to 2/0.4.
  CHECK(search.ranges()[1][0] == Approx(0.25));
  CHECK(search.ranges()[1][1] == Approx(5.0));
  CHECK(search.ScenarioPoint() == std::vector<double>{1.0, 1.0});
}

TEST_CASE("auvform tune --objective tracking --sweep writes the front, the figure and the goal", "[tuning][cli]") {
  const test::TempDir dir;
  test::WriteText(dir / "short.yaml", ShortKeepingText());
  const test::CommandResult r = test::RunAuvform(
      "tune '" + (dir / "short.yaml") + "' --objective tracking --sweep 3 --evaluations 6 --adversary-time-limit 1 "
      "--adversary-iterations 3 --budget 10 --mark '" + std::string(AUVFORM_SOURCE_DIR) + "/scenarios/o3_proved.yaml' --out '" + (dir / "t") + "'",
      dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(test::ReadText(dir / "t/tune.json"));
  // The file is the text of its typed form (tuning/tune_report.hpp).
  CHECK(TuneReport::FromJson(nlohmann::ordered_json::parse(test::ReadText(dir / "t/tune.json"))).ToJson().dump(2) +
            "\n" ==
        test::ReadText(dir / "t/tune.json"));
  CHECK(j.at("objective") == "tracking");
  CHECK(j.at("search").at("weight").get<double>() == 0.0);
  REQUIRE(j.at("sweep").at("optima").size() == 3);
  CHECK(j.at("sweep").at("optima")[0].at("weight").get<double>() == 1.0);
  CHECK(j.at("sweep").at("optima")[2].at("weight").get<double>() == 0.0);
  CHECK_FALSE(j.at("sweep").at("front").empty());
  // The marks: the o3_proved scenario and the tuned configuration.
  REQUIRE(j.at("sweep").at("marks").size() == 2);
  CHECK(j.at("sweep").at("marks")[0].at("label") == "o3_proved");
  // The tuned gains re-verified, simulated and attacked.
  // O4 is not PROVED (A_NN and A0 undecided): its e_inf is the conditional one.
  const std::string e_key = j.at("verify").at("certified_e_inf_m").is_number() ? "certified_e_inf_m" : "conditional_e_inf_m";
  CHECK(j.at("verify").at(e_key).is_number());
  CHECK(j.at("simulate").at("failed") == false);
  CHECK(j.at("adversary").at("run") == true);
  CHECK(j.at("adversary").at("J_star_m2").get<double>() >= 0.0);
  // Budgeted in iterations; the 1-s wall-time cap, if it came first, is said.
  const nlohmann::json& adv = j.at("adversary");
  CHECK(adv.at("max_iter") == 3);
  CHECK(adv.at("iterations").get<int>() <= 3);
  CHECK(adv.at("stopped_by_wall_time_cap").get<bool>() == (adv.at("ipopt_status") == "Wall_Time_Exceeded"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("Ipopt " + adv.at("ipopt_status").get<std::string>() + " after " +
                                              std::to_string(adv.at("iterations").get<int>()) + " of 3 iterations"));
  CHECK(j.at("goal").contains("met"));
  // tuned.yaml re-verifies as tune.json claims: `verify` on it, from scratch, certifies the
  // same e_inf and the same verdicts.
  const test::CommandResult v =
      test::RunAuvform("verify '" + (dir / "t/tuned.yaml") + "' --budget 10 --out '" + (dir / "v") + "'", dir);
  INFO(v.out << v.err);
  REQUIRE(v.exit_code == 0);
  const nlohmann::json cert = nlohmann::json::parse(test::ReadText(dir / "v/certificate.json"));
  double e_inf = 0.0;
  std::map<std::string, std::string> verdicts;
  for (const auto& o : cert.at("obligations")) {
    verdicts[o.at("id").get<std::string>()] = o.at("verdict").get<std::string>();
    if (o.at("id").get<std::string>().rfind("O4.ultimate_bound", 0) != 0) continue;
    for (const auto& e : o.at("claims").at("e_inf")) e_inf = std::max(e_inf, e.at(1).get<double>());  // [lo, hi]
  }
  CHECK(e_inf == j.at("verify").at(e_key).get<double>());
  for (const auto& o : j.at("verify").at("obligations")) {
    INFO(o.at("id"));
    CHECK(verdicts.at(o.at("id").get<std::string>()) == o.at("verdict").get<std::string>());
  }
  const std::string svg = test::ReadText(dir / "t/pareto.svg");
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("o3_proved") != std::string::npos);
}

}  // namespace tuning
}  // namespace auvform
