/// @file
/// The campaign part of the report format (reports/report_campaign.hpp) on a campaign.json
/// written here: the histogram bars come from its bins, one bar for equal samples, the
/// torque limits are drawn, the verdict counts and failures are tabled, names are escaped,
/// and a campaign without a finite value has nothing to draw.

#include <catch2/catch.hpp>

#include <cstdlib>

#include "report_test_support.hpp"
#include "reports/report_campaign.hpp"

namespace auvform::report_test {
namespace campaign_section_test_file {

nlohmann::json Summary(double lo, double width, std::vector<int> counts, double max, const char* unit) {
  int n = 0;
  for (int c : counts) n += c;
  return {{"unit", unit}, {"count", n}, {"min", lo}, {"median", lo}, {"p95", max}, {"max", max}, {"mean", lo},
          {"histogram", {{"lo", lo}, {"bin_width", width}, {"counts", counts}}}};
}

nlohmann::json CampaignJson() {
  return {{"campaign", "demo<&>"}, {"campaign_file", "demo.yaml"}, {"campaign_sha256", "ab12"},
          {"scenario", "paper_default"}, {"scenario_sha256", "cd34"}, {"samples", 5}, {"seed", 3}, {"shard", "0/1"},
          {"analyses", {"simulate", "lyapunov"}}, {"partial", false},
          {"vary", {{{"field", "initial.x"}, {"distribution", "uniform [-1, 1]"}, {"unit", "m"}, {"shared", false}, {"vehicles", 4}}}},
          {"counts", {{"samples", 5}, {"ok", 4}, {"failed", 1}}},
          {"late_error", Summary(0.1, 0.05, {1, 0, 3}, 0.25, "m")},
          {"peak_tau_u", Summary(310, 5, {2, 2}, 320, "N")},
          {"peak_tau_q", Summary(70, 1.0, {4, 0}, 70, "N*m")},  // all equal
          {"peak_tau_r", Summary(140, 2, {1, 3}, 144, "N*m")},
          {"saturated_time", Summary(0, 0.5, {2, 2}, 1, "s")},
          {"torque_limits", {{"tau_u", 300}, {"tau_q", 150}, {"tau_r", 150}}},
          {"verdict_counts", {{"lyapunov.A0", {{"NOT REFUTED", 3}, {"REFUTED", 1}}}}},
          {"worst_late_error", {{{"k", 2}, {"late_error_m", 0.25}, {"rerun", "./auvform campaign demo.yaml --sample 2 --out out/sample-2"}}}},
          {"failures", {{{"k", 4}, {"error", "pitch guard: |theta| > 1.4 rad at t = 3 s"}, {"rerun", "./auvform campaign demo.yaml --sample 4"}}}},
          {"timing", {{"wall_seconds", 2.0}, {"ranks", 2}, {"samples_per_second", 2.5}}}};
}

/// The campaign.json above as the report reads it.
campaign::CampaignSummary Campaign() { return campaign::CampaignSummary::FromJson(CampaignJson()); }

std::string DataOf(const report::Figure& f, const std::string& name) {
  for (const auto& d : f.data_files) {
    if (d.first == name) return d.second;
  }
  FAIL("no data file " << name);
  return "";
}

}  // namespace campaign_section_test_file

using namespace campaign_section_test_file;  // NOLINT(build/namespaces)

TEST_CASE("campaign histograms: bars from the bins, one bar for equal samples, limits drawn", "[reports][campaign]") {
  const std::vector<report::Figure> figures = report::MakeCampaignFigures(Campaign());
  REQUIRE(figures.size() == 3);
  CHECK(figures[0].id == "campaign-late-error");
  // Bin centres lo + (i + 1/2) w with their counts.
  const std::string late = DataOf(figures[0], "campaign-late-error.dat");
  CHECK(late.find("\n0.125 1 0.05") != std::string::npos);
  CHECK(late.find("\n0.225 3 0.05") != std::string::npos);
  const report::Figure& torque = figures[1];
  CHECK(torque.id == "campaign-peak-torque");
  // Equal samples: one bar holding all four.
  CHECK(DataOf(torque, "campaign-peak-tau-q.dat").find("\n70 4 ") != std::string::npos);
  CHECK(torque.script.find("limit 300 N") != std::string::npos);
  CHECK(torque.script.find("limit 150 N·m") != std::string::npos);
  // The x range reaches the limit even when every sample is above it.
  CHECK(torque.script.find("set xrange [29") != std::string::npos);
  nlohmann::json empty = CampaignJson();
  empty["late_error"] = {{"unit", "m"}, {"count", 0}};
  CHECK_THROWS_WITH(report::MakeCampaignFigures(campaign::CampaignSummary::FromJson(empty)), Catch::Matchers::Contains("no sample with a finite late error"));
}

TEST_CASE("campaign tables: summaries with units, verdict counts, worst samples, failures, throughput",
          "[reports][campaign]") {
  const std::string h = report::CampaignTablesHtml(Campaign());
  CHECK(h.find("demo&lt;&amp;&gt;") != std::string::npos);
  CHECK(h.find("demo<&>") == std::string::npos);
  CHECK(h.find("5 samples (4 ok, 1 failed)") != std::string::npos);
  CHECK(h.find("<td class=\"num\">0.25 m</td>") != std::string::npos);
  CHECK(h.find("<code>lyapunov.A0</code> (sampled)</td><td class=\"num\">0</td><td class=\"num\">1</td><td "
               "class=\"num\">3</td>") != std::string::npos);  // PROVED 0, REFUTED 1, NOT REFUTED 3: a sampled check
  CHECK(h.find("--sample 2 --out out/sample-2") != std::string::npos);
  CHECK(h.find("pitch guard: |theta| &gt; 1.4 rad") != std::string::npos);
  CHECK(h.find("2.5 samples/s") != std::string::npos);
}

TEST_CASE("report --campaign with no campaign.json there, another file or a torn one, is one clear error", "[reports][campaign][cli]") {
  TempDir root;
  const CommandResult none = RunShell("'" + Binary() + "' report --campaign '" + root / "nothing" + "' --out '" +
                                      root / "report" + "'");
  CHECK(none.exit_code == 2);
  CHECK(none.err.find("nothing/campaign.json") != std::string::npos);
  CHECK(none.err.find("auvform campaign FILE --out") != std::string::npos);
  const std::string other = root / "other";
  REQUIRE(std::system(("mkdir -p '" + other + "' && echo '{\"objective\": 1}' > '" + other + "/campaign.json'").c_str()) == 0);
  const CommandResult wrong = RunShell("'" + Binary() + "' report --campaign '" + other + "' --out '" + root / "report" + "'");
  CHECK(wrong.exit_code == 2);
  CHECK(wrong.err.find("not a campaign.json of `auvform campaign` (no \"campaign_sha256\")") != std::string::npos);
  // A campaign.json with the key but not the rest: refused with the first key it lacks.
  const std::string torn = root / "torn";
  REQUIRE(std::system(("mkdir -p '" + torn + "' && echo '{\"campaign_sha256\": \"ab\", \"campaign\": 3}' > '" + torn +
                       "/campaign.json'").c_str()) == 0);
  const CommandResult partial = RunShell("'" + Binary() + "' report --campaign '" + torn + "' --out '" + root / "report" + "'");
  CHECK(partial.exit_code == 2);
  CHECK(partial.err.find(torn + "/campaign.json: \"campaign\" should be a string, not 3") != std::string::npos);
}

}  // namespace auvform::report_test
