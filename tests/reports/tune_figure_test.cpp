/// @file
/// The certified-tuning part of the report (reports/figures_tune.hpp): the Pareto figure's
/// data and placement, the table of a tune.json, and `report --tune` with a bad directory.

#include <catch2/catch.hpp>

#include "report_test_support.hpp"
#include "reports/figures_tune.hpp"

namespace auvform::report_test {
namespace tune_figure_test_file {

using report::MakeParetoFigure;
using report::TuneTableHtml;

const char* const kSweep = R"({
    "objective": "certified", "scenario": "demo",
    "verify": {"certified_e_inf_m": 0.1, "obligations": [
      {"id": "O3.joint_q", "verdict": "PROVED", "verdict_text": "PROVED"},
      {"id": "O4.ultimate_bound", "verdict": "PROVED", "verdict_text": "PROVED given A_NN, A0"}]},
    "simulate": {"late_error_max_m": 0.5, "w_star_within_W_M": false, "rho_needed_within_rho_M": true},
    "adversary": {"run": true, "J_star_m2": 2.5},
    "goal": {"met": false}, "wall_seconds": 12.5,
    "sweep": {"evaluated": [{"e_inf_m": 0.1, "late_error_m": 0.5}, {"e_inf_m": 0.4, "late_error_m": 0.2}],
              "front": [{"certified_e_inf_m": 0.1, "late_error_m": 0.5}, {"certified_e_inf_m": 0.4, "late_error_m": 0.2}],
              "optima": [{"weight": 1, "point": {"certified_e_inf_m": 0.1, "late_error_m": 0.5}},
                         {"weight": 0.5, "point": {"certified_e_inf_m": 0.4, "late_error_m": 0.2}},
                         {"weight": 0, "point": {"certified_e_inf_m": 0.4, "late_error_m": 0.2}}],
              "marks": [{"label": "paper_default", "e_inf_m": null, "late_error_m": 0.2}]}})";

}  // namespace tune_figure_test_file

using namespace tune_figure_test_file;  // NOLINT(build/namespaces)

TEST_CASE("the Pareto figure puts a scenario without a certified e_inf at the right edge", "[reports][tuning]") {
  const nlohmann::json j = nlohmann::json::parse(kSweep);
  const report::Figure f = MakeParetoFigure(j);
  CHECK(f.id == "pareto");
  std::string marks;
  for (const auto& d : f.data_files) {
    if (d.first == "pareto-marks.dat") marks = d.second;
  }
  // x_hi = 1 (the goal box) > 0.4: the edge is 3 m.
  CHECK(marks.find("\n3 0.2") != std::string::npos);
  CHECK(f.script.find("no certified e_∞") != std::string::npos);
  // Weightings with one optimum share a label; the others have their own.
  CHECK(f.script.find("'w = 0.5, 0'") != std::string::npos);
  CHECK(f.script.find("'w = 1'") != std::string::npos);
  CHECK_THROWS_AS(MakeParetoFigure(nlohmann::json::parse(R"({"objective": "certified"})")),
                  std::invalid_argument);
}

TEST_CASE("the tuning table shows the re-verified numbers, the verdicts and the goal", "[reports][tuning]") {
  const std::string h = TuneTableHtml(nlohmann::json::parse(kSweep));
  CHECK(h.find("tuned (certified)") != std::string::npos);
  CHECK(h.find("PROVED given A_NN, A0") != std::string::npos);
  CHECK(h.find("0.1 m") != std::string::npos);
  CHECK(h.find("2.5 m²") != std::string::npos);
  CHECK(h.find("paper_default") != std::string::npos);
  CHECK(h.find("<strong>not met</strong>") != std::string::npos);
  CHECK(h.find("W* above W<sub>M</sub>") != std::string::npos);
}

TEST_CASE("report --tune with no tune.json there is one clear error", "[reports][tuning][cli]") {
  TempDir root;
  const CommandResult r = RunShell("'" + Binary() + "' report --tune '" + root / "nothing" + "' --out '" +
                                   root / "report" + "'");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("nothing/tune.json") != std::string::npos);
  CHECK(r.err.find("auvform tune --sweep") != std::string::npos);
}

}  // namespace auvform::report_test
