// The theorem's bounds against what simulation found, and the assumptions measured on the
// run (theory §5, O4, O5, O7 of §6).
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/verdict.hpp"
#include "reports/report_facts.hpp"
#include "reports/report_text.hpp"

namespace auvform {
namespace report {

using nlohmann::json;

namespace {



/// max over vehicles of the late max |e_k| (monitor) or ‖e‖ (recorder) [m], NaN if none.
double LateError(const ReportData& data, std::string* what) {
  if (data.monitor) {
    double m = kNaN;
    for (const auto& v : data.monitor->vehicles) {
      if (v.late_window_reached) m = std::isnan(m) ? v.late_abs_error.maxCoeff() : std::max(m, v.late_abs_error.maxCoeff());
    }
    *what = "max_i,k |e_k,i(t)| over t >= t_final/2 (simulation)";
    return m;
  }
  double m = kNaN;
  const auto& rec = *data.runs.front().result.recorder;
  for (std::size_t i = 0; i < rec.vehicle_names().size(); ++i) {
    const auto& late = rec.stats(static_cast<int>(i)).late_error_max;
    if (late) m = std::isnan(m) ? *late : std::max(m, *late);
  }
  *what = "max_i ||e_i(t)|| over t >= t_final/2 (simulation)";
  return m;
}

void AddO3Rows(const ReportData& data, std::vector<TightnessRow>* rows) {
  static const char* const kUnits[3] = {"N", "N·m", "N·m"};
  const auto& rec = *data.runs.front().result.recorder;
  for (const auto& o : CertificateObligations(data, verification::recipe::kO3Box)) {
    const int k = o.o3_inputs().channel;
    const verification::O3Details d = o.o3_details();
    double peak = 0.0;
    for (std::size_t i = 0; i < rec.vehicle_names().size(); ++i) {
      peak = std::max(peak, rec.stats(static_cast<int>(i)).peak_tau_commanded[k]);
    }
    const double sup = d.certified_sup;
    rows->push_back({"sup |τ_c," + std::string(1, "uqr"[k]) + "| over the attitude envelope and the τ_ζ,c box (" +
                         o.id + "), limit τ̄ = " + Num(d.tau_limit) + " " + kUnits[k],
                     Num(sup) + " " + kUnits[k], Num(peak) + " " + kUnits[k] + " (peak |τ_c| of the run)",
                     peak / sup, "certificate.json (O3, rigorous) and trajectory.csv"});
  }
}

void AddO7Rows(const ReportData& data, double late, const std::string& late_what,
               std::vector<TightnessRow>* rows) {
  for (const auto& o : CertificateObligations(data, verification::recipe::kO7Core)) {
    const verification::O7Level c = o.o7_claims().m2;
    const bool certified = c.certified;
    TightnessRow row{"ultimate |e| of the SIMPLIFIED core loop, arccosh(exp(ℓ/k_p)) with m = m₂ (" +
                         o.id + ")",
                     certified ? Num(c.error_bound) + " m"
                               : "none: no level below ℓ_box was certified (" + std::string(VerdictName(o.verdict)) + ")",
                     Num(late) + " m, " + late_what, kNaN,
                     "certificate.json (O7: one axis, nominal model, NN off; not a bound on the full loop)"};
    if (certified) row.ratio = late / c.error_bound;
    rows->push_back(row);
  }
}

}  // namespace

UltimateBound FindUltimateBound(const ReportData& data) {
  UltimateBound b;
  if (!data.certificate) {
    b.reason = "verification did not run (" + data.certificate_absence.reason + ")";
    return b;
  }
  const auto o4 = CertificateObligations(data, verification::recipe::kO4UltimateBound);
  if (o4.empty()) {
    b.reason = "the certificate has no O4 obligation";
    return b;
  }
  const std::string refutation = RunBudgetRefutation(data);
  for (const auto& o : o4) {
    if (o.verdict == Verdict::kProved && !refutation.empty() && RestsOnNn(o)) {  // not certified for this run
      b.reason = o.id + " is PROVED given A_NN, which the full run refutes: " + refutation;
      return b;
    }
    const verification::O4Claims claims = o.o4_claims();
    if (o.verdict != Verdict::kProved || !claims.e_inf) {
      const verification::O4Details d = o.o4_details();
      b.available = false;
      b.reason = o.id + " is " + VerdictName(o.verdict);
      if (claims.criterion != Tribool::kTrue) {
        b.reason += ": c = " + Num(claims.c.hi) + " W ≥ min λ·min k_p = " + Num(claims.threshold.lo) +
                    " W (semi-global condition fails)";
      } else if (!d.note.empty()) {
        b.reason += ": " + d.note;
      } else if (!d.reason.empty()) {
        b.reason += ": " + d.reason;
      }
      return b;
    }
    for (int k = 0; k < 3; ++k) b.e_inf[k] = std::max(b.e_inf[k], (*claims.e_inf)[k].hi);
    b.available = true;
  }
  b.error_norm = b.e_inf.norm();
  return b;
}

std::vector<TightnessRow> CollectAdversaryTightness(const ReportData& data);  // report_adversary.cpp

WindowMeeting MeetWindowBound(const std::vector<verification::StoredObligation>& o4s, double found) {
  WindowMeeting m;
  m.found = found;
  if (o4s.empty()) {
    m.text = "none: the certificate has no O4 obligation";
    return m;
  }
  bool proved = true;
  std::string not_proved;
  for (const auto& o : o4s) {
    const verification::O4Claims c = o.o4_claims();
    if (!c.e_bound_window) {
      m.kind = MeetingKind::kNoBound;
      m.text = "none: " + o.id + " states no e_bound_window (" +
               (c.level_certified.value_or(false) ? std::string("no adversary window in its inputs")
                                                  : std::string("no certified level {V <= V_bar}")) + ")";
      return m;
    }
    m.bound = std::max(m.bound, c.e_bound_window->hi);
    if (o.verdict != Verdict::kProved) {
      proved = false;
      if (not_proved.empty()) not_proved = o.id + " is " + VerdictName(o.verdict);
    }
  }
  const bool beyond = found > m.bound;
  m.kind = proved ? (beyond ? MeetingKind::kBug : MeetingKind::kCertified)
                  : (beyond ? MeetingKind::kContradicted : MeetingKind::kConditional);
  m.text = Num(m.bound) + " m" + (proved ? " (certified: every O4 PROVED)" : " (not certified: " + not_proved + ")");
  return m;
}

TightnessRow CollectWindowTightness(const ReportData& data) {
  TightnessRow row{"max_i ‖e_i‖ over the adversary window against O4's e_bound_window (the envelope at the "
                   "window's start)", "", "", kNaN, "certificate.json (O4 e_bound_window) and the adversary's worst case"};
  if (!data.adversary) {
    row.bound = data.certificate ? "—" : "none: verification did not run";
    row.found = "not computed (" + data.adversary_absence.command + ")";
    return row;
  }
  const AdversarySection& a = *data.adversary;
  const double found = a.worst_window_max_error;
  const WindowMeeting m = data.certificate
                              ? MeetWindowBound(CertificateObligations(data, verification::recipe::kO4UltimateBound), found)
                              : WindowMeeting{MeetingKind::kNoBound, 0.0, found, "none: verification did not run"};
  row.bound = m.text;
  row.found = Num(found) + " m in [" + Num(a.window_start) + ", " + Num(a.horizon) + "] s (worst case found)";
  if (m.kind != MeetingKind::kNoBound && found > 0.0) {
    row.ratio = found / m.bound;
    row.found += ", bound / found = " + Num(m.bound / found);
  }
  if (m.kind == MeetingKind::kBug) {
    row.bug = true;
    row.quantity = "BUG — a run beyond a certified bound whose hypotheses are all PROVED: " + row.quantity;
  } else if (m.kind == MeetingKind::kContradicted) {
    row.found += " — beyond the bound: a hypothesis of O4 fails on this run";
  }
  return row;
}


std::vector<TightnessRow> CollectTightness(const ReportData& data) {
  std::vector<TightnessRow> rows;
  std::string late_what;
  const double late = LateError(data, &late_what);
  const UltimateBound b = FindUltimateBound(data);
  TightnessRow o4{"ultimate error bound max_k e_∞,k of the §5 theorem (O4)",
                  b.available ? Num(b.e_inf.maxCoeff()) + " m" : "none: " + b.reason,
                  Num(late) + " m, " + late_what, b.available ? late / b.e_inf.maxCoeff() : kNaN,
                  "certificate.json (O4, rigorous) and the full run"};
  rows.push_back(o4);
  if (data.monitor && !b.available) {
    double formal = 0.0;
    for (const auto& v : data.monitor->vehicles) formal = std::max(formal, v.semi_global.formal_e_inf.maxCoeff());
    rows.push_back({"formal e_∞ at the initial level V̄₀ — NOT implied by the theorem here, for scale only",
                    Num(formal) + " m (formal)", Num(late) + " m", late / formal, "lyapunov.json formal_bounds"});
  }
  AddO7Rows(data, late, late_what, &rows);
  AddO3Rows(data, &rows);
  for (auto& row : CollectAdversaryTightness(data)) rows.push_back(std::move(row));
  rows.push_back(CollectWindowTightness(data));
  return rows;
}

std::vector<AssumptionRow> CollectAssumptions(const ReportData& data) {
  std::vector<AssumptionRow> rows;
  if (!data.monitor) return rows;
  auto status = [](bool held) { return VerdictDisplay(held ? Verdict::kNotRefuted : Verdict::kRefuted, Evidence::kSampled); };
  for (const auto& v : data.monitor->vehicles) {
    const auto& a = v.assumptions;
    rows.push_back({v.name, "A0: |θ| < π/2", "max |θ| = " + Num(v.a0.theta.value) + " rad at t = " + Num(v.a0.theta.t) + " s",
                    "< π/2 = 1.571 rad", status(v.a0.theta.value < 0.5 * M_PI && v.a0.held)});
    rows.push_back({v.name, "A0: v, w bounded", "max |v| = " + Num(v.a0.v.value) + " m/s, max |w| = " + Num(v.a0.w.value) + " m/s",
                    "bounded (run completed)", status(v.a0.held)});
    rows.push_back({v.name, "H_sat: τ_s ≡ τ_c",
                    std::to_string(v.saturation.events.sum()) + (v.saturation.events.sum() == 1 ? " event, " : " events, ") +
                        Num(v.saturation.time.sum()) + " s saturated",
                    "no saturation", status(!v.saturation.any())});
    if (a.nn_fitted) {
      rows.push_back({v.name, "ideal weights ‖W*‖_F ≤ W_M (minimum-norm least-squares fit)", Num(a.w_star.frobenius),
                      "≤ W_M = " + Num(a.w_max), status(a.w_held)});
      rows.push_back({v.name, "NN approximation error ε_N achieved by W*",
                      Num(a.w_star.eps_n_inf) + " N (∞-norm), " + Num(a.w_star.eps_n_2) + " N (2-norm)",
                      "enters the residual bounded by ρ", "measured"});
      rows.push_back({v.name, "‖V̂(t_end)‖_F ≤ V_M", Num(a.v_final_norm), "≤ V_M = " + Num(a.v_max),
                      status(a.v_final_norm <= a.v_max)});
    }
    rows.push_back({v.name, "A_NN with A_ρ's budget: ‖F_free‖ ≤ W_M√(N_h+1) + ρ_M at every sample",
                    "largest ‖F_free‖ − W_M√(N_h+1) − ρ_M = " + Num(a.budget.excess) + " N at t = " + Num(a.budget.t) +
                        " s (‖F_free‖ = " + Num(a.budget.free_force_norm) + " N)",
                    "≤ W_M√(N_h+1) + ρ_M = " + Num(a.budget.nn_cover) + " N + " + Num(a.budget.rho_max) + " N",
                    status(!a.budget.refutes)});
    rows.push_back({v.name, "residual + disturbance ≤ ρ_M",
                    "needed ρ = " + Num(a.rho_needed) + " N at t = " + Num(a.rho_needed_time) + " s (" +
                        Num(a.rho_needed_late) + " N over the late half)" +
                        (a.nn_fitted ? ", with the best fit satisfying ‖W‖_F ≤ W_M" : ", NN off: all of F"),
                    "≤ ρ_M = " + Num(a.rho_max) + " N (robust term on)", status(a.rho_held)});
    rows.push_back({v.name, "samples inside Ω̄ = {|e_k| ≤ ē, |r_k| ≤ r̄}",
                    Num(100.0 * a.omega_fraction) + " % (ē = " + Num(a.omega.e_bar) + " m, r̄ = " + Num(a.omega.r_bar) +
                        " m/s, box of " + a.omega.source + ")",
                    "100 %", status(a.omega_held)});
  }
  return rows;
}

}  // namespace report
}  // namespace auvform
