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
  CHECK(scenarios >= 5);  // paper_default, open_loop_step, semi_global, o3_proved, fleet_32
}

}  // namespace shipped_scenarios_test_file
}  // namespace auvform
