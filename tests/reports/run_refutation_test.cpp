// The full run's budget test in the report (docs/theory.md §5.1): a run sample that refutes
// A_NN with A_rho's budget is a REFUTED (sampled) row next to O4.nn_budget with its time and
// numbers, and no certified PROVED that states or rests on A_NN is shown as holding, nor its
// ultimate bound drawn. Synthetic data: a one-vehicle monitor result and a two-obligation
// certificate, once refuting and once not.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "reports/report_facts.hpp"
#include "reports/report_stages.hpp"
#include "verification/certificate.hpp"
#include "verification/run.hpp"

namespace auvform::report {
namespace run_refutation_test_file {

using Catch::Matchers::Contains;

/// The monitor of one vehicle whose largest ||F_free|| is `free_force` [N] against a cover
/// of 1 N and rho_M = 5 N, at t = 2.5 s; a certificate with O4.nn_budget and
/// O4.ultimate_bound PROVED, the bound given A_NN.
ReportData Data(double free_force) {
  ReportData d;
  d.options = MakeReportOptions("", "out/report", true);
  lyapunov::VehicleResult v;
  v.name = "auv1";
  v.assumptions.samples = 5;
  lyapunov::BudgetTest& b = v.assumptions.budget;
  b.t = 2.5;
  b.free_force_norm = free_force;
  b.nn_cover = 1.0;
  b.rho_max = 5.0;
  b.excess = free_force - 6.0;
  b.refutes = b.excess > 0.0;
  d.monitor = lyapunov::MonitorResult{};
  d.monitor->vehicles = {v};
  verification::Obligation nn, o4;
  nn.id = nn.recipe = verification::recipe::kO4NnBudget;
  nn.verdict = Verdict::kProved;
  o4.id = o4.recipe = verification::recipe::kO4UltimateBound;
  o4.verdict = Verdict::kProved;
  o4.hypotheses = {{"A_NN", "ideal weights", verification::HypothesisStatus::kProved, "by O4.nn_budget"}};
  verification::VerifyResult vr;
  vr.obligations = {nn, o4};
  d.certificate = verification::MakeCertificate(vr, {"synthetic", "0", "test", "2026-01-01T00:00:00Z", ""});
  return d;
}

const VerdictRow& Row(const std::vector<VerdictRow>& rows, const std::string& id) {
  for (const VerdictRow& r : rows) {
    if (r.id == id) return r;
  }
  FAIL("no row " << id);
  return rows.front();
}

}  // namespace run_refutation_test_file

using namespace run_refutation_test_file;  // NOLINT(build/namespaces)

TEST_CASE("a run sample beyond W_M sqrt(N_h+1) + rho_M is the refutation next to O4.nn_budget", "[reports][budget]") {
  const ReportData d = Data(40.0);
  const std::string line =
      "A_NN with A_rho's budget REFUTED by the run for every W with ||W||_F <= W_M (sampled): at t = 2.5 s auv1 "
      "has ||F_free|| = 40 N > W_M sqrt(N_h+1) + rho_M = 1 N + 5 N";
  CHECK(RunBudgetRefutation(d) == line);
  const std::vector<VerdictRow> rows = CollectVerdicts(d);
  std::vector<std::string> o4;
  for (const VerdictRow& r : rows) {
    if (r.group == "O4") o4.push_back(r.id);
  }
  CHECK(o4 == std::vector<std::string>{"O4.nn_budget", "O4.nn_budget.run", "O4.ultimate_bound"});
  const VerdictRow& run = Row(rows, "O4.nn_budget.run");
  CHECK(run.verdict == "REFUTED");
  CHECK(run.sampled);
  CHECK(run.reason == line);
  CHECK(run.margin == -34.0);
  CHECK(run.witness.at("t") == 2.5);
  // Neither certified PROVED is shown as holding: both state or rest on A_NN.
  for (const char* id : {"O4.nn_budget", "O4.ultimate_bound"}) {
    INFO(id);
    CHECK(Row(rows, id).verdict == "INCONCLUSIVE");
    CHECK_THAT(Row(rows, id).reason, Contains("which the full run refutes: " + line));
  }
  for (const GroupVerdict& g : SummariseGroups(rows)) {
    if (g.group == "O4") CHECK(g.verdict == "REFUTED");
  }
  const UltimateBound b = FindUltimateBound(d);
  CHECK_FALSE(b.available);
  CHECK(b.reason == "O4.ultimate_bound is PROVED given A_NN, which the full run refutes: " + line);
  bool assumption = false;
  for (const AssumptionRow& a : CollectAssumptions(d)) {
    if (a.assumption.find("A_NN with A_ρ's budget") == std::string::npos) continue;
    assumption = true;
    CHECK(a.status == "REFUTED (sampled)");
    CHECK_THAT(a.measured, Contains("= 34 N at t = 2.5 s"));
  }
  CHECK(assumption);
}

TEST_CASE("a run within the budget leaves the certified verdicts as they are and says NOT REFUTED", "[reports][budget]") {
  const ReportData d = Data(4.0);  // 4 N <= 1 N + 5 N
  CHECK(RunBudgetRefutation(d).empty());
  const std::vector<VerdictRow> rows = CollectVerdicts(d);
  const VerdictRow& run = Row(rows, "O4.nn_budget.run");
  CHECK(run.verdict == "NOT REFUTED");
  CHECK(run.reason.empty());
  CHECK(run.margin == 2.0);
  CHECK(Row(rows, "O4.nn_budget").verdict == "PROVED");
  CHECK(Row(rows, "O4.ultimate_bound").verdict == "PROVED");
  for (const VerdictRow& r : rows) CHECK(r.reason.find("REFUTED by the run") == std::string::npos);
}

}  // namespace auvform::report
