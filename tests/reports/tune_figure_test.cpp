/// @file
/// The certified-tuning part of the report (reports/figures_tune.hpp): the Pareto figure's
/// data and placement, the table of a tune.json, and `report --tune` with a bad directory.

#include <catch2/catch.hpp>

#include "report_test_support.hpp"
#include "reports/figures_tune.hpp"
#include "tests/tuning/tune_report_sample.hpp"

namespace auvform::report_test {
namespace tune_figure_test_file {

using report::MakeParetoFigure;
using report::TuneTableHtml;

/// The typed sample with no sweep: what `tune` without --sweep writes.
tuning::TuneReport WithoutSweep() {
  tuning::TuneReport r = test::SampleTuneReport();
  r.searched->sweep.reset();
  return r;
}

}  // namespace tune_figure_test_file

using namespace tune_figure_test_file;  // NOLINT(build/namespaces)

TEST_CASE("the Pareto figure puts a scenario without a certified e_inf at the right edge", "[reports][tuning]") {
  const report::Figure f = MakeParetoFigure(test::SampleTuneReport());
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
  CHECK_THROWS_AS(MakeParetoFigure(WithoutSweep()), std::invalid_argument);
  // The goal box is tuning::kTuneGoal's.
  CHECK(f.script.find("rect from graph 0, graph 0 to 1, 0.3 behind") != std::string::npos);
  CHECK(f.script.find("goal: e_∞ ≤ 1 m, late ≤ 0.3 m") != std::string::npos);
}

TEST_CASE("the tuning table shows the re-verified numbers, the verdicts and the goal", "[reports][tuning]") {
  const std::string h = TuneTableHtml(test::SampleTuneReport());
  CHECK(h.find("tuned (certified)") != std::string::npos);
  CHECK(h.find("PROVED given A_NN, A0") != std::string::npos);
  CHECK(h.find("0.1 m") != std::string::npos);
  CHECK(h.find("2.5 m²") != std::string::npos);
  CHECK(h.find("paper_default") != std::string::npos);
  CHECK(h.find("<strong>not met</strong>") != std::string::npos);
  CHECK(h.find("W* above W<sub>M</sub>") != std::string::npos);
  CHECK(h.find("ρ needed within ρ<sub>M</sub>") != std::string::npos);
  CHECK(h.find("Goal (certified e<sub>∞</sub> ≤ 1 m, late error ≤ 0.3 m,") != std::string::npos);
  CHECK(h.find("12.5 s") != std::string::npos);
  // Without a tuned configuration: no numbers, the goal not met.
  tuning::TuneReport none = test::SampleTuneReport();
  none.tuned.reset();
  const std::string n = TuneTableHtml(none);
  CHECK(n.find("<td>tuned (certified)</td><td>none</td><td>none</td>") != std::string::npos);
  CHECK(n.find("<strong>not met</strong>") != std::string::npos);
}

TEST_CASE("report --tune with no tune.json there is one clear error", "[reports][tuning][cli]") {
  TempDir root;
  const CommandResult r = RunShell("'" + Binary() + "' report --tune '" + root / "nothing" + "' --out '" +
                                   root / "report" + "'");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("nothing/tune.json") != std::string::npos);
  CHECK(r.err.find("auvform tune --sweep") != std::string::npos);
}

TEST_CASE("report --tune with a tune.json that lacks a key names the key", "[reports][tuning][cli]") {
  TempDir root;
  nlohmann::ordered_json j = test::SampleTuneReport().ToJson();
  j.at("sweep").erase("front");
  std::filesystem::create_directories(root / "t");
  std::ofstream(root / "t/tune.json") << j.dump(2) << "\n";
  const CommandResult r = RunShell("'" + Binary() + "' report --tune '" + root / "t" + "' --out '" +
                                   root / "report" + "'");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("t/tune.json: missing key \"sweep.front\"") != std::string::npos);
}

}  // namespace auvform::report_test
