/// @file
/// The typed campaign results (campaign/campaign_results.hpp) and the budgeted adversary's
/// (run/budgeted_adversary.hpp): FromJson(ToJson(x)) == x; the files an earlier build
/// wrote (tests/campaign/data: `auvform campaign data/tiny_adv.yaml` and `data/tiny.yaml`,
/// written before the results were typed) read back and write out byte for byte; a
/// campaign.json missing a key or holding the wrong type is refused with the key's name.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "campaign/campaign.hpp"
#include "campaign/campaign_results.hpp"
#include "run/budgeted_adversary.hpp"
#include "tests/common/cli_support.hpp"

namespace auvform {
namespace campaign {
namespace campaign_results_test_file {

using Catch::Matchers::Contains;
using nlohmann::json;

const std::string kData = AUVFORM_CAMPAIGN_TEST_DATA;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    out.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

std::string RejectionOf(const json& j) {
  try {
    CampaignSummary::FromJson(j);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

SampleResult ASample() {
  SampleResult r;
  r.k = 7;
  r.ok = true;
  r.values = {0.25, kNaN, -1.5};
  r.late_error = 0.125;
  r.peak_tau[0] = 310.5;
  r.peak_tau[1] = kNaN;
  r.peak_tau[2] = 140.0;
  r.saturated_time = 1.75;
  r.verdicts[check::LyapunovA0()] = Verdict::kNotRefuted;
  r.verdicts[check::LyapunovARho()] = Verdict::kRefuted;
  r.verdicts[check::Verify("O3.tau_u/leader")] = Verdict::kProved;
  r.verdicts[check::Verify("O2.detJ/follower1,follower2")] = Verdict::kInconclusive;
  r.verdicts[check::AdversaryO6()] = Verdict::kNotRefuted;
  r.j_star = 0.1968418014325319;
  r.adversary_status = optim::Status::kWallTimeExceeded;
  r.seconds = 3.25;
  return r;
}

}  // namespace campaign_results_test_file

using namespace campaign_results_test_file;  // NOLINT(build/namespaces)

TEST_CASE("a verdict id is its source and its name: lyapunov.A0, verify.ID, adversary.O6", "[campaign][results]") {
  CHECK(check::LyapunovANN().Text() == "lyapunov.A_NN");
  CHECK(check::Verify("O1.sector_e/leader").Text() == "verify.O1.sector_e/leader");
  CHECK(check::AdversaryO6().Text() == "adversary.O6");
  for (const CheckId& id : {check::LyapunovEnvelope(), check::Verify("O7.core/a,b"), check::AdversaryO6()}) {
    CHECK(CheckId::Parse(id.Text()) == id);
  }
  CHECK(CheckId::Parse("verify.O3.u").name == "O3.u");  // split at the first dot
  CHECK_THROWS_WITH(CheckId::Parse("simulate.x"), Contains("not a verdict id 'simulate.x'"));
  CHECK_THROWS_WITH(CheckId::Parse("lyapunov."), Contains("not a verdict id"));
  // Ordered by text, as samples.csv's columns and campaign.json's verdict_counts list them.
  CHECK(check::AdversaryO6() < check::LyapunovA0());
  CHECK(check::LyapunovA0() < check::LyapunovANN());
}

TEST_CASE("every Ipopt status name reads back as its status", "[campaign][results]") {
  for (int code : {0, 1, 2, 3, 4, 5, 6, -1, -2, -3, -4, -10, -11, -12, -13, -100, -101, -102, -199, -1000}) {
    const auto s = static_cast<optim::Status>(code);
    INFO(optim::StatusName(s));
    CHECK(optim::StatusFromName(optim::StatusName(s)) == s);
  }
  CHECK_FALSE(optim::StatusFromName("Solve_succeeded").has_value());
  CHECK_FALSE(optim::StatusFromName("").has_value());
}

TEST_CASE("a sample result survives its JSON line, NaN as null, the verdicts as their words", "[campaign][results]") {
  const SampleResult r = ASample();
  const json j = r.ToJson();
  CHECK(SampleResult::FromJson(j) == r);
  CHECK(j.at("adversary_ipopt_status") == "Wall_Time_Exceeded");
  CHECK(j.at("verdicts").at("lyapunov.A0") == "NOT REFUTED");
  CHECK(j.at("verdicts").at("verify.O2.detJ/follower1,follower2") == "INCONCLUSIVE");
  CHECK(j.at("values").at(1).is_null());
  CHECK(j.at("error").is_null());
  SampleResult failed = r;
  failed.ok = false;
  failed.error = "pitch guard: |theta| > 1.4 rad";
  failed.adversary_status.reset();
  failed.verdicts.clear();
  const json f = failed.ToJson();
  CHECK(f.at("adversary_ipopt_status").is_null());
  CHECK(f.at("verdicts") == json::object());
  CHECK(SampleResult::FromJson(f) == failed);
  CHECK_FALSE(SampleResult::FromJson(f) == r);
  // A line of a log without the status (an earlier version) reads as "not run".
  json old = j;
  old.erase("adversary_ipopt_status");
  CHECK_FALSE(SampleResult::FromJson(old).adversary_status.has_value());
  // A word that is no verdict, or a status Ipopt does not have, is refused by name.
  json bad = j;
  bad["verdicts"]["lyapunov.A0"] = "HELD";
  CHECK_THROWS_WITH(SampleResult::FromJson(bad), Contains("\"verdicts.lyapunov.A0\" should be a verdict"));
  bad = j;
  bad["adversary_ipopt_status"] = "Wall_Time";
  CHECK_THROWS_WITH(SampleResult::FromJson(bad), Contains("\"adversary_ipopt_status\" should be an Ipopt status name"));
  bad = j;
  bad.erase("k");
  CHECK_THROWS_WITH(SampleResult::FromJson(bad), Contains("\"k\" is missing"));
}

TEST_CASE("samples.jsonl lines of an earlier build read back and write out byte for byte", "[campaign][results]") {
  std::vector<std::string> lines = Lines(test::ReadText(kData + "/adversary_samples.jsonl"));
  REQUIRE(lines.size() == 3);
  lines.push_back(Lines(test::ReadText(kData + "/failed_sample.jsonl")).at(0));
  for (const std::string& line : lines) {
    const SampleResult r = SampleResult::FromJson(json::parse(line));
    CHECK(r.ToJson().dump() == line);
  }
  const SampleResult adv = SampleResult::FromJson(json::parse(lines[0]));
  CHECK(adv.adversary_status == optim::Status::kMaximumIterationsExceeded);
  CHECK(adv.verdicts.at(check::AdversaryO6()) == Verdict::kInconclusive);
  CHECK(adv.verdicts.at(check::LyapunovA0()) == Verdict::kNotRefuted);
  const SampleResult failed = SampleResult::FromJson(json::parse(lines[3]));
  CHECK_FALSE(failed.ok);
  CHECK_FALSE(failed.adversary_status.has_value());
}

TEST_CASE("campaign.json of an earlier build reads back and writes out byte for byte", "[campaign][results]") {
  for (const char* name : {"adversary_campaign.json", "failed_campaign.json"}) {
    INFO(name);
    const std::string text = test::ReadText(kData + "/" + name);
    const CampaignSummary s = CampaignSummary::FromJson(json::parse(text));
    CHECK(s.ToJson().dump(2) + "\n" == text);
    CHECK(CampaignSummary::FromJson(s.ToJson()) == s);
  }
  const CampaignSummary adv = CampaignSummary::FromJson(json::parse(test::ReadText(kData + "/adversary_campaign.json")));
  CHECK(adv.manifest.campaign == "tiny_compare_adv");
  CHECK(adv.counts.samples == 3);
  REQUIRE(adv.adversary_search.has_value());
  CHECK(adv.adversary_search->iterations_per_sample == 2);
  CHECK(adv.verdict_counts.at(check::AdversaryO6()).at(Verdict::kInconclusive) == 3);
  const CampaignSummary failed = CampaignSummary::FromJson(json::parse(test::ReadText(kData + "/failed_campaign.json")));
  CHECK(failed.failures.size() == 3);
  REQUIRE(failed.j_star.has_value());
  CHECK(failed.j_star->count == 0);
}

TEST_CASE("a campaign summary survives its JSON: optional parts, NaN limits, empty lists", "[campaign][results]") {
  CampaignSummary s;
  s.manifest = {"demo", "demo.yaml", "abc", "paper_default", "def", 4, 18446744073709551557ull, "1/2"};
  s.analyses = {Analysis::kSimulate, Analysis::kVerify};
  s.vary = {{"initial.x", "uniform [-1, 1]", "m", false, 4}, {"disturbance.u.phase", "choice {0, 3}", "rad", true, 4}};
  s.partial = true;
  s.counts = {4, 3, 1};
  s.late_error = {"m", 3, 0.1, 0.2, 0.29, 0.3, 0.2, {0.1, 0.01, {1, 0, 2}}};
  s.peak_tau_u = {"N", 0, 0, 0, 0, 0, 0, {}};
  s.peak_tau_q = s.peak_tau_r = s.saturated_time = s.late_error;
  s.torque_limits = TorqueLimits{300.0, kNaN, 150.0};
  s.verdict_counts[check::Verify("O4.ultimate_bound/leader")] = {{Verdict::kProved, 2}, {Verdict::kInconclusive, 1}};
  s.verdict_counts[check::LyapunovA0()] = {{Verdict::kRefuted, 3}};
  s.worst_late_error = {{2, 0.3, "./auvform campaign demo.yaml --sample 2 --out out/sample-2"}};
  s.failures = {{3, "pitch guard", "./auvform campaign demo.yaml --sample 3 --out out/sample-3"}};
  s.timing = {2.0, 2, 2.0};
  const auto j = s.ToJson();
  CHECK(CampaignSummary::FromJson(j) == s);
  CHECK_FALSE(j.contains("J_star"));
  CHECK_FALSE(j.contains("adversary_search"));
  CHECK_THAT(j.at("torque_limits").dump(), Contains("\"tau_q\":null"));  // JSON has no NaN
  CHECK(j.at("peak_tau_u").dump() == R"({"unit":"N","count":0})");
  // Verdicts in the order of their words, whatever the enum's order.
  CHECK(j.at("verdict_counts").at("verify.O4.ultimate_bound/leader").dump() == R"({"INCONCLUSIVE":1,"PROVED":2})");
  s.j_star = s.late_error;
  s.adversary_search = AdversarySearchSummary{10, 30.0, 1};
  CHECK(CampaignSummary::FromJson(s.ToJson()) == s);
  CHECK(s.ToJson().at("adversary_search").at("stopped_by_wall_time_cap") == 1);
  CampaignSummary other = s;
  other.verdict_counts[check::LyapunovA0()][Verdict::kRefuted] = 2;
  CHECK_FALSE(CampaignSummary::FromJson(other.ToJson()) == s);
}

TEST_CASE("a campaign.json missing a key or holding the wrong type is refused with the key's name",
          "[campaign][results]") {
  const json good = json::parse(test::ReadText(kData + "/adversary_campaign.json"));
  REQUIRE(RejectionOf(good) == "accepted");
  auto without = [&](const std::string& parent, const std::string& key) {
    json j = good;
    (parent.empty() ? j : j[parent]).erase(key);
    return RejectionOf(j);
  };
  CHECK(without("", "counts") == "campaign.json: \"counts\" is missing");
  CHECK(without("counts", "ok") == "campaign.json: \"counts.ok\" is missing");
  CHECK(without("", "campaign_sha256") == "campaign.json: \"campaign_sha256\" is missing");
  CHECK(without("timing", "ranks") == "campaign.json: \"timing.ranks\" is missing");
  CHECK(without("late_error", "histogram") == "campaign.json: \"late_error.histogram\" is missing");
  CHECK(without("adversary_search", "wall_time_cap_s") ==
        "campaign.json: \"adversary_search.wall_time_cap_s\" is missing");
  auto with = [&](const json::json_pointer& at, const json& value) {
    json j = good;
    j[at] = value;
    return RejectionOf(j);
  };
  CHECK(with("/partial"_json_pointer, "yes") == "campaign.json: \"partial\" should be true or false, not \"yes\"");
  CHECK(with("/counts/ok"_json_pointer, 2.5) == "campaign.json: \"counts.ok\" should be an integer, not 2.5");
  CHECK(with("/seed"_json_pointer, -3) == "campaign.json: \"seed\" should be an integer >= 0, not -3");
  CHECK(with("/vary/0/shared"_json_pointer, 1) == "campaign.json: \"vary[0].shared\" should be true or false, not 1");
  CHECK(with("/counts"_json_pointer, json::array()) == "campaign.json: \"counts\" should be an object, not array");
  CHECK(with("/analyses/0"_json_pointer, "plot") ==
        "campaign.json: \"analyses[0]\" should be an analysis (simulate, lyapunov, verify, adversary), not \"plot\"");
  CHECK_THAT(with("/verdict_counts/adversary.O6"_json_pointer, json{{"MAYBE", 3}}),
             Contains("\"verdict_counts.adversary.O6.MAYBE\" should be a verdict"));
  CHECK_THAT(with("/verdict_counts/plot.x"_json_pointer, json{{"PROVED", 1}}),
             Contains("\"verdict_counts.plot.x\": not a verdict id 'plot.x'"));
  CHECK_THAT(with("/late_error/histogram/counts/2"_json_pointer, "x"),
             Contains("\"late_error.histogram.counts[2]\" should be an integer"));
  CHECK(RejectionOf(json::array()) == "campaign.json: the document should be an object, not array");
}

TEST_CASE("the budgeted adversary's record survives its JSON, its status and O6 as their names",
          "[campaign][results][scenario]") {
  BudgetedAdversary a;
  a.ran = true;
  a.cap_seconds = 30.0;
  a.variables = 24;
  a.nominal_j = 0.05;
  a.j_star = 0.19;
  a.witness_saturated = true;
  a.o6 = Verdict::kRefuted;
  a.o6_reason = "J* above the bound";
  a.simulations = 41;
  a.wall_seconds = 2.5;
  a.max_iter = 10;
  a.iterations = 10;
  a.ipopt_status = optim::Status::kMaximumIterationsExceeded;
  const auto j = a.ToJson();
  CHECK(BudgetedAdversary::FromJson(j) == a);
  CHECK(j.at("ipopt_status") == "Maximum_Iterations_Exceeded");
  CHECK(j.at("O6") == "REFUTED");
  CHECK(j.at("budget_s") == 30.0);
  CHECK_FALSE(j.at("stopped_by_wall_time_cap").get<bool>());
  a.ipopt_status = optim::Status::kWallTimeExceeded;
  CHECK(a.ToJson().at("stopped_by_wall_time_cap").get<bool>());
  CHECK(BudgetedAdversary::FromJson(a.ToJson()) == a);
  CHECK(StoppedByWallTimeCap(optim::Status::kWallTimeExceeded));
  CHECK_FALSE(StoppedByWallTimeCap(optim::Status::kMaximumCpuTimeExceeded));
  CHECK_FALSE(StoppedByWallTimeCap(std::nullopt));
  a.ipopt_status.reset();  // ran, but no start: the status is empty text
  CHECK(a.ToJson().at("ipopt_status") == "");
  CHECK(BudgetedAdversary::FromJson(a.ToJson()) == a);
  BudgetedAdversary not_run;
  not_run.why_not = "budget 0";
  CHECK(not_run.ToJson().dump() == R"({"run":false,"why":"budget 0"})");
  CHECK(BudgetedAdversary::FromJson(not_run.ToJson()) == not_run);
  json bad = a.ToJson();
  bad["O6"] = "HOLDS";
  CHECK_THROWS_WITH(BudgetedAdversary::FromJson(bad), Contains("\"O6\" should be a verdict name"));
  bad.erase("iterations");
  CHECK_THROWS_WITH(BudgetedAdversary::FromJson(bad), Contains("\"iterations\" is missing"));
}

}  // namespace campaign
}  // namespace auvform
