// `auvform adversary` and `auvform replay` end to end: outputs, the replayed J,
// rejected witnesses (exit 2, one line naming file, line and column), and the checked
// `adversary:` section of a scenario.
#include <catch2/catch.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include "tests/common/cli_support.hpp"

namespace auvform {
namespace cli_test_file {

using Catch::Contains;
using test::RunAuvform;
using test::TempDir;

/// A 3 s version of scenarios/paper_default.yaml with a small search.
std::string Scenario(const std::string& adversary) {
  return R"(name: adversary_small
seed: 1
controller: formation
integrator: {method: rk4, dt: 0.01, t_final: 3}
reference: {type: helix, center: [0, 0, 10], radius: 20, angular_rate: 0.05, climb_rate: 0.05}
defaults:
  disturbance:
    bound: [15, 5, 5, 2, 2]
    u: {type: sinusoids, offset: 10, terms: [{amplitude: 5, frequency: 0.2, phase: 0}]}
vehicles:
  - name: leader
    control: {leader: reference, offset: [0, 0, 0]}
    initial: {slot_offset: [3, -3, 2]}
  - name: follower1
    control: {leader: 0, offset: [-6, 6, 0]}
    initial: {slot_offset: [-4, 2, -1], psi: 0.8}
)" + adversary;
}

const std::string kSearch = R"(adversary:
  start: 2
  horizon: 3
  knot_dt: 0.5
  window: 0.5
  vehicles: [leader, 1]
  channels: [u, r]
  starts: 1
  budget: 2
  max_iter: 6
)";

TEST_CASE("adversary writes its outputs and replay reproduces the witness") {
  TempDir dir;
  const std::string scenario = dir / "small.yaml";
  test::WriteText(scenario, Scenario(kSearch));
  const auto run = RunAuvform("adversary '" + scenario + "' --out '" + dir.path() + "/out'", dir);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("ipopt") && Contains("neldermead") && Contains("crs2") &&
                          Contains("nominal") && Contains("O6 INCONCLUSIVE"));
  CHECK_THAT(run.err, Contains("adversary: ipopt start 1/1"));
  const auto j = nlohmann::json::parse(test::ReadText(dir / "out/adversary.json"));
  for (const char* key : {"ipopt_best_J", "random_best_J", "neldermead_best_J", "crs2_best_J",
                          "nominal_J", "budget_simulations", "gradient_check_max_rel_error",
                          "gradient_cost_in_simulations", "wall_time", "iterations",
                          "simulations"}) {
    INFO(key);
    CHECK(j.contains(key));
    CHECK(j[key].is_number());
  }
  CHECK(j["O6"]["verdict"] == "INCONCLUSIVE");
  // The window bound: the paper's gains derive no level (c >= min lambda min k_p), so there is
  // no bound, but the witness's largest |e_i| over [2.5, 3] s is there, consistent with its J
  // (the mean over the window of the sum over 2 vehicles of |e_i|^2).
  const auto& wb = j["window_bound"];
  CHECK(wb["window"] == nlohmann::json::array({2.5, 3.0}));
  CHECK(wb["bound"].is_null());
  CHECK_THAT(wb["reason"].get<std::string>(), Contains("no certified level"));
  const double found = wb["found_max_error"].get<double>();
  CHECK(found > 0.0);
  CHECK(j["witness"]["J"].get<double>() <= 2.0 * found * found * (1.0 + 1e-12));
  CHECK(j["witness"]["window_max_error"].get<double>() == found);
  CHECK_THAT(run.out, Contains("window bound: max_i |e_i| over [2.5, 3] s: found") &&
                          Contains("no O4 window bound"));
  CHECK(j["gradient_check_max_rel_error"].get<double>() < 1e-6);
  CHECK(j["config"]["decision_variables"] == 2 * 2 * 3);
  const std::string csv = dir / "out/worst_disturbance.csv";
  const auto replay = RunAuvform("replay '" + scenario + "' '" + csv + "'", dir);
  INFO(replay.err);
  CHECK(replay.exit_code == 0);
  CHECK_THAT(replay.out, Contains("reproduced") && Contains("relative difference 0 "));

  SECTION("a value over d_bar is rejected with file, line and column") {
    auto lines = test::Lines(test::ReadText(csv));
    lines[1] = "2,15.5" + lines[1].substr(lines[1].find(',', 2));
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    test::WriteText(csv, text);
    const auto bad = RunAuvform("replay '" + scenario + "' '" + csv + "'", dir);
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.err, Contains("worst_disturbance.csv:2:3: leader.u[N] = 15.5 exceeds its bound"));
  }
  SECTION("a witness of another scenario is rejected") {
    test::WriteText(scenario, Scenario(kSearch) + "# edited\n");
    const auto bad = RunAuvform("replay '" + scenario + "' '" + csv + "'", dir);
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.err, Contains("worst_disturbance.json:1:1: scenario_hash") &&
                            Contains("another scenario file"));
  }
  SECTION("a missing sidecar is named") {
    std::filesystem::remove(dir / "out/worst_disturbance.json");
    const auto bad = RunAuvform("replay '" + scenario + "' '" + csv + "'", dir);
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.err, Contains("worst_disturbance.json:1:1: cannot open the witness sidecar"));
  }
}

TEST_CASE("with a certified level the adversary compares its worst case with O4's e_bound_window") {
  // One vehicle on a slow line with gains whose §5 criterion holds (NN off): O4 derives a level
  // and the window bound; the worst case of a short search stays below it.
  TempDir dir;
  const std::string scenario = dir / "level.yaml";
  test::WriteText(scenario, R"(name: adversary_level
seed: 1
controller: formation
integrator: {method: rk4, dt: 0.01, t_final: 3}
reference: {type: line, start: [0, 0, 10], velocity: [0.15, 0, 0]}
defaults:
  disturbance:
    bound: [15, 5, 5, 2, 2]
    u: {type: sinusoids, offset: 10, terms: [{amplitude: 5, frequency: 0.2, phase: 0}]}
  control: {kp: 20, kd: 45, lambda: 0.3, hidden: 0, nn: false, rho_max: 21, epsilon: 0.0005,
            kappa_rho: 0.00001, gamma_rho: 100000}
vehicles:
  - name: leader
    control: {leader: reference, offset: [0, 0, 0]}
    initial: {slot_offset: [-0.99, 0.005, 0.002], velocity: [0.15, 0, 0, 0, 0]}
adversary:
  start: 2
  horizon: 3
  knot_dt: 0.5
  window: 0.5
  channels: [u]
  starts: 1
  budget: 2
  max_iter: 4
)");
  const auto run = RunAuvform("adversary '" + scenario + "' --out '" + dir.path() + "/out'", dir);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto j = nlohmann::json::parse(test::ReadText(dir / "out/adversary.json"));
  const auto& wb = j["window_bound"];
  INFO(wb.dump());
  REQUIRE(wb["bound"].is_number());
  const double bound = wb["bound"].get<double>(), found = wb["found_max_error"].get<double>();
  CHECK(found > 0.0);
  CHECK(wb["bound_over_found"].get<double>() == Approx(bound / found));
  CHECK(wb["beyond"] == (found > bound));
  CHECK(wb["beyond"] == false);
  CHECK(wb["derivation"] == "PROVED");
  CHECK_THAT(wb["hypotheses"].get<std::string>(), Contains("auvform verify"));
  CHECK_THAT(run.out, Contains("O4's e_bound_window") && Contains("O4's derivation PROVED"));
}

TEST_CASE("the --optimizer option runs one method at the wall-time budget") {
  TempDir dir;
  const std::string scenario = dir / "small.yaml";
  test::WriteText(scenario, Scenario(kSearch));
  const auto run = RunAuvform("adversary '" + scenario + "' --optimizer random --time-limit 0.5 "
                              "--objective peak --no-gradient-check --out '" + dir.path() + "/o'", dir);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto j = nlohmann::json::parse(test::ReadText(dir / "o/adversary.json"));
  CHECK(j["ipopt_best_J"].is_null());
  CHECK(j["random_best_J"].is_number());
  CHECK(j["config"]["objective"] == "peak");
  const auto replay = RunAuvform("replay '" + scenario + "' '" + dir.path() + "/o/worst_disturbance.csv'", dir);
  CHECK(replay.exit_code == 0);
  CHECK_THAT(replay.out, Contains("(peak)"));
  // A list of methods, the late-error objective; an unknown name is a usage error.
  const auto listed = RunAuvform("adversary '" + scenario + "' --optimizer random,esch --time-limit 0.3 "
                                 "--objective late --no-gradient-check --out '" + dir.path() + "/l'", dir);
  INFO(listed.err);
  REQUIRE(listed.exit_code == 0);
  const auto l = nlohmann::json::parse(test::ReadText(dir / "l/adversary.json"));
  CHECK(l["esch_best_J"].is_number());
  CHECK(l["isres_best_J"].is_null());
  CHECK(l["config"]["objective"] == "late");
  CHECK(RunAuvform("replay '" + scenario + "' '" + dir.path() + "/l/worst_disturbance.csv'", dir).exit_code == 0);
  const auto bad = RunAuvform("adversary '" + scenario + "' --optimizer random,simplex --out '" + dir.path() + "/b'", dir);
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("'simplex'"));
}

TEST_CASE("a scenario without an adversary section is told which defaults the search uses") {
  TempDir dir;
  std::string text = Scenario("");
  const std::string short_run = "t_final: 3}";
  text.replace(text.find(short_run), short_run.size(), "t_final: 80}");  // the defaults end at 80 s
  test::WriteText(dir / "none.yaml", text);
  const auto run = RunAuvform("adversary '" + (dir / "none.yaml") + "' --optimizer random --time-limit 0.2 "
                              "--no-gradient-check --out '" + dir.path() + "/o'", dir);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.err, Contains("none.yaml has no 'adversary:' section: the search uses the defaults (channels u "
                               "of every vehicle on [68, 80] s, knots every 4 s, J = mean over the last 6 s, seed 1;"));
  test::WriteText(dir / "with.yaml", Scenario(kSearch));
  const auto with = RunAuvform("adversary '" + (dir / "with.yaml") + "' --optimizer random --time-limit 0.1 "
                               "--no-gradient-check --out '" + dir.path() + "/w'", dir);
  REQUIRE(with.exit_code == 0);
  CHECK(with.err.find("has no 'adversary:' section") == std::string::npos);
}

TEST_CASE("with adversary.rate_limit the witness respects it, and one that does not is rejected") {
  TempDir dir;
  const std::string scenario = dir / "rate.yaml";
  test::WriteText(scenario, Scenario(kSearch + "  rate_limit: [4, 5, 5, 2, 0.5]\n"));
  const auto run = RunAuvform("adversary '" + scenario + "' --optimizer ipopt,random --time-limit 0.5 --no-gradient-check "
                              "--out '" + dir.path() + "/o'", dir);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const auto j = nlohmann::json::parse(test::ReadText(dir / "o/adversary.json"));
  CHECK(j["config"]["rate_limit"][0] == 4.0);
  const std::string csv = dir / "o/worst_disturbance.csv";
  auto lines = test::Lines(test::ReadText(csv));
  REQUIRE(lines.size() >= 3);
  // Knot to knot (0.5 s) the surge may change by 2 N at most.
  for (std::size_t i = 2; i < lines.size(); ++i) {
    const double now = std::stod(lines[i].substr(lines[i].find(',') + 1));
    const double before = std::stod(lines[i - 1].substr(lines[i - 1].find(',') + 1));
    CHECK(std::fabs(now - before) <= 2.0 * (1.0 + 1e-12));
  }
  CHECK(RunAuvform("replay '" + scenario + "' '" + csv + "'", dir).exit_code == 0);
  const double first = std::stod(lines[1].substr(lines[1].find(',') + 1));
  lines[2] = "2.5," + std::to_string(first > 0 ? first - 3.0 : first + 3.0) + lines[2].substr(lines[2].find(',', 4));
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  test::WriteText(csv, text);
  const auto bad = RunAuvform("replay '" + scenario + "' '" + csv + "'", dir);
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("worst_disturbance.csv:3:") && Contains("more than the rate limit allows"));
}

TEST_CASE("the adversary section is checked key by key") {
  TempDir dir;
  const std::string scenario = dir / "bad.yaml";
  test::WriteText(scenario, Scenario("adversary:\n  start: 2\n  horizon: 5\n"));
  auto run = RunAuvform("validate '" + scenario + "'", dir);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("bad.yaml:") && Contains("key 'adversary.horizon'") &&
                          Contains("integrator.t_final = 3 s"));
  test::WriteText(scenario, Scenario("adversary:\n  channels: [u, x]\n"));
  run = RunAuvform("validate '" + scenario + "'", dir);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("adversary.channels[1]"));
  test::WriteText(scenario, Scenario("adversary:\n  budgte: 3\n"));
  run = RunAuvform("validate '" + scenario + "'", dir);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("budgte"));
  test::WriteText(scenario, Scenario("adversary:\n  start: 1\n  horizon: 3\n  window: 1\n  rate_limit: [1, 1, 1, 0, 1]\n"));
  run = RunAuvform("validate '" + scenario + "'", dir);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("adversary.rate_limit"));
  test::WriteText(scenario, Scenario("adversary:\n  start: 1\n  horizon: 3\n  window: 1\n  rate_limit: [1, 1]\n"));
  run = RunAuvform("validate '" + scenario + "'", dir);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("adversary.rate_limit"));
  // No section: the defaults (horizon 80 s) do not fit a 3 s scenario.
  test::WriteText(scenario, Scenario(""));
  run = RunAuvform("adversary '" + scenario + "' --out '" + dir.path() + "/x'", dir);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("bad.yaml:1:1: no 'adversary:' section") &&
                          Contains("adversary.horizon"));
}

}  // namespace cli_test_file
}  // namespace auvform
