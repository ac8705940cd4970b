// The verdict rows O1–O8 of the report (theory §6): O1–O4, O7 and O8 from the certificate,
// O5 from the Lyapunov monitor of the full run, O6 from the adversarial search.
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>

#include "reports/report_facts.hpp"
#include "reports/report_text.hpp"

namespace auvform {
namespace report {

using nlohmann::json;
using lyapunov::VehicleResult;

namespace {



/// What a certificate witness shows, in one sentence.
std::string WitnessSummary(const verification::StoredObligation& o) {
  namespace recipe = verification::recipe;
  if (o.IsO3()) {
    if (const auto w = o.o3_witness()) {
      return "the control law can command |tau_c| = " + Num(w->tau_c) + " at (theta, psi) = (" +
             Num(w->attitude[0]) + ", " + Num(w->attitude[1]) +
             ") rad with tau_zeta,c at a corner of its box, beyond the limit " +
             Num(o.o3_inputs().tau_limit);
    }
  }
  if (o.recipe == recipe::kO7Core) {
    if (const auto r = o.o7_replay()) {
      return "the core loop with the constant disturbance d = " + Num(r->d) + " from e = " +
             Num(r->e0) + " m reaches e = " + Num(r->e_final) + " m after " +
             Num(static_cast<double>(r->steps) * r->dt) + " s (it diverges)";
    }
  }
  return "see the witness";
}

/// Row `index` of the certificate; its reason is the one `auvform verify` prints for it.
VerdictRow FromCertificate(const ReportData& data, const verification::StoredObligation& o, std::size_t index) {
  VerdictRow row;
  row.id = o.id;
  row.group = row.id.substr(0, row.id.find('.'));
  row.verdict = VerdictName(o.verdict);
  if (o.verdict_text.rfind(row.verdict + " given ", 0) == 0) row.given = o.verdict_text.substr(row.verdict.size() + 1);
  row.margin = o.margin;
  row.margin_unit = o.margin_unit;
  if (row.margin_unit == "1") row.margin_unit = "(dimensionless)";  // "0 1" reads as two numbers
  row.method = o.method;
  row.arithmetic = o.arithmetic;
  row.hypothesis = o.hypothesis;
  row.statement = o.statement;
  row.seconds = o.seconds;
  row.witness = o.entry.value("witness", json());
  if (row.verdict == "REFUTED" && row.witness.is_object()) {
    row.reason = WitnessSummary(o);
  } else if (row.verdict != "PROVED") {
    row.reason = index < data.verify_reasons.size() ? data.verify_reasons[index] : o.NotProvedReason();
  }
  if (row.verdict == "REFUTED") {
    row.replay = "./auvform check-certificate " + ShellWord(OutputPath(data, "certificate.json")) +
                 "   # re-checks every verdict and replays the witness; from scratch: " +
                 Command(data, "verify");
  }
  return row;
}

VerdictRow NotRun(const std::string& group, const std::string& id, const Absence& absence) {
  VerdictRow row;
  row.group = group;
  row.id = id;
  row.verdict = kNotRun;
  row.margin = kNaN;
  row.reason = "not in this report: " + absence.reason + " (produced by `" + absence.command + "`)";
  return row;
}

std::string Worst(const std::string& a, const std::string& b) {
  auto rank = [](const std::string& v) {
    return v == "REFUTED" ? 4 : v == "INCONCLUSIVE" ? 3 : v == kNotRun ? 2 : v == "NOT REFUTED" ? 1 : 0;
  };
  return rank(a) >= rank(b) ? a : b;
}

/// O5 row shared part: sampled on this run, floating point.
VerdictRow O5Row(const std::string& id, const std::string& statement, const std::string& method) {
  VerdictRow row;
  row.group = "O5";
  row.id = id;
  row.sampled = true;
  row.statement = statement;
  row.method = method;
  row.arithmetic = "floating point, sampled at every integrator step of this run";
  row.verdict = "NOT REFUTED";  // a sampled check that held is never a proof
  return row;
}

VerdictRow IdentityRow(const ReportData& data, bool force) {
  const auto& m = *data.monitor;
  VerdictRow row = O5Row(force ? "O5.F_identity" : "O5.dVe_identity",
                         force ? "F_model (docs/theory.md §3 formulas) equals F_sim = tau_zeta - M r_dot - M_dot r/2 "
                                 "to rounding"
                               : "dV_e/dt by AutoDiff equals the right-hand side of the §5 identity to rounding",
                         "relative residual at every step against the tolerance "
                         "1e-10 (forward-mode AutoDiff along the closed-loop vector field)");
  double worst = 0.0;
  for (const VehicleResult& v : m.vehicles) {
    const auto& c = force ? v.f_check : v.dvdt_check;
    if (c.residual.value >= worst) {
      worst = c.residual.value;
      if (c.verdict == Verdict::kRefuted) {
        row.verdict = "REFUTED";
        row.reason = v.name + " at t = " + Num(c.residual.t) + " s: residual " + Num(c.residual.value, 3);
        row.witness = {{"vehicle", v.name}, {"t", c.residual.t}, {"relative_residual", c.residual.value}};
        row.replay = Command(data, "lyapunov") + "   # lyapunov.json names the step and its state";
      }
    }
  }
  row.margin = lyapunov::kIdentityTolerance - worst;
  row.margin_unit = "tolerance 1e-10 minus the max relative residual (" + Num(worst, 3) + ")";
  return row;
}

VerdictRow EnvelopeRow(const ReportData& data) {
  VerdictRow row = O5Row("O5.envelope", "V_e(t) <= V_env(t) of docs/theory.md §5 along the run",
                         "V_e at every step against the finite-time envelope of the chosen level V_bar");
  row.hypothesis = "H_sat and the NN assumptions of §5";
  row.margin = kNaN;
  std::string verdict = "NOT REFUTED";
  double worst_ratio = 0.0;
  for (const VehicleResult& v : data.monitor->vehicles) {
    verdict = Worst(verdict, VerdictName(v.envelope.verdict));
    if (v.envelope.verdict == Verdict::kInconclusive && row.reason.empty()) {
      row.reason = v.name + ": " + v.envelope.reason;
    }
    if (v.envelope.verdict == Verdict::kRefuted && row.witness.is_null()) {
      row.reason = v.name + ": V_e = " + Num(v.envelope.v_e_at) + " J > V_env = " + Num(v.envelope.v_env_at) +
                   " J at t = " + Num(v.envelope.t_violation) + " s";
      row.witness = {{"vehicle", v.name}, {"t", v.envelope.t_violation}, {"V_e", v.envelope.v_e_at},
                     {"V_env", v.envelope.v_env_at}};
      row.replay = Command(data, "lyapunov") + "   # lyapunov.json: envelope.first_violation";
    }
    if (v.envelope.verdict != Verdict::kInconclusive) worst_ratio = std::max(worst_ratio, v.envelope.max_ratio);
  }
  row.verdict = verdict;
  if (row.verdict != "INCONCLUSIVE") {
    row.margin = 1.0 - worst_ratio;
    row.margin_unit = "1 - max V_e/V_env";
  }
  return row;
}

VerdictRow A0Row(const ReportData& data) {
  VerdictRow row = O5Row("O5.A0", "standing assumption A0: |theta| < pi/2 and bounded v, w along the run",
                         "max |theta|, |v|, |w| over every step");
  double worst = 0.0;
  for (const VehicleResult& v : data.monitor->vehicles) {
    worst = std::max(worst, v.a0.theta.value);
    if (!v.a0.held && row.verdict == "NOT REFUTED") {
      row.verdict = "REFUTED";
      row.reason = v.name + ": |theta| = " + Num(v.a0.theta.value) + " rad at t = " + Num(v.a0.theta.t) +
                   " s (or the run stopped)";
      row.witness = {{"vehicle", v.name}, {"t", v.a0.theta.t}, {"abs_theta", v.a0.theta.value}};
      row.replay = Command(data, "simulate");
    }
  }
  row.margin = 0.5 * M_PI - worst;
  row.margin_unit = "rad (pi/2 - max |theta|)";
  return row;
}

VerdictRow SaturationRow(const ReportData& data) {
  VerdictRow row = O5Row("O5.saturation", "no commanded torque beyond its limit on this run (H_sat of §5)",
                         "|tau_c,k| against tau_bar_k at every step: events and total time");
  static const char* const kUnits[3] = {"N", "N*m", "N*m"};
  row.margin = std::numeric_limits<double>::infinity();
  int events = 0;
  double time = 0.0;
  json worst;
  for (const VehicleResult& v : data.monitor->vehicles) {
    events += v.saturation.events.sum();
    time += v.saturation.time.sum();
    for (int k = 0; k < 3; ++k) {
      const double slack = v.saturation.limit[k] - v.saturation.peak[k];
      if (slack < row.margin) {
        row.margin = slack;
        row.margin_unit = std::string(kUnits[k]) + " (tau_bar - peak |tau_c," + "uqr"[k] + "| of " + v.name + ")";
        worst = {{"vehicle", v.name}, {"channel", std::string(1, "uqr"[k])}, {"peak_abs_tau_c", v.saturation.peak[k]},
                 {"tau_bar", v.saturation.limit[k]}};
      }
    }
  }
  if (events > 0) {  // the same word as lyapunov.json's H_sat and the lyapunov fleet line
    row.verdict = "REFUTED";
    row.reason = std::to_string(events) + " saturation events, " + Num(time) +
                 " s saturated in total (summed over vehicles and channels): H_sat is REFUTED on this run, so "
                 "§5's conclusions are void after the first event";
    row.witness = worst;
    row.replay = Command(data, "lyapunov") + "   # lyapunov.json: vehicles[].saturation";
  }
  return row;
}

/// The full run's budget test next to O4.nn_budget: REFUTED (sampled) with the refuting
/// sample's time and numbers, else NOT REFUTED with the largest excess.
VerdictRow RunBudgetRow(const ReportData& data) {
  VerdictRow row = O5Row("O4.nn_budget.run",
                         "||F_free|| <= W_M sqrt(N_h+1) + rho_M at every output sample of this run (necessary for "
                         "A_NN with A_rho's budget, docs/theory.md §5.1)",
                         "||F_free||_2 (F with tau_w = 0) of every vehicle at every output sample against "
                         "W_M sqrt(N_h+1) + rho_M");
  row.group = "O4";
  row.arithmetic = "floating point, sampled at the output samples of this run";
  row.margin = kNaN;
  for (const VehicleResult& v : data.monitor->vehicles) {
    if (v.assumptions.samples == 0) continue;
    const double slack = -v.assumptions.budget.excess;
    if (std::isnan(row.margin) || slack < row.margin) row.margin = slack;
  }
  row.margin_unit = "N (W_M sqrt(N_h+1) + rho_M - max ||F_free||)";
  const std::string line = RunBudgetRefutation(data);
  if (!line.empty()) {
    const lyapunov::FleetVerdicts f = lyapunov::SummarizeFleet(*data.monitor);
    row.verdict = "REFUTED";
    row.reason = line;
    row.witness = {{"vehicle", f.budget_vehicle}, {"t", f.budget.t}, {"free_force_norm", f.budget.free_force_norm},
                   {"nn_cover", f.budget.nn_cover}, {"rho_M", f.budget.rho_max}};
    row.replay = Command(data, "lyapunov") + "   # lyapunov.json: assumptions.budget_test";
  }
  return row;
}

/// The certified O4 rows, the run's budget test after the last O4.nn_budget row.
void AddO4(const ReportData& data, std::vector<VerdictRow>&& certified, std::vector<VerdictRow>* rows) {
  std::size_t at = certified.size();
  for (std::size_t i = 0; i < certified.size(); ++i) {
    if (certified[i].id.rfind(verification::recipe::kO4NnBudget, 0) == 0) at = i + 1;
  }
  if (data.monitor) certified.insert(certified.begin() + static_cast<std::ptrdiff_t>(at), RunBudgetRow(data));
  for (auto& row : certified) rows->push_back(std::move(row));
}

void AddO5(const ReportData& data, std::vector<VerdictRow>* rows) {
  if (!data.monitor) {
    rows->push_back(NotRun("O5", "O5", data.monitor_absence));
    return;
  }
  rows->push_back(IdentityRow(data, true));
  rows->push_back(IdentityRow(data, false));
  rows->push_back(EnvelopeRow(data));
  rows->push_back(A0Row(data));
  rows->push_back(SaturationRow(data));
}

}  // namespace

std::vector<VerdictRow> CollectAdversaryVerdicts(const ReportData& data);  // report_adversary.cpp

std::string VerdictWords(const VerdictRow& row) {
  if (row.verdict == kNotRun) return kNotRun;
  const std::string word =
      VerdictDisplay(ParseVerdict(row.verdict), row.sampled ? Evidence::kSampled : Evidence::kRigorous);
  return row.given.empty() ? word : word + " " + row.given;
}

bool ShowsReason(const VerdictRow& row) {
  return row.verdict == "INCONCLUSIVE" || row.verdict == kNotRun || row.verdict == "REFUTED";
}

std::string GroupTitle(const std::string& group) {
  static const std::map<std::string, std::string> titles = {
      {"O1", "scalar lemmas of the bound chain (§5)"},
      {"O2", "output transformation over the attitude envelope (§2)"},
      {"O3", "saturation bound: no commanded torque beyond its limit (§4)"},
      {"O4", "ultimate bound of the Lyapunov analysis (§5)"},
      {"O5", "trajectory checks on this run (§3, §5)"},
      {"O6", "adversarial consistency of the worst case found (§7)"},
      {"O7", "region certificate of the SIMPLIFIED core loop (§6)"},
      {"O8", "invariant box of the internal dynamics: A0 (§6.10)"}};
  const auto it = titles.find(group);
  return it == titles.end() ? group : it->second;
}

std::vector<verification::StoredObligation> CertificateObligations(const ReportData& data,
                                                                   const std::string& recipe) {
  std::vector<verification::StoredObligation> out;
  if (!data.certificate) return out;
  for (auto& o : verification::StoredObligationsOf(*data.certificate)) {
    if (o.recipe == recipe) out.push_back(std::move(o));
  }
  return out;
}

std::string RunBudgetRefutation(const ReportData& data) {
  if (!data.monitor) return "";
  const lyapunov::FleetVerdicts f = lyapunov::SummarizeFleet(*data.monitor);
  if (f.budget_vehicle.empty()) return "";
  return "A_NN with A_rho's budget REFUTED by the run for every W with ||W||_F <= W_M (sampled): " +
         f.budget.Text(f.budget_vehicle);
}

bool RestsOnNn(const verification::StoredObligation& o) {
  if (o.recipe == verification::recipe::kO4NnBudget) return true;
  for (const json& h : o.entry.value("hypotheses", json::array())) {
    if (h.is_object() && h.value("name", "") == "A_NN") return true;
  }
  return false;
}

std::vector<VerdictRow> CollectVerdicts(const ReportData& data) {
  std::vector<VerdictRow> rows;
  std::map<std::string, std::vector<VerdictRow>> certified;
  const std::string refutation = RunBudgetRefutation(data);
  if (data.certificate) {
    const auto stored = verification::StoredObligationsOf(*data.certificate);
    for (std::size_t i = 0; i < stored.size(); ++i) {
      const verification::StoredObligation& o = stored[i];
      VerdictRow row = FromCertificate(data, o, i);
      if (!refutation.empty() && row.verdict == "PROVED" && RestsOnNn(o)) {  // never shown as holding
        row.verdict = "INCONCLUSIVE";
        row.given.clear();
        row.reason = "certified PROVED, but it states or rests on A_NN, which the full run refutes: " + refutation;
      }
      certified[row.group].push_back(std::move(row));
    }
  }
  for (const std::string group : {"O1", "O2", "O3", "O4", "O5", "O6", "O7", "O8"}) {
    if (group == "O5") {
      AddO5(data, &rows);
    } else if (group == "O6") {
      for (auto& row : CollectAdversaryVerdicts(data)) rows.push_back(std::move(row));
    } else if (group == std::string("O4")) {  // the run's budget test also without a certificate
      if (!data.certificate) certified[group].push_back(NotRun(group, group, data.certificate_absence));
      AddO4(data, std::move(certified[group]), &rows);
    } else if (!data.certificate) {
      rows.push_back(NotRun(group, group, data.certificate_absence));
    } else {
      for (auto& row : certified[group]) rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::vector<GroupVerdict> SummariseGroups(const std::vector<VerdictRow>& rows) {
  std::vector<GroupVerdict> out;
  for (const VerdictRow& row : rows) {
    if (out.empty() || out.back().group != row.group) {
      out.push_back({row.group, GroupTitle(row.group), "PROVED", 0});
    }
    GroupVerdict& g = out.back();
    g.verdict = Worst(g.verdict, row.verdict);
    g.rows++;
  }
  return out;
}

std::string OutputPath(const ReportData& data, const std::string& relative) {
  std::string dir = data.options.out_dir;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir + "/" + relative;
}

std::string Command(const ReportData& data, const std::string& subcommand, const std::string& extra) {
  std::string cmd = "./auvform " + subcommand;
  if (!data.options.scenario_argument.empty()) cmd += " " + ShellWord(data.options.scenario_argument);
  if (!extra.empty()) cmd += " " + extra;
  return cmd;
}

}  // namespace report
}  // namespace auvform
