// Fault handling of the CLI, through the built binary: a run that produces inf or
// NaN mid-way and one that reaches the pitch guard stop with a message naming vehicle,
// time and state and keep the trajectory up to the last good step; an output folder that
// cannot be written is one line and exit 1 for every command that writes, with nothing
// left behind; a scenario with no vehicles is rejected (exit 2) and one with 200 runs.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <filesystem>
#include <sstream>

#include "tests/reliability/reliability_support.hpp"

namespace auvform {
namespace fault_cli_test_file {

using Catch::Contains;
using Catch::StartsWith;
using test::RunAuvform;
using test::TempDir;

/// One open-loop AUV whose surge torque jumps to 1e300 N at t = 1 s with the limit raised
/// to match: the quadratic surge damping d11q·u|u| then overflows within a step.
const char* const kBlowUp = R"(name: blow_up
controller: open_loop
integrator: {method: rk4, dt: 0.01, t_final: 5, output_dt: 0.1}
vehicles:
  - name: runaway
    params: {d11q: 1}
    limits: {tau_u: 1e300}
    initial: {position: [0, 0, 5]}
    open_loop: {tau_u: {type: step, time: 1, before: 10, after: 1e300}}
)";

/// Pitch torque at its limit against the restoring moment: θ reaches θ_max = 1.2 rad.
const char* const kPitchUp = R"(name: pitch_up
controller: open_loop
theta_max: 1.2
integrator: {method: rk4, dt: 0.01, t_final: 120}
vehicles:
  - name: climber
    initial: {position: [0, 0, 5]}
    open_loop: {tau_q: {type: constant, value: 150}}
)";

/// The run stopped with `needle` in its error: exit 3, the summary marked failed and
/// partial, the trajectory whole (finite rows of full width) and ending at or before t_end.
double CheckFailedRun(const test::CommandResult& r, const std::string& out_dir, const std::string& needle) {
  INFO(r.err);
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.err, StartsWith("auvform: simulation failed: ") && Contains(needle));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  const auto s = test::ReadJsonFile(out_dir + "/summary.json");
  CHECK(s["status"] == "failed");
  CHECK(s["partial"] == true);
  CHECK(s["interrupted"] == false);
  CHECK_THAT(s["error"].get<std::string>(), Contains(needle));
  const double t_end = s["integrator"]["t_end"];
  const std::vector<double> t = test::CheckCsvRows(test::ReadText(out_dir + "/trajectory.csv"));
  REQUIRE(t.size() >= 2);
  CHECK(t.size() == s["trajectory_rows"].get<std::size_t>());
  CHECK(std::is_sorted(t.begin(), t.end()));
  CHECK(t.back() <= t_end);
  CHECK(t.back() >= t_end - s["integrator"]["output_dt"].get<double>());
  return t_end;
}

TEST_CASE("inf/NaN mid-run: vehicle, time and state named, trajectory kept to the last good step",
          "[reliability][fault]") {
  TempDir dir;
  test::WriteText(dir / "blow_up.yaml", kBlowUp);
  const auto r = RunAuvform("simulate '" + (dir / "blow_up.yaml") + "' --out '" + (dir / "o") + "'", dir);
  const double t_end = CheckFailedRun(r, dir / "o", "non-finite value");
  CHECK_THAT(r.err, Contains("in vehicle 0 (runaway) state '") && Contains("' at t = 1.01 s"));
  CHECK(t_end == Approx(1.0));
}

TEST_CASE("pitch singularity: vehicle, time, theta and the whole state named", "[reliability][fault]") {
  TempDir dir;
  test::WriteText(dir / "pitch.yaml", kPitchUp);
  const auto r = RunAuvform("simulate '" + (dir / "pitch.yaml") + "' --out '" + (dir / "o") + "'", dir);
  const double t_end = CheckFailedRun(r, dir / "o", "reached theta_max = 1.2 rad");
  CHECK_THAT(r.err, Contains("vehicle 0 (climber) state 'theta': pitch |theta| = ") &&
                        Contains("(the kinematics are singular at pi/2); state: x = ") &&
                        Contains(" s "));
  CHECK(t_end > 0.0);
  CHECK(t_end < 120.0);
}

TEST_CASE("an output folder that cannot be written: one line, exit 1, nothing written",
          "[reliability][fault]") {
  TempDir dir;
  test::WriteText(dir / "blocker", "a regular file\n");
  // Every command runs the built-in default scenario and must fail before its work starts.
  const std::vector<std::string> commands{"simulate", "simulate --ablation", "lyapunov",
                                          "verify", "adversary", "report --quick"};
  std::vector<std::string> targets{dir / "blocker/out"};  // a path under a regular file
  // The tests run as root, where chmod 0500 does not stop a write; sysfs refuses new
  // entries even to root, both below it (mkdir fails) and in an existing folder of it
  // (access(W_OK) passes for root, creating a file does not).
  if (std::filesystem::is_directory("/sys/kernel") && ::mkdir("/sys/auvform-probe", 0755) != 0) {
    targets.push_back("/sys/auvform-reliability/out");
    targets.push_back("/sys/kernel");
  }
  for (const std::string& target : targets) {
    for (const std::string& command : commands) {
      const std::vector<std::string> before = test::ListDir(dir.path());
      const auto r = RunAuvform(command + " --out '" + target + "'", dir);
      INFO(command << " --out " << target << "\n" << r.err);
      CHECK(r.exit_code == 1);
      CHECK_THAT(r.err, StartsWith("auvform: error: "));
      // It names the target or the folder of it that could not be made or written.
      const std::size_t close = r.err.rfind('\''), open = r.err.rfind('\'', close - 1);
      REQUIRE(open != std::string::npos);
      const std::string named = r.err.substr(open + 1, close - open - 1);
      CHECK(!named.empty());
      CHECK(target.rfind(named, 0) == 0);
      // One line and no stdout: refused before the work (verify, adversary and report
      // print progress lines on stderr once they run).
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
      CHECK(r.out.empty());
      CHECK(test::ListDir(dir.path()) == before);
      CHECK(test::ReadText(dir / "blocker") == "a regular file\n");
    }
  }
}

TEST_CASE("a scenario without vehicles is one clear error, exit 2", "[reliability][fault]") {
  TempDir dir;
  test::WriteText(dir / "empty.yaml",
                  "name: nobody\ncontroller: open_loop\nintegrator: {dt: 0.01, t_final: 1}\n"
                  "vehicles: []\n");
  for (const std::string& out : std::vector<std::string>{"", " --out '" + (dir / "o") + "'"}) {
    const std::string command = out.empty() ? "validate" : "simulate";
    const auto r = RunAuvform(command + " '" + (dir / "empty.yaml") + "'" + out, dir);
    INFO(command << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, StartsWith(dir / "empty.yaml:4:") && Contains("'vehicles'"));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(dir / "o"));
  }
}

/// A leader on the helix and 199 followers of it on a 20 × 10 grid of offsets.
std::string TwoHundredVehicles() {
  std::ostringstream s;
  s << "name: fleet200\ncontroller: formation\nintegrator: {method: rk4, dt: 0.01, t_final: 1}\n"
       "reference: {type: helix}\nvehicles:\n"
       "  - name: leader\n    control: {leader: reference}\n    initial: {slot_offset: [1, -1, 0.5]}\n";
  for (int i = 1; i < 200; ++i) {
    s << "  - name: f" << i << "\n    control: {leader: 0, offset: [" << -5.0 * (i / 10 + 1) << ", "
      << 5.0 * (i % 10 - 4.5) << ", 0]}\n    initial: {slot_offset: [0.5, 0.5, -0.5], psi: "
      << 0.01 * i << "}\n";
  }
  return s.str();
}

TEST_CASE("a scenario with 200 vehicles runs", "[reliability][fault]") {
  TempDir dir;
  test::WriteText(dir / "fleet200.yaml", TwoHundredVehicles());
  const auto v = RunAuvform("validate '" + (dir / "fleet200.yaml") + "'", dir);
  CHECK(v.exit_code == 0);
  CHECK_THAT(v.out, Contains("200 vehicles, controller formation"));
  const auto r = RunAuvform("simulate '" + (dir / "fleet200.yaml") + "' --out '" + (dir / "o") + "'", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto s = test::ReadJsonFile(dir / "o/summary.json");
  CHECK(s["status"] == "ok");
  REQUIRE(s["vehicles"].size() == 200);
  CHECK(s["vehicles"][199]["name"] == "f199");
  const std::vector<double> t = test::CheckCsvRows(test::ReadText(dir / "o/trajectory.csv"));
  CHECK(t.size() == 11);
  const std::string header = test::Lines(test::ReadText(dir / "o/trajectory.csv"))[0];
  CHECK_THAT(header, Contains("f199.e_z[m]"));
  for (const auto& veh : s["vehicles"]) {
    INFO(veh["name"]);
    CHECK(veh["final_state"]["x"].is_number());
  }
}

/// paper_default over 3 s with a 2-start Ipopt search of one iteration each.
std::string OneIterationSearch() {
  std::string text = test::PaperDefaultWith("t_final: 400", "t_final: 3");
  text = text.substr(0, text.find("\nadversary:\n") + 1);
  return text + R"(adversary:
  start: 2
  horizon: 3
  knot_dt: 0.5
  window: 0.5
  vehicles: [leader]
  channels: [u]
  starts: 2
  budget: 20
  max_iter: 1
)";
}

TEST_CASE("Ipopt ending without success: the status is reported and the best point kept",
          "[reliability][fault]") {
  TempDir dir;
  test::WriteText(dir / "search.yaml", OneIterationSearch());
  const auto r = RunAuvform("adversary '" + (dir / "search.yaml") +
                                "' --optimizer ipopt --no-gradient-check --out '" + (dir / "o") + "'", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("ipopt start 1/2: Maximum_Iterations_Exceeded after 1 iterations, dual infeasibility ") &&
                        Contains("ipopt start 2/2: Maximum_Iterations_Exceeded after 1 iterations, dual infeasibility ") &&
                        Contains("(tol 1e-07; its best point"));
  const auto j = test::ReadJsonFile(dir / "o/adversary.json");
  REQUIRE(j["ipopt_starts"].size() == 2);
  for (const auto& start : j["ipopt_starts"]) {
    CHECK(start["status"] == "Maximum_Iterations_Exceeded");
    CHECK(start["success"] == false);
    CHECK(start["best_J"].get<double>() > 0.0);
    // How far from converged it stopped: one iteration leaves the KKT error above tol.
    REQUIRE(start["final_dual_infeasibility"].is_number());
    CHECK(start["final_dual_infeasibility"].get<double>() > j["ipopt_options"]["tol"].get<double>());
    CHECK(start["final_barrier_mu"].get<double>() > 0.0);
  }
  CHECK(j["ipopt_options"]["mu_strategy"] == "monotone");
  CHECK_THAT(j["ipopt_options"]["hessian_approximation"].get<std::string>(), Contains("sr1"));
  const auto replay = RunAuvform("replay '" + (dir / "search.yaml") + "' '" + (dir / "o/worst_disturbance.csv") + "'", dir);
  INFO(replay.err);
  CHECK(replay.exit_code == 0);
  CHECK_THAT(replay.out, Contains("reproduced"));
}

}  // namespace fault_cli_test_file
}  // namespace auvform
