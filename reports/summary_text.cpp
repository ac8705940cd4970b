// summary.md, the terminal summary and the key figures shared with index.html.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "reports/html_page.hpp"
#include "reports/report_text.hpp"

namespace auvform {
namespace report {
namespace {

using nlohmann::json;

double LateMax(const AblationVariant& v) {
  double m = NAN;
  const auto& rec = *v.result.recorder;
  for (std::size_t i = 0; i < rec.vehicle_names().size(); ++i) {
    const auto& late = rec.stats(static_cast<int>(i)).late_error_max;
    if (late) m = std::isnan(m) ? *late : std::max(m, *late);
  }
  return m;
}

std::string SemiGlobal(const ReportData& d) {
  for (const auto& o : CertificateObligations(d, verification::recipe::kO4UltimateBound)) {
    const verification::O4Claims c = o.o4_claims();
    return "c ≤ " + Num(c.c.hi) + " W vs min λ·min k_p ≥ " + Num(c.threshold.lo) + " W: " +
           (c.criterion == Tribool::kTrue    ? "holds (certified)"
            : c.criterion == Tribool::kFalse ? "FAILS (certified: the theorem does not apply to these gains)"
                                             : "undecided in interval arithmetic (the enclosures overlap)");
  }
  if (d.monitor && !d.monitor->vehicles.empty()) {  // lyapunov's word for its floating-point check
    const auto& sg = d.monitor->vehicles.front().semi_global;
    return "c = " + Num(sg.bounds.c) + " W vs min λ·min k_p = " + Num(sg.bounds.threshold) + " W: semi_global " +
           VerdictDisplay(sg.verdict, Evidence::kFloatingPoint);
  }
  return "not computed (auvform verify / auvform lyapunov)";
}

/// Text for a Markdown table cell: | escaped, no line breaks.
std::string Cell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string Pad(const std::string& s, std::size_t width) {
  std::size_t chars = 0;
  for (const unsigned char ch : s) chars += (ch & 0xC0) != 0x80;
  return chars >= width ? s : s + std::string(width - chars, ' ');
}

}  // namespace

std::vector<std::pair<std::string, std::string>> KeyFigures(const ReportContent& c) {
  const ReportData& d = *c.data;
  std::vector<std::pair<std::string, std::string>> out;
  const auto& full = d.runs.front();
  const auto& rec = *full.result.recorder;
  std::string per;
  double settle = 0.0;
  bool settled = true;
  Eigen::Vector3d peak = Eigen::Vector3d::Zero();
  double saturated = 0.0;
  for (std::size_t i = 0; i < rec.vehicle_names().size(); ++i) {
    const VehicleRunStats& s = rec.stats(static_cast<int>(i));
    per += (i ? ", " : "") + rec.vehicle_names()[i] + " " + (s.late_error_max ? Num(*s.late_error_max, 3) : "n/a");
    if (s.settle_time) settle = std::max(settle, *s.settle_time); else settled = false;
    peak = peak.cwiseMax(s.peak_tau_commanded);
    saturated += s.saturated_time.sum();
  }
  out.push_back({"late formation error max_i ‖e_i‖ (t ≥ " + Num(0.5 * d.scenario.integrator.t_final) + " s), full controller",
                 Num(LateMax(full)) + " m (" + per + ")"});
  for (std::size_t v = 1; v < d.runs.size(); ++v) {
    out.push_back({"late formation error, " + d.runs[v].description, Num(LateMax(d.runs[v])) + " m"});
  }
  out.push_back({"settle time (every ‖e_i‖ < 0.5 m from then on)", settled ? Num(settle) + " s" : "not settled"});
  const Eigen::Vector3d lim = d.scenario.fleet.front().limits.AsVector();
  out.push_back({"peak commanded |τ_u|, |τ_q|, |τ_r| (limits)", Num(peak[0]) + " N, " + Num(peak[1]) + " N·m, " + Num(peak[2]) +
                                                                  " N·m (" + Num(lim[0]) + " N, " + Num(lim[1]) + " N·m, " +
                                                                  Num(lim[2]) + " N·m)"});
  out.push_back({"time saturated (sum over vehicles and channels)", Num(saturated) + " s"});
  if (d.monitor) {
    double theta = 0.0;
    for (const auto& v : d.monitor->vehicles) theta = std::max(theta, v.a0.theta.value);
    out.push_back({"max |θ|", Num(theta) + " rad"});
  }
  out.push_back({"semi-global condition of §5", SemiGlobal(d)});
  for (const auto& o : CertificateObligations(d, verification::recipe::kO3Box)) {
    if (!o.IsUngroupedO3()) continue;
    const verification::O3Details det = o.o3_details();
    out.push_back({"O3 certified sup |τ_c| (" + o.id + ")",
                   Num(det.certified_sup) + " vs limit " + Num(det.tau_limit)});
  }
  for (const auto& o : CertificateObligations(d, verification::recipe::kO7Core)) {
    const verification::O7Level m2 = o.o7_claims().m2;
    out.push_back({"O7 ultimate |e| of the simplified core loop (" + o.id + ")",
                   m2.certified ? Num(m2.error_bound) + " m" : "not certified"});
  }
  if (d.adversary) {
    const json& r = d.adversary->result;
    const adversary::O6Result& o6 = d.adversary->o6;
    out.push_back({"worst-case disturbance J* (O6, §7)",
                   Num(o6.J) + " m² vs " + Num(r.value("nominal_J", NAN)) +
                       " m² under the scenario's own disturbance; O6 bound " +
                       (o6.verdict != Verdict::kInconclusive ? Num(o6.bound) + " m²" : "none")});
    out.push_back({"worst-case search (Ipopt, §7.4)", IpoptConvergenceText(r)});
  }
  double total = 0.0;
  for (const auto& t : d.timings) total += t.seconds;
  out.push_back({"wall time of the four stages (figures and files not included)", Duration(total)});
  return out;
}

std::string IpoptConvergenceText(const json& adversary) {
  const json starts = adversary.value("ipopt_starts", json::array());
  if (starts.empty()) return "Ipopt did not run";
  int converged = 0;
  double smallest = INFINITY;
  std::string status;
  for (const json& s : starts) {  // the smallest dual infeasibility among the starts that stopped short
    if (s.value("success", false)) {
      ++converged;
      continue;
    }
    const auto du = s.find("final_dual_infeasibility");
    if (du != s.end() && du->is_number()) smallest = std::min(smallest, du->get<double>());
    status = s.value("status", std::string("?"));
  }
  const std::string of = std::to_string(starts.size()) + " start" + (starts.size() == 1 ? "" : "s");
  const std::string tol = adversary.contains("ipopt_options") ? Num(adversary["ipopt_options"].value("tol", NAN)) : "?";
  if (converged == static_cast<int>(starts.size())) {
    return "converged in " + std::string(starts.size() == 1 ? "its only start" : "all " + of) + " (tol " + tol + ")";
  }
  return "not converged in " + std::to_string(static_cast<int>(starts.size()) - converged) + " of " + of + " (" +
         status + "; smallest final dual infeasibility " + (std::isfinite(smallest) ? Num(smallest) : "-") +
         ", tol " + tol + "): J* is the best point found, a lower bound on the worst case";
}

std::string RenderSummaryMarkdown(const ReportContent& c) {
  const ReportData& d = *c.data;
  std::string m = "# Stability report: " + d.scenario.name + "\n\n";
  m += "docs/theory.md §§2–8 are a reconstruction of the paper (only its eqs. 1–6 survive).\n\n";
  m += "Scenario `" + d.scenario.display_path + "`, SHA-256 `" + d.scenario.hash + "`, seed " + std::to_string(d.scenario.seed) +
       (d.options.quick ? ", **--quick** (horizon " + Num(d.scenario.integrator.t_final) + " s)" : std::string()) + ".\n\n";
  m += "## Verdicts\n\n| obligation | statement | verdict |\n|---|---|---|\n";
  for (const GroupVerdict& g : c.groups) m += "| " + g.group + " | " + Cell(g.title) + " | **" + g.verdict + "** |\n";
  m += "\n| id | verdict | margin | method | time | why (INCONCLUSIVE, NOT RUN, REFUTED) |\n"
       "|---|---|---|---|---|---|\n";
  for (const VerdictRow& r : c.verdicts) {
    m += "| `" + r.id + "` | **" + Cell(VerdictWords(r)) + "** | " +
         Cell(std::isnan(r.margin) ? std::string("—") : Num(r.margin) + " " + r.margin_unit) + " | " + Cell(r.method) + " | " +
         (r.verdict == kNotRun ? std::string("—") : Duration(r.seconds)) + " | " +
         (ShowsReason(r) ? Cell(r.reason) : std::string()) + " |\n";
  }
  for (const VerdictRow& r : c.verdicts) {
    if (r.verdict != "REFUTED") continue;
    m += "\n**" + r.id + " " + VerdictWords(r) + "** — " + r.reason + "  \nWitness: `" + (r.witness.is_null() ? "-" : r.witness.dump()) +
         "`  \nReplay: `" + r.replay + "`\n";
  }
  m += "\n## Key figures\n\n| quantity | value |\n|---|---|\n";
  for (const auto& [label, value] : KeyFigures(c)) m += "| " + Cell(label) + " | " + Cell(value) + " |\n";
  m += "\nReproduce: `" + d.reproduce_command + "`\n";
  return m;
}

std::string RenderTerminalSummary(const ReportContent& c, const std::string& index_path) {
  std::string t = Pad("obligation", 26) + Pad("verdict", 24) + "margin\n";
  for (const VerdictRow& r : c.verdicts) {
    t += Pad(r.id, 26) + Pad(VerdictWords(r), 24) +
         (std::isnan(r.margin) ? std::string("-") : Num(r.margin) + " " + r.margin_unit) + "\n";
    // Every INCONCLUSIVE and NOT RUN says why, on the line under it (a REFUTED's witness is in summary.md).
    if (r.verdict == "INCONCLUSIVE" || r.verdict == kNotRun) t += Pad("", 26) + "why: " + r.reason + "\n";
  }
  t += "\n";
  for (const auto& [label, value] : KeyFigures(c)) t += label + ": " + value + "\n";
  t += "\nreport: " + index_path + "\n";
  return t;
}

}  // namespace report
}  // namespace auvform
