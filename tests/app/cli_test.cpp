// The auvform binary end to end: exit codes, one-line errors, nothing written on a bad
// scenario, output files and their headers, partial outputs of a failed run.
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstdlib>

#include "tests/common/cli_support.hpp"

namespace auvform {
namespace cli_test_file {

using test::RunAuvform;
using test::TempDir;

const std::string kOpenLoop = test::SourcePath("scenarios/open_loop_step.yaml");
const std::string kPaperDefault = test::SourcePath("scenarios/paper_default.yaml");

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(test::ReadText(path));
}

TEST_CASE("validate accepts the shipped scenarios and says what beyond the paper they use", "[cli]") {
  TempDir dir;
  const auto ol = RunAuvform("validate '" + kOpenLoop + "'", dir);
  CHECK(ol.exit_code == 0);
  CHECK(ol.out == "OK: " + kOpenLoop + ": 1 vehicle, controller open_loop, t_final 60 s\n");
  const auto pd = RunAuvform("validate '" + kPaperDefault + "'", dir);
  CHECK(pd.exit_code == 0);
  CHECK(pd.out == "OK: " + kPaperDefault + ": 4 vehicles, controller formation, t_final 400 s\n");
  const std::string comp = test::SourcePath("scenarios/compensated.yaml");
  const auto c = RunAuvform("validate '" + comp + "'", dir);
  CHECK(c.exit_code == 0);
  CHECK(c.out == "OK: " + comp + ": 4 vehicles, controller formation, t_final 400 s, compensation on 4, "
                 "uncertainty class on 4 (verify refuses a class)\n");
}

TEST_CASE("a bad scenario: exit 2, one stderr line, no output written", "[cli]") {
  TempDir dir;
  const std::string text = test::ReadText(kOpenLoop);
  const std::string bad = text.substr(0, text.find("  dt: 0.01")) + "  dt: -0.01" +
                          text.substr(text.find("  dt: 0.01") + 10);
  test::WriteText(dir / "bad.yaml", bad);
  const auto r = RunAuvform("simulate '" + (dir / "bad.yaml") + "' --out '" + (dir / "out") + "'",
                            dir);
  CHECK(r.exit_code == 2);
  const std::string line = std::to_string(test::LineOf(bad, "dt: -0.01"));
  CHECK(r.err == dir / "bad.yaml" + ":" + line + ":7: key 'integrator.dt': value '-0.01' — " +
                     "expected a positive number (s)\n");
  CHECK(r.out.empty());
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
  const auto v = RunAuvform("validate '" + (dir / "bad.yaml") + "'", dir);
  CHECK(v.exit_code == 2);
  CHECK(test::Lines(v.err).size() == 1);
  CHECK(test::ListDir(dir.path()) == std::vector<std::string>{"bad.yaml"});
}

TEST_CASE("validate checks a campaign file and what it loads without running it", "[cli]") {
  TempDir dir;
  const std::string good = test::SourcePath("scenarios/campaign_default.yaml");
  const auto ok = RunAuvform("validate '" + good + "'", dir);
  CHECK(ok.exit_code == 0);
  CHECK(ok.out == "OK: " + good + ": campaign campaign_default, 240 samples (seed 2026) of the built-in scenario "
                  "(4 vehicles, controller formation, t_final 200 s), 7 varied fields (22 draws per sample), "
                  "analyses simulate lyapunov\n");
  CHECK(test::ListDir(dir.path()).empty());  // nothing run, nothing written
  // A bad value: the loader's file:line:col line, the same one `campaign` stops with.
  const std::string text = test::ReadText(good);
  const std::string bad = test::ReplaceFirst(text, "samples: 240", "samples: 0");
  test::WriteText(dir / "bad.yaml", bad);
  const auto v = RunAuvform("validate '" + (dir / "bad.yaml") + "'", dir);
  CHECK(v.exit_code == 2);
  CHECK(v.out.empty());
  CHECK(v.err == dir / "bad.yaml" + ":" + std::to_string(test::LineOf(bad, "samples: 0")) +
                     ":12: key 'campaign.samples': value '0' — expected an integer in [1, 1000000]\n");
  CHECK(RunAuvform("campaign '" + (dir / "bad.yaml") + "' --out '" + (dir / "c") + "'", dir).err == v.err);
  // A bad key, and a base scenario that does not load: both found before anything runs.
  test::WriteText(dir / "key.yaml", test::ReplaceFirst(text, "  seed: 2026", "  sed: 2026"));
  const auto k = RunAuvform("validate '" + (dir / "key.yaml") + "'", dir);
  CHECK(k.exit_code == 2);
  CHECK_THAT(k.err, Catch::Contains("key.yaml:" + std::to_string(test::LineOf(text, "  seed: 2026")) +
                                    ":3: unknown key 'campaign.sed' — expected one of: name, scenario, samples, seed,"));
  test::WriteText(dir / "ref.yaml", test::ReplaceFirst(text, "scenario: builtin", "scenario: missing.yaml"));
  const auto ref = RunAuvform("validate '" + (dir / "ref.yaml") + "'", dir);
  CHECK(ref.exit_code == 2);
  CHECK_THAT(ref.err, Catch::Contains("key 'campaign.scenario': value 'missing.yaml'"));
  CHECK(test::ListDir(dir.path()) == std::vector<std::string>{"bad.yaml", "key.yaml", "ref.yaml"});
}

TEST_CASE("validate checks a scenario's tune: section as tune would", "[cli]") {
  TempDir dir;
  const std::string text = test::ReadText(kPaperDefault);
  test::WriteText(dir / "tune.yaml", text + "\ntune:\n  freeze: [L, epsilon]\n  starts: 2\n");
  const auto ok = RunAuvform("validate '" + (dir / "tune.yaml") + "'", dir);
  CHECK(ok.exit_code == 0);
  CHECK(ok.out == "OK: " + dir / "tune.yaml" + ": 4 vehicles, controller formation, t_final 400 s; tune: 2 frozen, "
                  "outer search over kp kd lambda, 2 starts, max_iter 500\n");
  const std::string bad = text + "\ntune:\n  starts: 0\n";
  test::WriteText(dir / "bad.yaml", bad);
  const auto b = RunAuvform("validate '" + (dir / "bad.yaml") + "'", dir);
  CHECK(b.exit_code == 2);
  CHECK(b.err == dir / "bad.yaml" + ":" + std::to_string(test::LineOf(bad, "starts: 0")) +
                     ":11: key 'tune.starts': value '0' — expected an integer in 1..64\n");
  // What only tune's own checks see: a range that leaves the outer search no interval.
  test::WriteText(dir / "range.yaml", text + "\ntune:\n  ranges: {kp: [0, 60]}\n");
  const auto r = RunAuvform("validate '" + (dir / "range.yaml") + "'", dir);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(r.err == "auvform: error: " + dir / "range.yaml" +
                     ": tune: the range of kp leaves no positive interval for the outer search\n");
  // A scenario tune refuses before its first stage: validate refuses it with tune's reason.
  test::WriteText(dir / "class.yaml", test::ReadText(test::SourcePath("scenarios/compensated.yaml")) +
                                          "\ntune:\n  starts: 2\n");
  const auto c = RunAuvform("validate '" + (dir / "class.yaml") + "'", dir);
  CHECK(c.exit_code == 2);
  CHECK(c.out.empty());
  const auto t = RunAuvform("tune '" + (dir / "class.yaml") + "' --out '" + (dir / "t") + "'", dir);
  REQUIRE(t.exit_code == 2);
  REQUIRE_THAT(t.err, Catch::StartsWith("auvform: error: tune: "));
  CHECK(c.err == "auvform: error: " + dir / "class.yaml" + ": " + t.err.substr(std::string("auvform: error: ").size()));
}

#ifdef AUVFORM_TEST_MPIRUN
/// `mpirun -np 2 auvform ARGS`: its exit status and what both ranks printed.
std::pair<int, std::string> RunOnTwoRanks(const std::string& args, const TempDir& dir) {
  const std::string root = ::geteuid() == 0 ? " --allow-run-as-root" : "";
  const std::string cmd = std::string(AUVFORM_TEST_MPIRUN) + root + " --oversubscribe -np 2 '" AUVFORM_BINARY "' " +
                          args + " > '" + (dir / "mpi.log") + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return {status, test::ReadText(dir / "mpi.log")};
}

std::size_t Count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

TEST_CASE("under mpirun -np 2 a command that does not distribute refuses or runs on rank 0 alone", "[cli][mpi]") {
  TempDir dir;
  const auto [status, log] = RunOnTwoRanks("simulate '" + kOpenLoop + "' --out '" + (dir / "s") + "'", dir);
  INFO(log);
  CHECK(status != 0);
  CHECK(Count(log, "auvform: error: simulate does not distribute its work over MPI ranks: under mpirun -np 2 every "
                   "rank would run it in full and write the same files; run it without mpirun (or with mpirun "
                   "-np 1)\n") == 1);
  CHECK_FALSE(std::filesystem::exists(dir / "s"));
  const auto [vstatus, vlog] = RunOnTwoRanks("validate '" + kOpenLoop + "'", dir);
  INFO(vlog);
  CHECK(vstatus == 0);
  CHECK(Count(vlog, "auvform validate: runs on rank 0 alone (it does not distribute its work over MPI ranks); "
                    "rank 1 does nothing\n") == 1);
  CHECK(Count(vlog, "OK: " + kOpenLoop + ": 1 vehicle") == 1);
}
#endif

TEST_CASE("bad command-line use exits 2", "[cli]") {
  TempDir dir;
  CHECK(RunAuvform("simulate --no-such-option", dir).exit_code == 2);
  CHECK(RunAuvform("", dir).exit_code == 2);
  const auto seed = RunAuvform("simulate --seed -4 '" + kOpenLoop + "' --out '" + (dir / "s") + "'", dir);
  CHECK(seed.exit_code == 2);
  CHECK(seed.err == "auvform: error: --seed: value '-4' — expected an integer >= 0\n");
  CHECK_FALSE(std::filesystem::exists(dir / "s"));
  CHECK(RunAuvform("--help", dir).exit_code == 0);
  // An unknown command is named, with the nearest real one and the list.
  const auto unknown = RunAuvform("frobnicate", dir);
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.err, Catch::StartsWith("auvform: error: unknown command 'frobnicate' (the commands: "));
  CHECK_THAT(unknown.err, Catch::Contains("check-certificate"));
  const auto typo = RunAuvform("simulat '" + kOpenLoop + "'", dir);
  CHECK(typo.exit_code == 2);
  CHECK_THAT(typo.err, Catch::StartsWith("auvform: error: unknown command 'simulat'; did you mean 'simulate'?"));
  CHECK_THAT(RunAuvform("verfy", dir).err, Catch::Contains("did you mean 'verify'?"));
  CHECK_THAT(RunAuvform("", dir).err, Catch::Contains("A subcommand is required"));
  const auto abl = RunAuvform("simulate --ablation '" + kOpenLoop + "' --out '" + (dir / "o") + "'", dir);
  CHECK(abl.exit_code == 2);
  CHECK(abl.err.find("--ablation needs a formation scenario") != std::string::npos);
}

TEST_CASE("simulate writes trajectory.csv and summary.json atomically", "[cli]") {
  TempDir dir;
  const std::string out = dir / "a/b";
  const auto r = RunAuvform("simulate '" + kOpenLoop + "' --seed 9 --out '" + out + "'", dir);
  REQUIRE(r.exit_code == 0);
  CHECK(test::ListDir(out) == std::vector<std::string>{"summary.json", "trajectory.csv"});
  const auto lines = test::Lines(test::ReadText(out + "/trajectory.csv"));
  REQUIRE(lines.size() == 602);  // header + t = 0, 0.1, …, 60
  CHECK(lines[0].rfind("t[s],auv0.x[m],auv0.y[m],auv0.z[m],auv0.theta[rad],auv0.psi[rad],"
                       "auv0.u[m/s],", 0) == 0);
  CHECK(lines[0].find("auv0.tau_c_u[N],auv0.tau_c_q[N*m],auv0.tau_c_r[N*m],auv0.tau_s_u[N]") !=
        std::string::npos);
  CHECK(lines[1].rfind("0,", 0) == 0);
  CHECK(lines.back().rfind("60,", 0) == 0);
  const auto s = ReadJson(out + "/summary.json");
  CHECK(s["status"] == "ok");
  CHECK(s["partial"] == false);
  CHECK(s["seed"] == 9);
  CHECK(s["scenario"] == "open_loop_step");
  CHECK(s["scenario_hash"].get<std::string>().size() == 64);
  CHECK(s["integrator"]["steps"] == 6000);
  CHECK(s["integrator"]["method"] == "rk4");
  CHECK(s["wall_time"].get<double>() >= 0.0);
  CHECK(s["vehicles"][0]["peak_tau"]["u"] == 100.0);
  CHECK(s["vehicles"][0]["peak_tau"]["r"] == 5.0);
  CHECK(s["units"]["peak_tau"]["q"] == "N*m");
}

TEST_CASE("an unwritable output directory is one clear error", "[cli]") {
  TempDir dir;
  test::WriteText(dir / "file", "x");
  const auto r = RunAuvform("simulate '" + kOpenLoop + "' --out '" + (dir / "file/sub") + "'", dir);
  CHECK(r.exit_code == 1);
  CHECK(r.err == "auvform: error: cannot create output directory '" + (dir / "file/sub") +
                     "': Not a directory\n");
}

TEST_CASE("a failed run exits 3 and writes the partial trajectory", "[cli]") {
  TempDir dir;
  test::WriteText(dir / "pitch.yaml",
                  "name: pitch\ncontroller: open_loop\ntheta_max: 0.3\n"
                  "integrator: {dt: 0.01, t_final: 60}\nvehicles:\n"
                  "  - initial: {position: [0, 0, 0]}\n"
                  "    open_loop: {tau_q: {type: constant, value: 100}}\n");
  const auto r = RunAuvform("simulate '" + (dir / "pitch.yaml") + "' --out '" + (dir / "o") + "'", dir);
  CHECK(r.exit_code == 3);
  CHECK(r.err.find("theta_max = 0.3") != std::string::npos);
  const auto s = ReadJson(dir / "o/summary.json");
  CHECK(s["status"] == "failed");
  CHECK(s["partial"] == true);
  CHECK(s["error"].get<std::string>().find("vehicle 0 (auv0)") != std::string::npos);
  const double t_end = s["integrator"]["t_end"];
  CHECK(t_end > 0.0);
  CHECK(t_end < 60.0);
  const auto lines = test::Lines(test::ReadText(dir / "o/trajectory.csv"));
  CHECK(lines.size() > 2);
  CHECK(std::strtod(lines.back().c_str(), nullptr) <= t_end);
  CHECK(test::ListDir(dir / "o") == std::vector<std::string>{"summary.json", "trajectory.csv"});
}

TEST_CASE("simulate without a scenario runs the built-in default from any directory", "[cli]") {
  TempDir dir;
  const auto r = RunAuvform("simulate --out sim", dir, dir.path());
  REQUIRE(r.exit_code == 0);
  const auto s = ReadJson(dir / "sim/summary.json");
  CHECK(s["scenario"] == "paper_default");
  CHECK(s["scenario_file"] == "built-in:paper_default.yaml");
  CHECK(s["vehicles"].size() == 4);
  CHECK(s["vehicles"][1]["name"] == "follower1");
  CHECK(s["vehicles"][1].contains("late_error_max"));
  CHECK(s["vehicles"][1].contains("settle_time"));
  const std::string header = test::Lines(test::ReadText(dir / "sim/trajectory.csv"))[0];
  for (const char* col : {"leader.zeta_x[m]", "follower3.zeta_d_z[m]", "follower1.e_y[m]",
                          "leader.rfilt_x[m/s]", "leader.W_norm[-]", "leader.V_norm[-]",
                          "leader.rho_hat[N]", "follower2.sat_q[0/1]"}) {
    CHECK(header.find(col) != std::string::npos);
  }
}

TEST_CASE("simulate --ablation writes ablation.json with three variants", "[cli]") {
  TempDir dir;
  // 20 s instead of 400 s; sections of other commands (adversary: its horizon needs the
  // full run) are dropped.
  std::string text = test::ReadText(kPaperDefault);
  text.replace(text.find("t_final: 400"), 12, "t_final: 20 ");
  std::string kept;
  bool skipping = false;
  for (const std::string& line : test::Lines(text)) {
    if (!line.empty() && std::isalpha(static_cast<unsigned char>(line[0]))) {
      skipping = line.rfind("adversary:", 0) == 0;
    }
    if (!skipping) kept += line + "\n";
  }
  text = kept;
  test::WriteText(dir / "short.yaml", text);
  const auto r = RunAuvform("simulate --ablation '" + (dir / "short.yaml") + "' --out '" +
                                (dir / "abl") + "'", dir);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("nn_robust_off") != std::string::npos);
  const auto a = ReadJson(dir / "abl/ablation.json");
  REQUIRE(a["variants"].size() == 3);
  CHECK(a["variants"][0]["name"] == "full");
  CHECK(a["variants"][1]["name"] == "nn_off");
  CHECK(a["variants"][2]["name"] == "nn_robust_off");
  CHECK(a["variants"][1]["vehicles"].size() == 4);
  CHECK(test::ListDir(dir / "abl") == std::vector<std::string>{"ablation.json"});
}

}  // namespace cli_test_file
}  // namespace auvform
