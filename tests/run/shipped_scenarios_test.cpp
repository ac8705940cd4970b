// Every scenario shipped in scenarios/ flies: `simulate` runs it to its t_final without
// leaving the attitude envelope or diverging (a campaign file there is not a scenario).
#include <filesystem>

#include "run/run_scenario.hpp"
#include "tests/common/cli_support.hpp"

namespace auvform {
namespace shipped_scenarios_test_file {

TEST_CASE("every shipped scenario runs to its t_final", "[run][scenario]") {
  int scenarios = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::SourcePath("scenarios"))) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".yaml") continue;
    if (test::ReadText(path).find("\ncampaign:") != std::string::npos) continue;
    INFO(path);
    const Scenario sc = LoadScenarioFile(path);
    const RunResult r = RunScenario(sc);
    INFO(r.error);
    CHECK_FALSE(r.failed);
    const std::size_t n = r.recorder->columns().size();
    REQUIRE(r.recorder->row_count() >= 2);
    CHECK(r.recorder->data()[(r.recorder->row_count() - 1) * n] == Approx(sc.integrator.t_final));
    ++scenarios;
  }
  CHECK(scenarios >= 6);  // paper_default, open_loop_step, semi_global, o3_proved, fleet_32, compensated
}

TEST_CASE("compensated.yaml: the compensation on a mismatched plant beats the paper's law on the same plant", "[run][scenario]") {
  const Scenario comp = LoadScenarioFile(test::SourcePath("scenarios/compensated.yaml"));
  Scenario paper = comp;
  for (std::size_t i = 0; i < comp.fleet.size(); ++i) {
    REQUIRE(comp.formation.vehicles[i].compensation);
    REQUIRE(comp.fleet[i].nominal.has_value());
    CHECK(comp.fleet[i].params.m11 != comp.fleet[i].nominal->m11);  // the plant is not the model
    paper.formation.vehicles[i].compensation = false;
  }
  const RunResult a = RunScenario(comp), b = RunScenario(paper);
  REQUIRE_FALSE(a.failed);
  REQUIRE_FALSE(b.failed);
  for (std::size_t i = 0; i < comp.fleet.size(); ++i) {
    const auto ea = a.recorder->stats(static_cast<int>(i)).late_error_max;
    const auto eb = b.recorder->stats(static_cast<int>(i)).late_error_max;
    REQUIRE(ea.has_value());
    REQUIRE(eb.has_value());
    INFO(comp.fleet[i].name << ": compensated " << *ea << " m, paper's law " << *eb << " m");
    CHECK(*ea < 0.5 * *eb);
  }
}

}  // namespace shipped_scenarios_test_file
}  // namespace auvform
