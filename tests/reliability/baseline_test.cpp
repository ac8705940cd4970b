// Regression baseline of the default scenario: recomputes the key figures with
// the built CLI and compares them with tests/baseline/default.json, printing old versus new
// for every figure beyond its tolerance. The file is only read here; scripts/update-baseline
// regenerates it on purpose.
#include <catch2/catch.hpp>

#include "tests/reliability/baseline_figures.hpp"
#include "tests/reliability/reliability_support.hpp"

namespace auvform {
namespace baseline_test_file {

TEST_CASE("the default scenario's key figures match tests/baseline/default.json", "[reliability][baseline]") {
  const std::string path = test::SourcePath("tests/baseline/default.json");
  const nlohmann::json baseline = test::ReadJsonFile(path);
  REQUIRE(baseline["format"] == "auvform-baseline/1");
  test::TempDir dir;
  const baseline::Outputs outputs = baseline::RunDefaultScenario(AUVFORM_BINARY, dir.path());
  INFO("the built-in scenario changed since the baseline was made: run scripts/update-baseline");
  REQUIRE(outputs.summary["scenario_hash"] == baseline["scenario_hash"]);
  const std::vector<baseline::Figure> figures = baseline::CollectFigures(outputs);
  CHECK(figures.size() == baseline["figures"].size());
  const std::vector<std::string> drift = baseline::CompareWithBaseline(baseline, figures);
  std::string report;
  for (const std::string& line : drift) report += "  " + line + "\n";
  INFO(drift.size() << " of " << figures.size() << " figures drifted (scripts/update-baseline "
                    "regenerates " << path << " if the change is intended):\n" << report);
  CHECK(drift.empty());
}

TEST_CASE("the comparison flags drift, vanished and new figures", "[reliability][baseline]") {
  baseline::Outputs outputs;
  outputs.summary = {{"scenario", "s"}, {"scenario_hash", "h"}, {"version", "v"}};
  const std::vector<baseline::Figure> old{{"simulate.a.late_error_max", 0.2, "m"},
                                          {"verify.O1.verdict", "PROVED", ""},
                                          {"simulate.a.saturated_time.u", 0.43, "s"}};
  const nlohmann::json file = baseline::MakeBaseline(outputs, old, nullptr);
  CHECK(baseline::CompareWithBaseline(file, old).empty());
  std::vector<baseline::Figure> now = old;
  now[0].value = 0.2 * (1 + 5e-7);  // inside rel 1e-6
  now[2].value = 0.44;              // inside abs 0.02
  CHECK(baseline::CompareWithBaseline(file, now).empty());
  now[0].value = 0.2 * (1 + 2e-6);
  now[1].value = "INCONCLUSIVE";
  now.push_back({"verify.O9.verdict", "PROVED", ""});
  const auto drift = baseline::CompareWithBaseline(file, now);
  REQUIRE(drift.size() == 3);
  CHECK_THAT(drift[0], Catch::StartsWith("simulate.a.late_error_max: baseline 0.2, now 0.2000004"));
  CHECK_THAT(drift[1], Catch::StartsWith("verify.O1.verdict: baseline \"PROVED\", now \"INCONCLUSIVE\""));
  CHECK_THAT(drift[2], Catch::Contains("new figure"));
  now.erase(now.begin());
  CHECK_THAT(baseline::CompareWithBaseline(file, now)[0], Catch::Contains("no longer computed"));
}

TEST_CASE("a regeneration keeps the tolerances written in the file", "[reliability][baseline]") {
  baseline::Outputs outputs;
  outputs.summary = {{"scenario", "s"}, {"scenario_hash", "h"}, {"version", "v"}};
  const std::vector<baseline::Figure> figures{{"simulate.a.late_error_max", 0.2, "m"}};
  nlohmann::json previous = baseline::MakeBaseline(outputs, figures, nullptr);
  previous["figures"]["simulate.a.late_error_max"]["rel"] = 1e-3;
  previous["figures"]["simulate.a.late_error_max"]["why"] = "edited by hand";
  const nlohmann::json again = baseline::MakeBaseline(outputs, figures, previous);
  CHECK(again["figures"]["simulate.a.late_error_max"]["rel"] == 1e-3);
  CHECK(again["figures"]["simulate.a.late_error_max"]["why"] == "edited by hand");
}

}  // namespace baseline_test_file
}  // namespace auvform
