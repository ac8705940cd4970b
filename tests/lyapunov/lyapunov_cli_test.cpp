// `auvform lyapunov [SCENARIO] [--out DIR]`: the files, the JSON keys README.md
// documents, and the shipped scenarios/semi_global.yaml satisfying the semi-global condition.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>

#include "scenario/scenario.hpp"
#include "tests/common/cli_support.hpp"

namespace auvform {
namespace lyapunov_cli_test_file {

using Json = nlohmann::json;

/// A copy of a shipped scenario with t_final replaced (to keep the test short) and its
/// optional top-level `adversary:` block dropped (its horizon must fit in t_final).
std::string Shortened(const std::string& relative, const std::string& t_final) {
  std::string text = test::ReadText(test::SourcePath(relative));
  const std::string key = "t_final: 400";
  const auto at = text.find(key);
  REQUIRE(at != std::string::npos);
  text.replace(at, key.size(), "t_final: " + t_final);
  const auto block = text.find("\nadversary:");
  if (block != std::string::npos) {
    std::size_t end = block + 1;
    do {  // up to the next top-level key
      end = text.find('\n', end);
      if (end == std::string::npos) break;
      ++end;
    } while (end < text.size() && (text[end] == ' ' || text[end] == '#' || text[end] == '\n'));
    text.erase(block + 1, end == std::string::npos ? std::string::npos : end - block - 1);
  }
  return text;
}

TEST_CASE("lyapunov writes lyapunov.csv and lyapunov.json with the per-vehicle verdicts", "[cli]") {
  const test::TempDir dir;
  test::WriteText(dir / "short.yaml", Shortened("scenarios/paper_default.yaml", "6"));
  const test::CommandResult r =
      test::RunAuvform("lyapunov '" + (dir / "short.yaml") + "' --out '" + (dir / "out") + "'", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(test::ListDir(dir / "out") == std::vector<std::string>{"lyapunov.csv", "lyapunov.json"});
  const Json j = Json::parse(test::ReadText(dir / "out/lyapunov.json"));
  CHECK(j["status"] == "ok");
  REQUIRE(j["vehicles"].size() == 4);
  for (const Json& v : j["vehicles"]) {
    for (const char* key : {"F_residual_max", "dVdt_residual_max", "envelope", "semi_global", "r_inf",
                            "e_inf", "late_error_max", "tightness_ratio", "A0", "saturation",
                            "assumptions"}) {
      CHECK(v.contains(key));
    }
    CHECK(v["semi_global"]["verdict"] == "INCONCLUSIVE");  // c = 304.5 ≥ 16 at the §8 gains
    CHECK(v["envelope"]["verdict"] == "INCONCLUSIVE");
    CHECK(v["F_check"]["verdict"] == "NOT REFUTED");
    CHECK(v["dVdt_check"]["verdict"] == "NOT REFUTED");
    CHECK(v["assumptions"]["label"] == "sampled");
    // The sampled measurements speak the verdict words, never "held" / "did not hold".
    for (const Json* m : {&v["A0"], &v["assumptions"]["rho"], &v["assumptions"]["Omega_bar"]}) {
      CHECK(((*m)["verdict"] == "NOT REFUTED" || (*m)["verdict"] == "REFUTED"));
    }
  }
  // The terminal table: the INCONCLUSIVE columns, then each one's reason (c >= min lambda min k_p).
  CHECK(r.out.find("INCONCLUSIVE") != std::string::npos);
  CHECK(r.out.find("semi_global and envelope INCONCLUSIVE (leader, follower1, follower2, follower3): c = 304.526 >= "
                   "min lambda * min k_p = 16") != std::string::npos);
  // The fleet's line, in the words a campaign counts (lyapunov.envelope INCONCLUSIVE, not NOT REFUTED).
  CHECK(r.out.find("fleet: envelope INCONCLUSIVE, A0 ") != std::string::npos);
  CHECK(r.out.find("A_NN REFUTED (sampled)") != std::string::npos);  // ||W*||_F far above W_M = 200
  // ... but W_M sqrt(11) = 663 N covers every sampled ||F_free||: the budget test does not refute.
  CHECK(r.out.find("budget REFUTED by the run") == std::string::npos);
  for (const Json& v : j["vehicles"]) CHECK(v["assumptions"]["budget_test"]["verdict"] == "NOT REFUTED");
  const auto lines = test::Lines(test::ReadText(dir / "out/lyapunov.csv"));
  CHECK(lines.size() == 1 + 61);
}

TEST_CASE("the run refutes A_NN with A_rho's budget for a tuner's small W_M and large lambda", "[cli]") {
  const test::TempDir dir;
  std::string text = Shortened("scenarios/paper_default.yaml", "3");
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"    w_max: 200 ", "    w_max: 4.4e-5 "},
                                 {"    rho_max: 60 ", "    rho_max: 36.36 "},
                                 {"    lambda: 0.4 ", "    lambda: 10 "}}) {
    text = test::ReplaceFirst(text, from, to);
  }
  test::WriteText(dir / "tuned.yaml", text);
  const test::CommandResult r =
      test::RunAuvform("lyapunov '" + (dir / "tuned.yaml") + "' --out '" + (dir / "out") + "'", dir);
  INFO(r.out << r.err);
  // These gains also leave the attitude envelope (A0 is false for them): the run stops at
  // theta_max, exit 3, and what it measured up to there is written and speaks.
  CHECK(r.exit_code == 3);
  CHECK(r.err.find("reached theta_max") != std::string::npos);
  CHECK(r.out.find("A_NN with A_rho's budget REFUTED by the run for every W with ||W||_F <= W_M (sampled): at t = ") !=
        std::string::npos);
  const Json j = Json::parse(test::ReadText(dir / "out/lyapunov.json"));
  int refuting = 0;
  for (const Json& v : j["vehicles"]) {
    const Json& b = v["assumptions"]["budget_test"];
    if (b["verdict"] != "REFUTED") continue;
    ++refuting;
    CHECK(b["free_force_norm"].get<double>() > b["nn_cover"].get<double>() + b["rho_M"].get<double>());
    CHECK(b["excess"].get<double>() > 100.0);  // lambda = 10 puts M Lambda s'(e) e_dot in F
  }
  CHECK(refuting >= 1);
}

TEST_CASE("scenarios/semi_global.yaml satisfies the semi-global condition", "[cli]") {
  const test::TempDir dir;
  test::WriteText(dir / "short.yaml", Shortened("scenarios/semi_global.yaml", "5"));
  const test::CommandResult r =
      test::RunAuvform("lyapunov '" + (dir / "short.yaml") + "' --out '" + (dir / "out") + "'", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const Json j = Json::parse(test::ReadText(dir / "out/lyapunov.json"));
  // The condition is checked in floating point: NOT REFUTED, never PROVED (its rigorous
  // form is verify's O4), in the JSON and in the terminal table.
  CHECK(r.out.find("NOT REFUTED (floating point)") != std::string::npos);
  CHECK(r.out.find("PROVED") == std::string::npos);
  CHECK(r.out.find("NOT REFUTED (sampled)") != std::string::npos);  // the envelope
  CHECK(j.dump().find("\"PROVED\"") == std::string::npos);
  for (const Json& v : j["vehicles"]) {
    const Json& sg = v["semi_global"];
    CHECK(sg["verdict"] == "NOT REFUTED");
    CHECK(sg["c"].get<double>() < sg["threshold"].get<double>());
    CHECK(v["r_inf"].is_number());
    CHECK(v["envelope"]["verdict"] != "INCONCLUSIVE");
  }
}

TEST_CASE("lyapunov rejects an open-loop scenario with exit 2", "[cli]") {
  const test::TempDir dir;
  const test::CommandResult r = test::RunAuvform(
      "lyapunov '" + test::SourcePath("scenarios/open_loop_step.yaml") + "' --out '" + (dir / "out") + "'",
      dir);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("formation scenario") != std::string::npos);
}

}  // namespace lyapunov_cli_test_file
}  // namespace auvform
