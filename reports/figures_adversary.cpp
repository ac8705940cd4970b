// The adversarial part of the report (theory §7, O6): its verdict row, its tightness rows
// and the figure of the worst-case disturbance next to the nominal one.
#include <algorithm>
#include <cmath>
#include <limits>

#include "reports/figures.hpp"
#include "reports/report_facts.hpp"
#include "reports/report_text.hpp"

namespace auvform {
namespace report {

using nlohmann::json;

namespace {


double Number(const json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : kNaN;
}

}  // namespace

std::vector<VerdictRow> CollectAdversaryVerdicts(const ReportData& data) {
  VerdictRow row;
  row.group = "O6";
  row.id = "O6";
  if (!data.adversary) {
    row.verdict = kNotRun;
    row.margin = kNaN;
    row.reason = "not in this report: " + data.adversary_absence.reason + " (produced by `" +
                 data.adversary_absence.command + "`)";
    return {row};
  }
  const json& r = data.adversary->result;
  const adversary::O6Result& o6 = data.adversary->o6;
  const bool has_bound = o6.verdict != Verdict::kInconclusive;
  row.verdict = VerdictName(o6.verdict);
  row.sampled = true;
  row.statement = o6.statement;
  row.reason = o6.reason;
  row.arithmetic = o6.arithmetic;
  row.hypothesis = o6.hypothesis;
  row.method = "worst case of a budgeted search (Ipopt multi-start with exact AutoDiff gradients; random, "
               "Nelder-Mead, CRS2 and ESCH at the same budget) against the envelope bound B of §5";
  row.seconds = r.value("wall_time", 0.0);
  row.margin = has_bound ? o6.margin : kNaN;
  row.margin_unit = "m² (B − J*)";
  if (row.verdict == "REFUTED") {
    row.witness = {{"csv", OutputPath(data, data.adversary->witness_file)},
                   {"sidecar", OutputPath(data, data.adversary->witness_sidecar_file)},
                   {"J_star", o6.J},
                   {"bound", has_bound ? json(o6.bound) : json()},
                   {"witness_saturated", o6.witness_saturated},
                   {"witness_needs_rho_above_rho_max", o6.witness_needs_rho_above_max}};
    const std::string scenario = data.options.scenario_argument.empty() ? "scenarios/paper_default.yaml"
                                                                        : data.options.scenario_argument;
    row.replay = "./auvform replay " + ShellWord(scenario) + " " +
                 ShellWord(OutputPath(data, data.adversary->witness_file)) +
                 "   # re-simulates the witness (its sidecar " + data.adversary->witness_sidecar_file +
                 " sits beside it) and checks J";
  }
  return {row};
}

std::vector<TightnessRow> CollectAdversaryTightness(const ReportData& data) {
  std::vector<TightnessRow> rows;
  if (!data.adversary) {
    rows.push_back({"O6: worst case J* found by the adversary against the envelope bound B",
                    "not computed", "not computed (" + data.adversary_absence.command + ")", kNaN, ""});
    return rows;
  }
  const json& r = data.adversary->result;
  const adversary::O6Result& o6 = data.adversary->o6;
  const double j_star = o6.J, bound = o6.verdict != Verdict::kInconclusive ? o6.bound : kNaN;
  rows.push_back({"O6: worst case J* (mean of Σ_i‖e_i‖² over the window) against the envelope bound B of §5",
                  std::isnan(bound) ? "none: " + o6.reason : Num(bound) + " m²",
                  Num(j_star) + " m² (worst case found)", std::isnan(bound) ? kNaN : j_star / bound,
                  "adversary.json (O6)"});
  const double nominal = Number(r, "nominal_J"), random = Number(r, "random_best_J");
  rows.push_back({"amplification by the worst case over the scenario's own disturbance (a comparison, not a bound)",
                  "nominal J = " + Num(nominal) + " m²", "J* = " + Num(j_star) + " m²", j_star / nominal,
                  "adversary.json"});
  if (!std::isnan(random)) {
    rows.push_back({"Ipopt against random search at the same budget of simulations (a comparison, not a bound)",
                    "random search J = " + Num(random) + " m²", "Ipopt J = " + Num(Number(r, "ipopt_best_J")) + " m²",
                    Number(r, "ipopt_best_J") / random, "adversary.json (comparison)"});
  }
  return rows;
}

namespace {

/// t, then per channel nominal and worst value, then Σ_i‖e_i‖² nominal and worst.
std::string DisturbanceData(const AdversarySection& a) {
  DataWriter w("t[s] then per channel nominal, worst; then sum_i||e_i||^2[m^2] nominal, worst");
  for (std::size_t r = 0; r < a.t.size(); ++r) {
    std::vector<double> row{a.t[r]};
    for (std::size_t c = 0; c < a.channel_labels.size(); ++c) {
      row.push_back(a.nominal_channel[c][r]);
      row.push_back(a.worst_channel[c][r]);
    }
    row.push_back(std::max(a.nominal_error[r], 1e-12));
    row.push_back(std::max(a.worst_error[r], 1e-12));
    w.Row(row);
  }
  return w.text();
}

/// The panel of channel `kind` (u, v, w, q, r): nominal (dotted) and worst (solid) of every
/// vehicle searched on it, and its bounds ±d̄ (the largest over those vehicles).
std::string ChannelPanel(const AdversarySection& a, int kind) {
  static const char* const kNames[5] = {"u", "v", "w", "q", "r"};
  const std::string unit = kind < 3 ? "N" : "N·m";
  double bound = 0.0;
  std::string plot;
  int shown = 0;
  for (std::size_t c = 0; c < a.channel_labels.size(); ++c) {
    if (a.channel_kinds[c] != kind) continue;
    bound = std::max(bound, a.channel_bounds[c]);
    const std::string color = VehicleColor(shown++);
    plot += std::string(plot.empty() ? "" : ", \\\n  ") + "'disturbance.dat' using 1:" + std::to_string(2 + 2 * c) +
            " with lines lw 1 dt 3 lc rgb '" + color + "' title " + Enh("nominal " + a.channel_labels[c]) +
            ", \\\n  'disturbance.dat' using 1:" + std::to_string(3 + 2 * c) + " with lines lw 2 lc rgb '" + color +
            "' title " + Enh("worst " + a.channel_labels[c]);
  }
  const std::string ylabel = "τ_{w," + std::string(kNames[kind]) + "} [" + unit + "]";
  return "set title " + Enh("channel " + std::string(kNames[kind]) + ": the adversary acts on [" + Num(a.attack_start) +
                            ", " + Num(a.horizon) + "] s; grey: the window of J") +
         " font ',11'\nset ylabel " + Enh(ylabel) + "\nset yrange [" + Num(-1.25 * bound, 8) + ":" +
         Num(1.25 * bound, 8) + "]\nplot " + plot + ", \\\n  " + Num(bound, 10) +
         " with lines lw 1.2 dt 2 lc rgb '#b2182b' title " + Enh("bounds ±d̄ = ±" + Num(bound) + " " + unit) +
         ", \\\n  " + Num(-bound, 10) + " with lines lw 1.2 dt 2 lc rgb '#b2182b' notitle\n";
}

}  // namespace

FigureSlot MakeDisturbanceFigure(const ReportData& data) {
  FigureSlot slot{"disturbance", "Worst-case disturbance next to the nominal one, and the errors they cause", Absence{}};
  if (!data.adversary) {
    slot.content = data.adversary_absence;
    return slot;
  }
  const AdversarySection& a = *data.adversary;
  Figure f;
  f.id = slot.id;
  f.title = "Worst-case disturbance found by the adversary (docs/theory.md §7) and the errors it causes";
  std::vector<int> kinds;  // the searched channels u..r, one panel each
  for (int k = 0; k < 5; ++k) {
    if (std::find(a.channel_kinds.begin(), a.channel_kinds.end(), k) != a.channel_kinds.end()) kinds.push_back(k);
  }
  static const char* const kNames[5] = {"u", "v", "w", "q", "r"};
  f.axis_labels = {"t [s]"};  // as each panel draws them (ChannelPanel)
  for (int k : kinds) f.axis_labels.push_back("τ_{w," + std::string(kNames[k]) + "} [" + (k < 3 ? "N" : "N·m") + "]");
  f.axis_labels.push_back("Σ_i ‖e_i‖^2 [m^2]");
  f.width = 1000;
  f.height = 330 * static_cast<int>(kinds.size() + 1) + 100;
  f.data_files.push_back({"disturbance.dat", DisturbanceData(a)});
  const std::size_t nc = a.channel_labels.size();
  const std::string window = "set object 1 rect from " + Num(a.window_start, 8) + ", graph 0 to " + Num(a.horizon, 8) +
                             ", graph 1 behind fc rgb '#e8e8e8' fs solid 1.0 noborder\n";
  const std::string e0 = std::to_string(2 + 2 * nc), e1 = std::to_string(3 + 2 * nc);
  // From as long before the attack as the attack lasts (at least 20 s shown).
  const double x0 = std::max(0.0, std::min(a.attack_start - (a.horizon - a.attack_start), a.horizon - 20.0));
  f.script = "set multiplot layout " + std::to_string(kinds.size() + 1) + ",1 title " + Enh(f.title) +
             " font ',13'\nset xlabel 't [s]'\nset grid\n"
             "set key outside right top box opaque font ',9'\nset lmargin 12\nset rmargin 40\n"
             "set xrange [" + Num(x0, 8) + ":" + Num(a.horizon, 8) + "]\n" + window;
  for (int k : kinds) f.script += ChannelPanel(a, k);
  f.script += "set title 'the formation error it causes' font ',11'\nset ylabel 'Σ_i ‖e_i‖^2 [m^2]'\n"
              "set autoscale y\nset logscale y\nset format y '10^{%L}'\n"
              "plot 'disturbance.dat' using 1:" + e0 + " with lines lw 1.5 lc rgb '#0072B2' title 'nominal disturbance', \\\n"
              "  'disturbance.dat' using 1:" + e1 + " with lines lw 2 lc rgb '#b2182b' title 'worst case found'\nunset multiplot\n";
  const double j_star = a.o6.J;
  f.caption = "One panel per disturbance channel the adversary searched (docs/theory.md §7): each searched "
              "vehicle's own signal (dotted) and the worst case found (solid, piecewise linear between its control "
              "points, within ±d̄ of that channel and its unit). Bottom: the sum over vehicles of the squared "
              "formation error under each. J (" + HtmlEscape(a.result.value("config", json::object()).value("objective", std::string("mean"))) +
              ") is taken over the grey window; J* = " + Num(j_star) +
              " m². Before the attack both runs coincide (the figure starts " + Num(a.attack_start - x0) +
              " s before it).";
  f.source = "worst_disturbance.csv (the witness) re-simulated with the trajectory recorder; nominal: trajectory.csv";
  slot.content = std::move(f);
  return slot;
}

}  // namespace report
}  // namespace auvform
