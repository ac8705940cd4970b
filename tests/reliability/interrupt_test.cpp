// The Ctrl-C mechanism in-process (common/interrupt.hpp): every loop that polls it
// stops and keeps what it has — the simulator (via RunScenario: the trajectory up to the
// last step, summary "interrupted"), the branch-and-bound (the boxes left undecided,
// "not evaluated (interrupted)") and the adversary's search (the best point so far, the
// methods that finished).
#include <catch2/catch.hpp>

#include <signal.h>

#include "run/run_scenario.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_adversary.hpp"
#include "common/interrupt.hpp"
#include "tests/common/cli_support.hpp"
#include "adversary/search.hpp"
#include "verification/branch_and_bound.hpp"

namespace auvform {
namespace interrupt_test_file {

using Catch::Contains;

/// Clears the flag however the test ends (the executable's other tests must not see it).
struct InterruptGuard {
  InterruptGuard() { ResetInterrupt(); }
  ~InterruptGuard() { ResetInterrupt(); }
};

TEST_CASE("the flag, the signal name and the exit code", "[reliability][interrupt]") {
  InterruptGuard guard;
  CHECK_FALSE(InterruptRequested());
  CHECK_NOTHROW(ThrowIfInterrupted(1.0));
  RequestInterrupt(SIGTERM);
  CHECK(InterruptRequested());
  CHECK(std::string(InterruptSignalName()) == "SIGTERM");
  CHECK(InterruptExitCode() == 143);
  CHECK_THROWS_WITH(ThrowIfInterrupted(2.5), "interrupted by SIGTERM at t = 2.5 s");
  ResetInterrupt();
  RequestInterrupt(SIGINT);
  CHECK(InterruptExitCode() == 130);
}

TEST_CASE("an interrupted run keeps its steps and says so in the summary", "[reliability][interrupt]") {
  InterruptGuard guard;
  const Scenario sc = LoadScenarioFile(test::SourcePath("scenarios/open_loop_step.yaml"));
  RunOptions options;
  options.extra_observer = [](double t, const Eigen::VectorXd&, const FleetProbe&, bool) {
    if (t >= 2.0 && !InterruptRequested()) RequestInterrupt(SIGINT);
  };
  const RunResult r = RunScenario(sc, options);
  CHECK(r.interrupted);
  CHECK(r.failed);
  CHECK(r.error == "interrupted by SIGINT at t = 2.01 s");
  CHECK(r.stats.t_end == Approx(2.0));
  CHECK(r.recorder->row_count() == 21);  // t = 0, 0.1, ..., 2.0
  const auto summary = MakeSummary(sc, r);
  CHECK(summary["status"] == "interrupted");
  CHECK(summary["partial"] == true);
  CHECK(summary["interrupted"] == true);
}

TEST_CASE("an interrupted branch-and-bound leaves the rest undecided", "[reliability][interrupt]") {
  InterruptGuard guard;
  long calls = 0;
  verification::Predicate undecidable;
  undecidable.evaluate = [&calls](const verification::Box&) {
    if (++calls == 40) RequestInterrupt(SIGINT);
    return verification::BoxVerdict{Tribool::kUnknown, 0.0, "never decided"};
  };
  verification::BnbOptions options;
  options.threads = 1;
  options.time_budget = 1e9;
  const verification::Box domain{Interval(0.0, 1.0), Interval(0.0, 1.0)};
  const verification::BnbResult r = verification::RunBranchAndBound(domain, undecidable, options);
  CHECK(r.verdict == Verdict::kInconclusive);
  CHECK(r.budget_exhausted);
  CHECK(calls == 40);
  CHECK(r.undecided_volume == Approx(1.0));
  // Levels of 1, 2, 4, 8, 16 boxes (31 evaluations), then 9 of the 32 of the next level:
  // the search stops inside the level, the 23 others stay unevaluated.
  CHECK(r.evaluations == 40);
  CHECK(r.undecided == 32);
  CHECK((r.blocking == "never decided" || r.blocking == "not evaluated (interrupted)"));
}

/// paper_default over 3 s with a small search of the leader's surge disturbance.
Scenario SmallSearchScenario() {
  std::string text = test::ReadText(test::SourcePath("scenarios/paper_default.yaml"));
  text.replace(text.find("t_final: 400"), 12, "t_final: 3");
  text = text.substr(0, text.find("\nadversary:\n") + 1) +
         "adversary: {start: 2, horizon: 3, knot_dt: 0.5, window: 0.5, vehicles: [leader], "
         "channels: [u], starts: 1, budget: 3, max_iter: 3, gradient_check: false}\n";
  return LoadScenarioText(text, "small_search.yaml");
}

TEST_CASE("an interrupted search returns the best point so far", "[reliability][interrupt]") {
  InterruptGuard guard;
  const Scenario sc = SmallSearchScenario();
  const adversary::AdversaryProblem problem(sc.fleet, sc.formation, sc.integrator, AdversaryConfigOf(sc));
  adversary::SearchSettings settings;
  settings.starts = 1;
  settings.budget_seconds = 3.0;
  settings.max_iter = 3;
  settings.gradient_check = false;
  settings.progress = [](const adversary::Progress& p) {  // Ipopt has finished by then
    if (p.phase == "random") RequestInterrupt(SIGINT);
  };
  const adversary::SearchReport report = adversary::RunSearch(problem, settings);
  CHECK(report.interrupted);
  REQUIRE(report.methods.size() == 1);
  CHECK(report.methods[0].optimizer == adversary::Optimizer::kIpopt);
  CHECK(std::isfinite(report.best_J));
  CHECK(report.best_J >= report.methods[0].best_J);
  REQUIRE(report.best_p.size() == problem.size());
  CHECK_THROWS_AS(problem.Evaluate<double>(report.best_p), Interrupted);  // still requested
  ResetInterrupt();
  CHECK(problem.Evaluate<double>(report.best_p) == report.best_J);  // an evaluated point
}

}  // namespace interrupt_test_file
}  // namespace auvform
