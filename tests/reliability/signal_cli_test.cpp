// Ctrl-C during long commands, through the built binary started in the
// background: after SIGINT the process ends within kStopLatency with exit code 130, and
// what it wrote is whole, parses and says "partial": true, "interrupted": true; a second
// SIGINT ends it at once. For `adversary` the signal lands inside Ipopt's callbacks (an
// exception thrown there must come out of the solver), and the partial witness replays.
#include <catch2/catch.hpp>

#include <filesystem>

#include "tests/reliability/reliability_support.hpp"

namespace auvform {
namespace signal_cli_test_file {

using Catch::Contains;
using test::BackgroundAuvform;
using test::TempDir;

/// Sends SIGINT once `ready` shows on stderr and returns the exit code, checking the latency.
int InterruptWhen(BackgroundAuvform* cli, const std::string& ready, double ready_within) {
  REQUIRE(cli->WaitForStderr(ready, ready_within));
  const auto sent = test::Clock::now();
  cli->Signal(SIGINT);
  const std::optional<int> code = cli->WaitForExit(60.0);
  const double latency = test::SecondsSince(sent);
  INFO("stderr:\n" << cli->err());
  REQUIRE(code.has_value());
  CHECK(latency <= test::kStopLatency);
  CHECK_THAT(cli->err(), Contains("auvform: interrupted"));
  return *code;
}

/// No temporary file of the atomic writer may be left in `dir`.
void CheckNoTemporaries(const std::string& dir) {
  for (const std::string& name : test::ListDir(dir)) {
    INFO(name);
    CHECK(name.find(".tmp-") == std::string::npos);
  }
}

TEST_CASE("SIGINT during simulate: partial trajectory and summary, exit 130", "[reliability][signal]") {
  TempDir dir;
  test::WriteText(dir / "long.yaml", test::PaperDefaultWith("t_final: 400", "t_final: 40000"));
  BackgroundAuvform cli({"simulate", dir / "long.yaml", "--out", dir / "o"}, dir);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const int code = InterruptWhen(&cli, "", 1.0);
  CHECK(code == 130);
  const auto s = test::ReadJsonFile(dir / "o/summary.json");
  CHECK(s["status"] == "interrupted");
  CHECK(s["partial"] == true);
  CHECK(s["interrupted"] == true);
  CHECK_THAT(s["error"].get<std::string>(), Contains("interrupted by SIGINT at t = "));
  const std::vector<double> t = test::CheckCsvRows(test::ReadText(dir / "o/trajectory.csv"));
  REQUIRE(t.size() >= 2);
  CHECK(t.size() == s["trajectory_rows"].get<std::size_t>());
  CHECK(t.back() <= s["integrator"]["t_end"].get<double>());
  CHECK(t.back() < 40000.0);
  CheckNoTemporaries(dir / "o");
}

/// paper_default with 30 vehicles of 30 different k_p: `verify` checks 30 vehicle groups,
/// which takes its whole 60 s budget (the default scenario's one group takes ~2 s). With
/// `short_run` the run is 40 s (adversary horizon 20 s) instead of 400 s (80 s): the same
/// groups to verify, reached sooner.
std::string ThirtyGroups(bool short_run = false) {
  std::string text = test::ReadText(test::SourcePath("scenarios/paper_default.yaml"));
  if (short_run) {
    text = test::ReplaceFirst(test::ReplaceFirst(text, "t_final: 400", "t_final: 40"), "horizon: 80", "horizon: 20");
  }
  text = text.substr(0, text.find("\nvehicles:\n") + 1) +
         "vehicles:\n  - name: leader\n    control: {leader: reference}\n    initial: {slot_offset: [3, -3, 2]}\n";
  for (int i = 1; i < 30; ++i) {
    text += "  - name: f" + std::to_string(i) + "\n    control: {leader: 0, offset: [" + std::to_string(-3 * i) +
            ", " + std::to_string(2 * i) + ", 0], kp: " + std::to_string(40 + i) +
            "}\n    initial: {slot_offset: [1, 1, 0]}\n";
  }
  return text;
}

/// A leader and 199 followers over `t_final` s: its partial trajectory.csv is tens of MB,
/// so writing it after the first SIGINT takes a while.
std::string TwoHundredVehicles(double t_final) {
  std::string s = "name: fleet200\ncontroller: formation\nintegrator: {method: rk4, dt: 0.01, t_final: " +
                  std::to_string(t_final) + "}\nreference: {type: helix}\nvehicles:\n  - name: leader\n"
                  "    control: {leader: reference}\n    initial: {slot_offset: [1, -1, 0.5]}\n";
  for (int i = 1; i < 200; ++i) {
    s += "  - name: f" + std::to_string(i) + "\n    control: {leader: 0, offset: [" +
         std::to_string(-5 * (i / 10 + 1)) + ", " + std::to_string(5 * (i % 10) - 22) +
         ", 0]}\n    initial: {slot_offset: [0.5, 0.5, -0.5]}\n";
  }
  return s;
}

TEST_CASE("a second SIGINT ends the process at once", "[reliability][signal]") {
  TempDir dir;
  test::WriteText(dir / "fleet200.yaml", TwoHundredVehicles(1000));
  BackgroundAuvform cli({"simulate", dir / "fleet200.yaml", "--out", dir / "o"}, dir);
  // Long enough for a partial trajectory whose writing outlasts the second signal: under
  // AddressSanitizer the run covers a tenth of the simulated time in the same wall time
  // (after 3 s it had reached t = 3 s, and the write ended before the second signal came).
#if defined(AUVFORM_SANITIZER_TREE)
  std::this_thread::sleep_for(std::chrono::milliseconds(15000));
#else
  std::this_thread::sleep_for(std::chrono::milliseconds(3000));
#endif
  cli.Signal(SIGINT);
  REQUIRE(cli.WaitForStderr("auvform: interrupted: stopping", 10.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // the handler has run: not merged
  cli.Signal(SIGINT);  // while the partial trajectory is being written
  const auto sent = test::Clock::now();
  const std::optional<int> code = cli.WaitForExit(60.0);
  REQUIRE(code.has_value());
  CHECK(*code == 130);
  CHECK(test::SecondsSince(sent) <= test::kStopLatency);
  CHECK_THAT(cli.err(), Contains("auvform: interrupted again: quitting at once"));
  // Whatever was renamed into place is whole (atomic writes); no half file is visible.
  if (std::filesystem::exists(dir / "o/summary.json")) CHECK_NOTHROW(test::ReadJsonFile(dir / "o/summary.json"));
}

TEST_CASE("SIGINT during verify: a partial certificate that still re-checks, exit 130",
          "[reliability][signal]") {
  TempDir dir;
  test::WriteText(dir / "groups.yaml", ThirtyGroups());
  BackgroundAuvform cli({"verify", dir / "groups.yaml", "--out", dir / "o"}, dir);
  // Inside the searches: group 3 has started (a fixed delay once landed before the first
  // group, on a loaded machine, and nothing was cut short).
  const int code = InterruptWhen(&cli, "auvform verify: vehicle group 3/30", 240.0);
  CHECK(code == 130);
  const auto c = test::ReadJsonFile(dir / "o/certificate.json");
  CHECK(c["partial"] == true);
  CHECK(c["interrupted"] == true);
  CHECK(c["format"] == "auvform-certificate");
  // The search running when the signal came says it was cut short: undecided boxes
  // "not evaluated (interrupted)", or O7's level bisection stopped ("bisection_cut_short").
  bool cut_short = false;
  for (const auto& o : c["obligations"]) {
    for (const auto& part : o["parts"]) {
      const auto blocking = part.find("blocking");
      cut_short = cut_short || (blocking != part.end() && blocking->is_object() &&
                                blocking->value("term", std::string()) == "not evaluated (interrupted)");
    }
    if (o["recipe"] == "O7.core") {
      for (const char* part : {"m2", "m1"}) {
        cut_short = cut_short || o["claims"][part].value("bisection_cut_short", std::string()) == "interrupted";
      }
    }
  }
  CHECK(cut_short);
  // The groups not reached are named, not silently missing (group 3 of 30).
  REQUIRE(c.contains("groups_not_evaluated"));
  CHECK(c["groups_not_evaluated"].size() >= 1);
  CHECK_THAT(cli.err(), Contains("vehicle groups not evaluated, listed in \"groups_not_evaluated\""));
  CheckNoTemporaries(dir / "o");
  const auto check = test::RunAuvform("check-certificate '" + (dir / "o/certificate.json") + "'", dir);
  INFO(check.out << check.err);
  CHECK(check.exit_code == 0);
}

/// paper_default over 3 s with a search whose two Ipopt starts share 16 s of wall time.
std::string LongSearch() {
  std::string text = test::PaperDefaultWith("t_final: 400", "t_final: 3");
  text = text.substr(0, text.find("\nadversary:\n") + 1);
  return text + "adversary: {start: 2, horizon: 3, knot_dt: 0.5, window: 0.5, channels: [u], starts: 2, "
                "budget: 16, max_iter: 1000}\n";
}

TEST_CASE("SIGINT inside Ipopt during adversary: partial result whose witness replays, exit 130",
          "[reliability][signal]") {
  TempDir dir;
  const std::string scenario = dir / "search.yaml";
  test::WriteText(scenario, LongSearch());
  BackgroundAuvform cli({"adversary", scenario, "--out", dir / "o"}, dir);
  // Start 2 begins after start 1 has evaluated points: the best J so far is finite, and
  // the signal lands inside Ipopt's callbacks (the exception must come out of the solver).
  const int code = InterruptWhen(&cli, "adversary: ipopt start 2/", 240.0);
  CHECK(code == 130);
  const auto j = test::ReadJsonFile(dir / "o/adversary.json");
  CHECK(j["status"] == "interrupted");
  CHECK(j["partial"] == true);
  CHECK(j["interrupted"] == true);
  CHECK(j["O6"]["verdict"] == "INCONCLUSIVE");
  CHECK(j["ipopt_starts"].size() == 1);  // start 1 finished, start 2 was cut
  CheckNoTemporaries(dir / "o");
  for (const std::string& name : test::ListDir(dir / "o")) CHECK(name.find(".ipopt-start") == std::string::npos);
  const auto replay = test::RunAuvform("replay '" + scenario + "' '" + (dir / "o/worst_disturbance.csv") + "'", dir);
  INFO(replay.out << replay.err);
  CHECK(replay.exit_code == 0);
  CHECK_THAT(replay.out, Contains("reproduced"));
  CHECK(j["witness"]["J"] == test::ReadJsonFile(dir / "o/worst_disturbance.json")["J"]);
}

TEST_CASE("SIGINT during report: the partial report is complete and marked, exit 130",
          "[reliability][signal]") {
  TempDir dir;
  // The simulation and Lyapunov stages before it are not what is tested: a 40 s run.
  test::WriteText(dir / "groups.yaml", ThirtyGroups(true));
  BackgroundAuvform cli({"report", dir / "groups.yaml", "--quick", "--out", dir / "report"}, dir);
  // During the interval verification of the 30 groups (stage 3 of 4, its whole budget):
  // the adversarial stage is then cut at once and no figure is drawn.
  REQUIRE(cli.WaitForStderr("auvform report: [3/4]", 240.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const int code = InterruptWhen(&cli, "", 1.0);
  CHECK(code == 130);
  const auto r = test::ReadJsonFile(dir / "report/report.json");
  CHECK(r["partial"] == true);
  CHECK(r["interrupted"] == true);
  const auto c = test::ReadJsonFile(dir / "report/certificate.json");
  CHECK(c["interrupted"] == true);
  CHECK(c.contains("groups_not_evaluated"));  // 1 s into a 15 s stage: groups were left
  CHECK(test::ReadJsonFile(dir / "report/summary.json")["status"] == "ok");  // stage 1 had finished
  CHECK_THAT(test::ReadText(dir / "report/index.html"), Contains("not drawn: the report was interrupted"));
  CheckNoTemporaries(dir.path());
  CheckNoTemporaries(dir / "report");
}

/// campaign.json without its timing (the only part that depends on the run).
nlohmann::json WithoutTiming(nlohmann::json j) {
  j.erase("timing");
  return j;
}

TEST_CASE("SIGINT during campaign: the finished samples are kept, exit 130, and --resume completes it",
          "[reliability][signal][campaign]") {
  TempDir dir;
  test::WriteText(dir / "c.yaml",
                  "campaign:\n  name: cut\n  scenario: builtin\n  samples: 16\n  seed: 4\n  t_final: 60\n"
                  "  analyses: [simulate]\n  vary:\n    - field: initial.x\n      distribution: {uniform: [-1, 1]}\n");
  BackgroundAuvform cli({"campaign", dir / "c.yaml", "--out", dir / "cut"}, dir);
  const int code = InterruptWhen(&cli, "auvform campaign: 2/16 samples", 60.0);
  CHECK(code == 130);
  CHECK_THAT(cli.err(), Contains("--resume continues it"));
  const auto partial = test::ReadJsonFile(dir / "cut/campaign.json");
  CHECK(partial["partial"] == true);
  const int kept = partial["counts"]["samples"].get<int>();
  CHECK(kept >= 2);
  CHECK(kept < 16);
  CheckNoTemporaries(dir / "cut");
  // Without --resume the directory is refused; with it the rest runs.
  CHECK(test::RunAuvform("campaign '" + dir / "c.yaml" + "' --out '" + dir / "cut" + "'", dir).exit_code == 2);
  const test::CommandResult resumed =
      test::RunAuvform("campaign '" + dir / "c.yaml" + "' --out '" + dir / "cut" + "' --resume", dir);
  INFO(resumed.err);
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(resumed.out, Contains(std::to_string(kept) + " from a previous run"));
  const test::CommandResult whole =
      test::RunAuvform("campaign '" + dir / "c.yaml" + "' --out '" + dir / "whole" + "'", dir);
  REQUIRE(whole.exit_code == 0);
  CHECK(test::ReadText(dir / "cut/samples.csv") == test::ReadText(dir / "whole/samples.csv"));
  CHECK(WithoutTiming(test::ReadJsonFile(dir / "cut/campaign.json")) ==
        WithoutTiming(test::ReadJsonFile(dir / "whole/campaign.json")));
}

}  // namespace signal_cli_test_file
}  // namespace auvform
