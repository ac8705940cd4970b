/// @file
/// The typed tune.json (tuning/tune_report.hpp): FromJson inverts ToJson in each of the file's
/// three shapes, the goal is judged on the re-verification and the run, and a file with a
/// key missing or of the wrong type is rejected with a message naming that key.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "tests/tuning/tune_report_sample.hpp"
#include "tuning/tune_report.hpp"

namespace auvform {
namespace tuning {
namespace tune_report_test_file {

using nlohmann::ordered_json;

/// FromJson of the text of ToJson, as a reader of tune.json gets it.
TuneReport ThroughText(const TuneReport& r) { return TuneReport::FromJson(ordered_json::parse(r.ToJson().dump(2))); }

std::string ErrorOf(const ordered_json& j) {
  try {
    TuneReport::FromJson(j);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace tune_report_test_file

using namespace tune_report_test_file;  // NOLINT(build/namespaces)

TEST_CASE("tune.json: FromJson(ToJson(x)) is x, for a tuned configuration with a sweep", "[tuning]") {
  const TuneReport r = test::SampleTuneReport();
  const TuneReport back = ThroughText(r);
  CHECK(back.ToJson().dump(2) == r.ToJson().dump(2));
  // Field by field where the file has nulls, optionals and the shapes.
  CHECK(back.scenario == "demo");
  CHECK(back.seed == 7u);
  CHECK(back.w_star_floor_argument == r.w_star_floor_argument);
  CHECK(back.solve.parameters.size() == 2);
  CHECK(back.solve.parameters[0].axis == -1);
  CHECK(back.solve.parameters[1].axis == 1);
  CHECK(back.solve.parameters[1].new_value == 36.5);
  CHECK(back.solve.constraint_slacks[1].name == "rho");
  CHECK(back.solve.constants.d_f == 35.87);
  CHECK_FALSE(back.solve.rho_margin_left_for_eps_N_N.has_value());
  REQUIRE(back.searched.has_value());
  CHECK(std::isnan(back.searched->solve_point.fail_time_s));
  CHECK_FALSE(back.searched->solve_point.run_error.has_value());
  CHECK(back.searched->solve_point.z[1].first == "lambda_scale");
  CHECK_FALSE(back.searched->search.seconds.has_value());
  CHECK(back.searched->search.chosen_over == r.searched->search.chosen_over);
  REQUIRE(back.searched->sweep.has_value());
  const SweepReport& s = *back.searched->sweep;
  CHECK(s.optima.size() == 3);
  CHECK(s.optima[2].weight == 0.0);
  CHECK(std::isnan(s.marks[0].e_inf_m));
  REQUIRE(s.figure.has_value());
  CHECK_FALSE(s.figure->path.has_value());
  CHECK(s.figure->error == "gnuplot not found");
  REQUIRE(back.tuned.has_value());
  CHECK(back.tuned->chosen_solve.rho_margin_left_for_eps_N_N == 0.75);
  CHECK(back.tuned->verify.obligations[1].hypotheses[1].first == "A0");
  CHECK(back.tuned->simulate.bound->bound_contradicted_by_run);
  CHECK(back.tuned->adversary.J_star_m2 == 2.5);
  CHECK(back.tuned->goal.statement == r.tuned->goal.statement);
  CHECK(back.tuned->wall_seconds == 12.5);
}

TEST_CASE("tune.json: the shapes without a configuration round-trip and put tuned_yaml where they did", "[tuning]") {
  TuneReport none = test::SampleTuneReport();
  none.searched.reset();
  none.tuned.reset();
  none.solve.feasible = false;
  none.solve.infeasibility = "the least achievable sup|tau_c,q| is 239.795";
  const ordered_json j = none.ToJson();
  CHECK(j.back().is_null());
  CHECK((--j.end()).key() == "tuned_yaml");
  CHECK_FALSE(j.contains("solve_point"));
  const TuneReport none_back = ThroughText(none);
  CHECK_FALSE(none_back.searched.has_value());
  CHECK(none_back.solve.infeasibility == none.solve.infeasibility);
  CHECK(none_back.ToJson().dump(2) == j.dump(2));

  TuneReport searched = test::SampleTuneReport();
  searched.tuned.reset();
  searched.searched->infeasibility = "every configuration ... leaves the attitude envelope on the run (A0)";
  const ordered_json k = searched.ToJson();
  CHECK((--k.end()).key() == "infeasibility");
  CHECK(k.at("tuned_yaml").is_null());
  const TuneReport searched_back = ThroughText(searched);
  CHECK_FALSE(searched_back.tuned.has_value());
  CHECK(searched_back.searched->infeasibility == searched.searched->infeasibility);
  CHECK(searched_back.ToJson().dump(2) == k.dump(2));
}

TEST_CASE("the tune goal is judged on the re-verification and the tuned run", "[tuning]") {
  VerifyReport verify;
  verify.certified_e_inf_m = kTuneGoal.e_inf_max_m;
  SimulateReport run;
  run.late_error_max_m = kTuneGoal.late_error_max_m;
  GoalReport g = GoalReport::Of(kTuneGoal, verify, run);
  CHECK(g.met);
  CHECK(g.statement.find("certified e_inf <= 1 m, late error <= 0.3 m") != std::string::npos);
  run.late_error_max_m = std::nan("");  // no late window
  g = GoalReport::Of(kTuneGoal, verify, run);
  CHECK_FALSE(g.late_error_le_0_3m);
  CHECK_FALSE(g.met);
  run.late_error_max_m = 0.1;
  verify.certified_e_inf_m = 1.01;
  g = GoalReport::Of(kTuneGoal, verify, run);
  CHECK_FALSE(g.certified_e_inf_le_1m);
  CHECK(g.late_error_le_0_3m);
  verify.certified_e_inf_m = 0.5;
  run.w_star_within_W_M = false;
  g = GoalReport::Of(kTuneGoal, verify, run);
  CHECK_FALSE(g.sampled_assumptions_hold);
  CHECK_FALSE(g.met);
}

TEST_CASE("a tune.json with a key missing or of the wrong type is rejected, naming the key", "[tuning]") {
  const ordered_json good = test::SampleTuneReport().ToJson();
  CHECK(ErrorOf(good) == "(accepted)");
  auto without = [&](const std::string& pointer) {
    ordered_json j = good;
    const ordered_json::json_pointer p(pointer);
    j.at(p.parent_pointer()).erase(p.back());
    return ErrorOf(j);
  };
  auto with = [&](const std::string& pointer, const ordered_json& value) {
    ordered_json j = good;
    j.at(ordered_json::json_pointer(pointer)) = value;
    return ErrorOf(j);
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(without("/objective"), Contains("missing key \"objective\""));
  CHECK_THAT(without("/solve/constants/margins/rho"), Contains("missing key \"solve.constants.margins.rho\""));
  CHECK_THAT(without("/sweep/optima/1/weight"), Contains("missing key \"sweep.optima[1].weight\""));
  CHECK_THAT(without("/verify/certified_e_inf_m"), Contains("missing key \"verify.certified_e_inf_m\""));
  CHECK_THAT(without("/goal/met"), Contains("missing key \"goal.met\""));
  CHECK_THAT(without("/wall_seconds"), Contains("missing key \"wall_seconds\""));
  CHECK_THAT(with("/solve/iterations", "31"), Contains("\"solve.iterations\" must be an integer"));
  CHECK_THAT(with("/seed", -1), Contains("\"seed\" must be an integer >= 0"));
  CHECK_THAT(with("/verify/all_proved", 1), Contains("\"verify.all_proved\" must be true or false"));
  CHECK_THAT(with("/sweep/marks/0/late_error_m", "0.2"), Contains("\"sweep.marks[0].late_error_m\" must be a number"));
  CHECK_THAT(with("/solve/parameters/1/axis", "w"), Contains("\"solve.parameters[1].axis\""));
  CHECK_THAT(with("/adversary/O6", nullptr), Contains("\"adversary.O6\" must be a string"));
  CHECK_THAT(with("/chosen", ordered_json::array()), Contains("\"chosen\" must be an object"));
  // A null number is a NaN (as nlohmann-json writes one), not an error.
  CHECK(std::isnan(TuneReport::FromJson(
                       [&] { ordered_json j = good; j["verify"]["certified_e_inf_m"] = nullptr; return j; }())
                       .tuned->verify.certified_e_inf_m));
}

}  // namespace tuning
}  // namespace auvform
