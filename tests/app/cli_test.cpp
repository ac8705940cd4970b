// The auvform binary end to end: exit codes, one-line errors, nothing written on a bad
// scenario, output files and their headers, partial outputs of a failed run.
#include <nlohmann/json.hpp>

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
