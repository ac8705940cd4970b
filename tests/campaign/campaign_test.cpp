/// @file
/// Campaigns (campaign/): the file's checks, the seeded draws, a failing sample, shards +
/// merge against the whole, the merge's refusals, an interrupted and resumed campaign, and
/// (when the tree has MPI) `mpirun -np 2` and `-np 4` against a single process.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <map>
#include <string>

#include "campaign/campaign.hpp"
#include "controller/formation_controller.hpp"
#include "common/interrupt.hpp"
#include "scenario/scenario_error.hpp"
#include "tests/common/cli_support.hpp"

namespace auvform {
namespace campaign {
namespace campaign_test_file {

/// A campaign over the built-in default, 20 s per sample.
std::string CampaignText(int samples, const std::string& extra_vary = "") {
  return "campaign:\n"
         "  name: small\n"
         "  scenario: builtin\n"
         "  samples: " + std::to_string(samples) + "\n"
         "  seed: 11\n"
         "  t_final: 20\n"
         "  analyses: [simulate, lyapunov]\n"
         "  vary:\n"
         "    - field: initial.x\n"
         "      distribution: {uniform: [-1, 1]}\n"
         "    - field: params.m11\n"
         "      vehicles: [leader]\n"
         "      distribution: {uniform: [0.95, 1.05]}\n"
         "    - field: disturbance.u.phase\n"
         "      shared: true\n"
         "      distribution: {choice: [0, 1.5, 3]}\n" + extra_vary;
}

CampaignConfig Load(const std::string& text) { return LoadCampaignText(text, "small.yaml", "."); }

/// CampaignText(2) over scenarios/paper_default.yaml with `insert` written after the first
/// `anchor`, as DIR/base.yaml.
std::string CampaignOf(const test::TempDir& dir, const std::string& anchor, const std::string& insert) {
  std::string base = test::ReadText(test::SourcePath("scenarios/paper_default.yaml"));
  const std::size_t at = base.find(anchor);
  REQUIRE(at != std::string::npos);
  base.insert(at + anchor.size(), insert);
  test::WriteText(dir / "base.yaml", base);
  return test::ReplaceFirst(CampaignText(2), "scenario: builtin", "scenario: " + (dir / "base.yaml"));
}

std::string ErrorOf(const std::string& text) {
  try {
    Load(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

/// DIR/whole: the campaign run in one process, as the reference of a test.
std::string RunWhole(const CampaignConfig& c, const test::TempDir& dir) {
  RunSettings whole;
  whole.out_dir = dir / "whole";
  RunCampaign(c, whole);
  return whole.out_dir;
}

/// campaign.json without its "timing" object, and samples.csv.
std::pair<nlohmann::json, std::string> Results(const std::string& dir) {
  nlohmann::json j = nlohmann::json::parse(test::ReadText(dir + "/campaign.json"));
  j.erase("timing");
  return {j, test::ReadText(dir + "/samples.csv")};
}

}  // namespace campaign_test_file

using namespace campaign_test_file;  // NOLINT(build/namespaces)

TEST_CASE("a malformed campaign file is one line with its place and what was expected", "[campaign]") {
  CHECK_THAT(ErrorOf("campaign: [1, 2]\n"), Catch::Matchers::Contains("small.yaml:1:") &&
                                                Catch::Matchers::Contains("a mapping"));
  std::string t = CampaignText(3);
  CHECK_THAT(ErrorOf(test::ReplaceFirst(t, "initial.x", "initial.zz")),
             Catch::Matchers::Contains("small.yaml:9:") && Catch::Matchers::Contains("campaign.vary[0].field") &&
                 Catch::Matchers::Contains("initial.{x"));
  CHECK_THAT(ErrorOf(test::ReplaceFirst(t, "uniform: [-1, 1]", "uniform: [1, -1]")),
             Catch::Matchers::Contains("lo < hi"));
  CHECK_THAT(ErrorOf(test::ReplaceFirst(t, "samples: 3", "samples: 0")),
             Catch::Matchers::Contains("campaign.samples") && Catch::Matchers::Contains("[1, 1000000]"));
  CHECK_THAT(ErrorOf(test::ReplaceFirst(t, "[leader]", "[captain]")),
             Catch::Matchers::Contains("campaign.vary[1].vehicles[0]") && Catch::Matchers::Contains("captain"));
  CHECK_THAT(ErrorOf(test::ReplaceFirst(t, "t_final: 20", "t_final: 5000")),
             Catch::Matchers::Contains("campaign.t_final") && Catch::Matchers::Contains("400"));
  CHECK_THAT(ErrorOf(test::ReplaceFirst(t, "[simulate, lyapunov]", "[simulate, fly]")),
             Catch::Matchers::Contains("campaign.analyses[1]"));
  CHECK_THAT(ErrorOf(test::ReplaceFirst(t, "{uniform: [0.95, 1.05]}", "{normal: [1, 0.05], uniform: [0, 1]}")),
             Catch::Matchers::Contains("exactly one of"));
  // A scale factor must not be able to go negative: no normal for params.
  CHECK_THAT(ErrorOf(test::ReplaceFirst(t, "{uniform: [0.95, 1.05]}", "{normal: [1, 0.05]}")),
             Catch::Matchers::Contains("campaign.vary[1].distribution") && Catch::Matchers::Contains("scale factors"));
}

TEST_CASE("a campaign verifies a compensated base scenario, and refuses to verify a declared class", "[campaign]") {
  test::TempDir dir;
  const std::string t = CampaignOf(dir, "control: {", "compensation: nominal, ");
  CHECK(ErrorOf(t) == "accepted");
  CHECK(ErrorOf(test::ReplaceFirst(t, "[simulate, lyapunov]", "[simulate, verify]")) == "accepted");
  const std::string cls = CampaignOf(dir, "defaults:\n", "  uncertainty: {m11: 0.05}\n");
  CHECK(ErrorOf(cls) == "accepted");  // simulate and lyapunov run it
  const std::string refused = ErrorOf(test::ReplaceFirst(cls, "[simulate, lyapunov]", "[simulate, verify]"));
  CHECK_THAT(refused, Catch::Matchers::Contains("small.yaml:") && Catch::Matchers::Contains("campaign.analyses") &&
                          Catch::Matchers::Contains("declares a model-uncertainty class"));
}

TEST_CASE("a campaign's parameter scales stay inside the base scenario's uncertainty class", "[campaign]") {
  test::TempDir dir;
  const std::string t = CampaignOf(dir, "defaults:\n", "  uncertainty: {m11: 0.05}\n");
  CHECK(ErrorOf(t) == "accepted");  // uniform [0.95, 1.05] of the leader's m11: inside
  const std::string wide = ErrorOf(test::ReplaceFirst(t, "{uniform: [0.95, 1.05]}", "{uniform: [0.9, 1.05]}"));
  CHECK_THAT(wide, Catch::Matchers::Contains("campaign.vary[1].distribution") &&
                       Catch::Matchers::Contains("inside its uncertainty class [204.25, 225.75] kg") &&
                       Catch::Matchers::Contains("factors in [0.95, 1.05]"));
  const std::string choice = ErrorOf(test::ReplaceFirst(t, "{uniform: [0.95, 1.05]}", "{choice: [1, 1.06]}"));
  CHECK_THAT(choice, Catch::Matchers::Contains("inside its uncertainty class"));
}

TEST_CASE("the shipped example campaign loads", "[campaign]") {
  const CampaignConfig c = LoadCampaignFile(test::SourcePath("scenarios/campaign_default.yaml"));
  CHECK(c.name == "campaign_default");
  CHECK(c.samples == 240);
  CHECK(c.base.integrator.t_final == 200.0);
  CHECK(c.Has(Analysis::kLyapunov));
  CHECK(c.vary.size() == 7);
  std::vector<double> v;
  SampleScenario(c, 0, &v);
  CHECK(v.size() == c.ValueNames().size());
}

TEST_CASE("the adversary analysis stops at its iteration budget, and says when the wall-time cap stopped it", "[campaign]") {
  auto text = [](const std::string& budget_keys) {
    return "campaign:\n  name: adv\n  scenario: builtin\n  samples: 1\n  seed: 3\n  t_final: 80\n"
           "  analyses: [simulate, adversary]\n" + budget_keys +
           "  vary:\n    - field: initial.x\n      distribution: {uniform: [-1, 1]}\n";
  };
  CHECK_THAT(ErrorOf(text("  adversary_iterations: 0\n")),
             Catch::Matchers::Contains("campaign.adversary_iterations") && Catch::Matchers::Contains("[1, 100000]"));
  CHECK(Load(text("")).adversary_iterations == 10);  // the defaults: 10 iterations, a 30-s cap
  CHECK(Load(text("")).adversary_budget == 30.0);
  // Two iterations under a cap it does not reach: the iteration budget stops Ipopt.
  const CampaignConfig by_iterations = Load(text("  adversary_iterations: 2\n  adversary_budget: 600\n"));
  const SampleResult r = RunSample(by_iterations, 0);
  INFO(r.error);
  REQUIRE(r.ok);
  CHECK(r.adversary_status == optim::Status::kMaximumIterationsExceeded);
  CHECK(std::isfinite(r.j_star));
  CHECK(SampleResult::FromJson(r.ToJson()).adversary_status == r.adversary_status);
  const auto summary = CampaignJson(by_iterations, {r}, Shard{}, false, 1.0, 1);
  CHECK(summary.at("adversary_search").at("iterations_per_sample") == 2);
  CHECK(summary.at("adversary_search").at("stopped_by_wall_time_cap") == 0);
  CHECK_THAT(SamplesCsv(by_iterations, {r}), Catch::Matchers::Contains(",adversary_ipopt_status,") &&
                                                 Catch::Matchers::Contains(",Maximum_Iterations_Exceeded,"));
  // A cap of 1 ms stops it first, and the record and the summary say so.
  SampleResult capped = r;
  capped.adversary_status = RunSample(Load(text("  adversary_iterations: 50\n  adversary_budget: 0.001\n")), 0).adversary_status;
  CHECK(capped.adversary_status == optim::Status::kWallTimeExceeded);
  CHECK(CampaignJson(by_iterations, {r, capped}, Shard{}, false, 1.0, 1).at("adversary_search").at("stopped_by_wall_time_cap") == 1);
}

TEST_CASE("a sample of the default gains gets the envelope verdict auvform lyapunov gives: INCONCLUSIVE", "[campaign]") {
  // c = 304.5 >= min lambda * min k_p = 16: no envelope exists, so the sampled check is
  // undecided on every sample, never NOT REFUTED (docs/theory.md §5.9, §6.5).
  const CampaignConfig c = Load(test::ReplaceFirst(CampaignText(1), "t_final: 20", "t_final: 3"));
  const SampleResult r = RunSample(c, 0);
  INFO(r.error);
  REQUIRE(r.ok);
  CHECK(r.verdicts.at(check::LyapunovEnvelope()) == Verdict::kInconclusive);
  CHECK(r.ToJson().at("verdicts").at("lyapunov.envelope") == "INCONCLUSIVE");
  for (const CheckId& id : {check::LyapunovA0(), check::LyapunovANN(), check::LyapunovARho()}) {
    CHECK(id.evidence() == Evidence::kSampled);  // displayed "REFUTED (sampled)" / "NOT REFUTED (sampled)"
    CHECK(r.verdicts.at(id) != Verdict::kProved);
  }
  CHECK(check::Verify("O1.lncosh").evidence() == Evidence::kRigorous);
}

TEST_CASE("a sample's lyapunov.* words and reasons are the ones auvform lyapunov prints for the same run", "[campaign]") {
  // A sample that changes nothing (x + 0) is the base scenario over 3 s: the campaign counts
  // each check in the word the lyapunov command's fleet line gives it, with the same reason.
  const CampaignConfig c = Load(
      "campaign:\n  name: same\n  scenario: builtin\n  samples: 1\n  seed: 1\n  t_final: 3\n"
      "  analyses: [simulate, lyapunov, verify]\n  verify_budget: 2\n"
      "  vary:\n    - field: initial.x\n      distribution: {choice: [0]}\n");
  const SampleResult r = RunSample(c, 0);
  INFO(r.error);
  REQUIRE(r.ok);
  const test::TempDir dir;
  std::string base = test::ReadText(test::SourcePath("scenarios/paper_default.yaml"));
  base = test::ReplaceFirst(base, "t_final: 400", "t_final: 3");
  base = base.substr(0, base.find("\nadversary:"));  // its horizon of 80 s does not fit in 3 s
  test::WriteText(dir / "base.yaml", base + "\n");
  const test::CommandResult run = test::RunAuvform("lyapunov '" + (dir / "base.yaml") + "' --out '" + (dir / "o") + "'", dir);
  INFO(run.out << run.err);
  REQUIRE(run.exit_code == 0);
  const std::size_t at = run.out.find("fleet: ");
  REQUIRE(at != std::string::npos);
  const std::string fleet = run.out.substr(at, run.out.find('\n', at) - at);
  for (const auto& [name, id] : std::map<std::string, CheckId>{{"envelope", check::LyapunovEnvelope()},
                                                               {"A0", check::LyapunovA0()},
                                                               {"A_NN", check::LyapunovANN()},
                                                               {"A_rho", check::LyapunovARho()}}) {
    INFO(name << " in: " << fleet);
    const std::string word = VerdictDisplay(r.verdicts.at(id), id.evidence());
    const std::string printed = name + " " + word;
    CHECK(fleet.find(printed + ",") != std::string::npos);
  }
  // No envelope at the default gains: INCONCLUSIVE, with the reason the fleet line gives.
  REQUIRE(r.verdicts.at(check::LyapunovEnvelope()) == Verdict::kInconclusive);
  REQUIRE(r.reasons.count(check::LyapunovEnvelope()) == 1);
  CHECK(fleet.find("; envelope INCONCLUSIVE: " + r.reasons.at(check::LyapunovEnvelope())) != std::string::npos);
  // Every INCONCLUSIVE of the sample, verify's too, carries its reason, and only those do.
  int inconclusive = 0;
  for (const auto& [id, verdict] : r.verdicts) {
    INFO(id.Text());
    const bool undecided = verdict == Verdict::kInconclusive;
    inconclusive += undecided ? 1 : 0;
    CHECK(r.reasons.count(id) == (undecided ? 1u : 0u));
    if (undecided) CHECK_FALSE(r.reasons.at(id).empty());
  }
  CHECK(inconclusive >= 2);  // the envelope and O4.ultimate_bound (c >= min lambda min k_p)
  CHECK(SampleResult::FromJson(r.ToJson()) == r);
  const CampaignSummary s = SummarizeCampaign(c, {r}, Shard{}, false, 1.0, 1);
  CHECK(s.inconclusive_reasons.size() == static_cast<std::size_t>(inconclusive));
  CHECK(s.inconclusive_reasons.at(check::LyapunovEnvelope()).reason == r.reasons.at(check::LyapunovEnvelope()));
  CHECK(CampaignSummary::FromJson(nlohmann::json::parse(s.ToJson().dump())) == s);
}

TEST_CASE("a sample whose run refutes A_NN with A_rho's budget says when and by how much, and the default's does not",
          "[campaign]") {
  // The default: W_M sqrt(N_h+1) = 663 N covers every sampled ||F_free|| (what its run gives).
  const std::string base = test::ReplaceFirst(CampaignText(1), "t_final: 20", "t_final: 3");
  const SampleResult def = RunSample(Load(base), 0);
  INFO(def.error);
  REQUIRE(def.ok);
  CHECK_FALSE(def.budget_refutation.has_value());
  CHECK_FALSE(def.ToJson().contains("budget_refutation"));
  // W_M = 1e-4 and rho_M = 1 N: the leader's ||F_free|| of ~11 N at t = 0 exceeds 0.0003 N + 1 N.
  const CampaignConfig tight = Load(base +
                                    "    - field: gains.w_max\n"
                                    "      distribution: {choice: [1e-4]}\n"
                                    "    - field: gains.rho_max\n"
                                    "      distribution: {choice: [1]}\n");
  SampleResult r = RunSample(tight, 0);
  INFO(r.error);
  REQUIRE(r.budget_refutation.has_value());
  const BudgetRefutation& b = *r.budget_refutation;
  CHECK(b.rho_max == 1.0);
  CHECK(b.nn_cover < 1e-3);
  CHECK(b.free_force_norm > b.nn_cover + b.rho_max);
  CHECK(b.excess == Approx(b.free_force_norm - b.nn_cover - b.rho_max));
  CHECK(b.t >= 0.0);
  CHECK(b.t <= 3.0);
  if (r.ok) CHECK(r.verdicts.at(check::LyapunovANN()) == Verdict::kRefuted);
  CHECK(SampleResult::FromJson(r.ToJson()) == r);
  // The summary: 1 of 2 samples, the first with its time, vehicle and numbers, in units.
  r.k = 1;
  SampleResult d0 = def;
  const CampaignSummary s = SummarizeCampaign(tight, {d0, r}, Shard{}, false, 1.0, 1);
  REQUIRE(s.budget_test.has_value());
  CHECK(s.budget_test->monitored == 2);
  CHECK(s.budget_test->refuting == 1);
  CHECK(s.budget_test->first_k == 1);
  const std::string line = s.budget_test->Line();
  CHECK_THAT(line, Catch::Matchers::StartsWith("A_NN with A_rho's budget REFUTED by the run on 1 of 2 samples") &&
                       Catch::Matchers::Contains("first sample 1 at t = ") &&
                       Catch::Matchers::Contains(" s " + b.vehicle + " has ||F_free|| = ") &&
                       Catch::Matchers::Contains(" N > W_M sqrt(N_h+1) + rho_M = ") &&
                       Catch::Matchers::EndsWith(" N + 1 N"));
  const nlohmann::ordered_json j = s.ToJson();
  CHECK(j.at("budget_test").at("first").at("rho_M_N") == 1.0);
  CHECK(j.at("budget_test").at("line") == line);
  CHECK(CampaignSummary::FromJson(nlohmann::json::parse(j.dump())) == s);
  // Without a refuting sample the line says NOT REFUTED, and no refutation appears.
  const std::string none = SummarizeCampaign(tight, {d0}, Shard{}, false, 1.0, 1).budget_test->Line();
  CHECK(none.find("REFUTED by the run") == std::string::npos);
  CHECK_THAT(none, Catch::Matchers::StartsWith("A_NN with A_rho's budget NOT REFUTED (sampled) by the runs of 1 samples"));
}

TEST_CASE("sample k draws from (seed, k) alone, inside its distributions", "[campaign]") {
  const CampaignConfig c = Load(CampaignText(5));
  REQUIRE(c.ValueNames().size() == 4 + 1 + 1);
  CHECK(c.ValueNames()[0] == "initial.x@leader");
  CHECK(c.ValueNames()[4] == "params.m11@leader");
  CHECK(c.ValueNames()[5] == "disturbance.u.phase");
  std::vector<double> a, b, other;
  const Scenario s3 = SampleScenario(c, 3, &a);
  SampleScenario(c, 3, &b);
  SampleScenario(c, 4, &other);
  CHECK(a == b);
  CHECK(a != other);
  for (int i = 0; i < 4; ++i) CHECK(std::fabs(a[static_cast<std::size_t>(i)]) <= 1.0);
  CHECK((a[5] == 0.0 || a[5] == 1.5 || a[5] == 3.0));
  // The values act on the scenario: x offsets, the leader's surge mass, the phase.
  CHECK(s3.fleet[0].initial[0] == c.base.fleet[0].initial[0] + a[0]);
  CHECK(s3.fleet[0].params.m11 == c.base.fleet[0].params.m11 * a[4]);
  CHECK(s3.fleet[1].params.m11 == c.base.fleet[1].params.m11);
  // The plant changes, the controller's nominal model (its compensation's) stays the scenario's.
  REQUIRE(s3.fleet[0].nominal.has_value());
  CHECK(s3.fleet[0].nominal->m11 == c.base.fleet[0].params.m11);
  CHECK_FALSE(s3.fleet[1].nominal.has_value());
  const FormationController ctl(s3.formation, s3.fleet);
  CHECK(ctl.nominal_params(0).m11 == c.base.fleet[0].params.m11);
  CHECK(ctl.nominal_params(1).m11 == s3.fleet[1].params.m11);
  // A different campaign seed draws other values.
  const CampaignConfig c2 = Load(test::ReplaceFirst(CampaignText(5), "seed: 11", "seed: 12"));
  std::vector<double> d;
  SampleScenario(c2, 3, &d);
  CHECK(d != a);
}

TEST_CASE("a failing sample is recorded with its error line and the campaign goes on", "[campaign]") {
  // Amplitude x 3 puts the surge wave (offset 10 N + 5 N) above its bound of 15 N.
  const CampaignConfig c = Load(CampaignText(6, "    - field: disturbance.u.amplitude\n"
                                                 "      shared: true\n"
                                                 "      distribution: {choice: [1, 3]}\n"));
  const test::TempDir dir;
  RunSettings s;
  s.out_dir = dir / "run";
  const RunOutcome o = RunCampaign(c, s);
  REQUIRE(o.samples.size() == 6);
  int failed = 0;
  for (const auto& r : o.samples) {
    if (r.ok) continue;
    ++failed;
    CHECK_THAT(r.error, Catch::Matchers::Contains("bound"));
    CHECK(r.values.back() == 3.0);
  }
  CHECK(failed > 0);
  CHECK(failed < 6);
  const nlohmann::json j = nlohmann::json::parse(test::ReadText(dir / "run/campaign.json"));
  CHECK(j.at("counts").at("failed").get<int>() == failed);
  CHECK(j.at("failures").size() == static_cast<std::size_t>(failed));
  CHECK_THAT(j.at("failures")[0].at("rerun").get<std::string>(), Catch::Matchers::Contains("--sample"));
  CHECK_FALSE(j.at("partial").get<bool>());
}

TEST_CASE("shards merged equal the whole, and a missing, duplicated or incomplete shard is refused", "[campaign]") {
  const CampaignConfig c = Load(CampaignText(5));
  const test::TempDir dir;
  RunWhole(c, dir);
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) {
    RunSettings s;
    s.out_dir = dir / ("shard" + std::to_string(i));
    s.shard = ParseShard(std::to_string(i) + "/3");
    const RunOutcome o = RunCampaign(c, s);
    for (const auto& r : o.samples) CHECK(r.k % 3 == i);
    shards.push_back(s.out_dir);
  }
  MergeShards(c, shards, dir / "merged");
  CHECK(Results(dir / "merged") == Results(dir / "whole"));
  CHECK_THROWS_WITH(MergeShards(c, {shards[0], shards[2]}, dir / "m2"), Catch::Matchers::Contains("shard 1/3 is missing"));
  CHECK_THROWS_WITH(MergeShards(c, {shards[0], shards[1], shards[1], shards[2]}, dir / "m3"),
                    Catch::Matchers::Contains("given twice"));
  // An incomplete shard: one sample line dropped from shard 0's log.
  std::string log = test::ReadText(shards[0] + "/samples.jsonl");
  log = log.substr(log.find('\n') + 1);
  test::WriteText(shards[0] + "/samples.jsonl", log);
  CHECK_THROWS_WITH(MergeShards(c, shards, dir / "m4"), Catch::Matchers::Contains("incomplete: 1 of 2"));
  CHECK_THROWS_WITH(ParseShard("3/3"), Catch::Matchers::Contains("0 <= I < N"));
  // Another campaign's shard.
  const CampaignConfig other = Load(test::ReplaceFirst(CampaignText(5), "seed: 11", "seed: 99"));
  CHECK_THROWS_WITH(MergeShards(other, shards, dir / "m5"), Catch::Matchers::Contains("another campaign"));
}

TEST_CASE("an interrupted campaign keeps what finished, and --resume gives the uninterrupted result", "[campaign]") {
  const CampaignConfig c = Load(CampaignText(5));
  const test::TempDir dir;
  RunWhole(c, dir);
  // An executor that is "interrupted" (as by Ctrl-C) after two samples.
  const Executor stops = [&c](const std::vector<int>& ks, const std::function<void(const SampleResult&)>& record) {
    for (std::size_t i = 0; i < ks.size(); ++i) {
      if (i == 2) throw Interrupted("interrupted by a test");
      record(RunSample(c, ks[i]));
    }
  };
  RunSettings s;
  s.out_dir = dir / "cut";
  const RunOutcome first = RunCampaign(c, s, stops);
  CHECK(first.interrupted);
  CHECK(first.samples.size() == 2);
  CHECK(nlohmann::json::parse(test::ReadText(dir / "cut/campaign.json")).at("partial").get<bool>());
  // Without --resume the directory is refused; with it the rest is run.
  CHECK_THROWS_WITH(RunCampaign(c, s), Catch::Matchers::Contains("--resume"));
  s.resume = true;
  const RunOutcome second = RunCampaign(c, s);
  CHECK(second.resumed == 2);
  CHECK_FALSE(second.interrupted);
  CHECK(Results(dir / "cut") == Results(dir / "whole"));
  // A torn last line (killed mid-write) is dropped on resume and run again.
  std::string log = test::ReadText(dir / "cut/samples.jsonl");
  log.resize(log.size() - 10);
  test::WriteText(dir / "cut/samples.jsonl", log);
  const RunOutcome third = RunCampaign(c, s);
  CHECK(third.resumed == 4);
  CHECK(Results(dir / "cut") == Results(dir / "whole"));
}

#ifdef AUVFORM_TEST_MPIRUN
TEST_CASE("mpirun -np 2 and -np 4 give the single process's merged files", "[campaign][mpi]") {
  const test::TempDir dir;
  test::WriteText(dir / "small.yaml", CampaignText(7));
  const test::CommandResult single =
      test::RunAuvform("campaign '" + (dir / "small.yaml") + "' --out '" + (dir / "single") + "'", dir);
  INFO(single.out << single.err);
  REQUIRE(single.exit_code == 0);
  const std::string root = ::geteuid() == 0 ? " --allow-run-as-root" : "";
  for (int np : {2, 4}) {
    const std::string out = dir / ("np" + std::to_string(np));
    const std::string cmd = std::string(AUVFORM_TEST_MPIRUN) + root + " --oversubscribe -np " + std::to_string(np) +
                            " '" AUVFORM_BINARY "' campaign '" + (dir / "small.yaml") + "' --out '" + out + "' > '" +
                            (dir / "mpi.log") + "' 2>&1";
    const int status = std::system(cmd.c_str());
    INFO(test::ReadText(dir / "mpi.log"));
    REQUIRE(status == 0);
    CHECK(Results(out) == Results(dir / "single"));
    CHECK(nlohmann::json::parse(test::ReadText(out + "/campaign.json")).at("timing").at("ranks").get<int>() == np);
  }
}
#endif

TEST_CASE("auvform campaign --shard, campaign-merge and --sample from the command line", "[campaign][cli]") {
  const test::TempDir dir;
  test::WriteText(dir / "small.yaml", CampaignText(4));
  for (int i = 0; i < 2; ++i) {
    const test::CommandResult r = test::RunAuvform("campaign '" + (dir / "small.yaml") + "' --shard " +
                                                   std::to_string(i) + "/2 --out '" + (dir / ("s" + std::to_string(i))) + "'",
                                                   dir);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Matchers::Contains("A_NN with A_rho's budget NOT REFUTED (sampled) by the runs of 2 samples"));
  }
  const test::CommandResult m = test::RunAuvform("campaign-merge '" + (dir / "small.yaml") + "' '" + (dir / "s0") + "' '" +
                                                 (dir / "s1") + "' --out '" + (dir / "m") + "'", dir);
  INFO(m.out << m.err);
  REQUIRE(m.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(test::ReadText(dir / "m/campaign.json"));
  CHECK(j.at("counts").at("samples").get<int>() == 4);
  CHECK(j.at("budget_test").at("refuting_samples") == 0);  // the default's W_M sqrt(11) = 663 N covers its runs
  const test::CommandResult missing = test::RunAuvform(
      "campaign-merge '" + (dir / "small.yaml") + "' '" + (dir / "s0") + "' --out '" + (dir / "m2") + "'", dir);
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Catch::Matchers::Contains("shard 1/2 is missing"));
  const test::CommandResult one =
      test::RunAuvform("campaign '" + (dir / "small.yaml") + "' --sample 2 --out '" + (dir / "one") + "'", dir);
  INFO(one.out << one.err);
  CHECK(one.exit_code == 0);
  CHECK(std::ifstream(dir / "one/trajectory.csv").good());
  const SampleResult r = SampleResult::FromJson(nlohmann::json::parse(test::ReadText(dir / "one/sample.json")));
  // The sample alone equals its row in the campaign.
  std::string log = test::ReadText(dir / "m/samples.jsonl");
  std::map<int, SampleResult> by_k;
  std::size_t at = 0;
  while (at < log.size()) {
    const std::size_t end = log.find('\n', at);
    const SampleResult x = SampleResult::FromJson(nlohmann::json::parse(log.substr(at, end - at)));
    by_k[x.k] = x;
    at = end + 1;
  }
  CHECK(r.late_error == by_k.at(2).late_error);
  CHECK(r.values == by_k.at(2).values);
  const test::CommandResult bad = test::RunAuvform("campaign '" + (dir / "small.yaml") + "' --shard 2/2", dir);
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Matchers::Contains("0 <= I < N"));
}

}  // namespace campaign
}  // namespace auvform
