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
               "Nelder-Mead and CRS2 at the same budget) against the envelope bound B of §5";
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

/// "N", "N·m" or "N or N·m" for the searched channels.
std::string ChannelUnit(const AdversarySection& a) {
  bool all_force = true, all_moment = true;
  for (const auto& label : a.channel_labels) {
    all_force = all_force && label.find("[N]") != std::string::npos;
    all_moment = all_moment && label.find("[N·m]") != std::string::npos;
  }
  return all_force ? "N" : all_moment ? "N·m" : "N or N·m";
}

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

/// Nominal (dotted) and worst (solid) per channel, and the bounds ±d̄.
std::string ChannelPlots(const AdversarySection& a, double bound, const std::string& unit) {
  std::string top;
  for (std::size_t c = 0; c < a.channel_labels.size(); ++c) {
    const std::string color = VehicleColor(static_cast<int>(c));
    top += std::string(c ? ", \\\n  " : "") + "'disturbance.dat' using 1:" + std::to_string(2 + 2 * c) +
           " with lines lw 1 dt 3 lc rgb '" + color + "' title 'nominal " + a.channel_labels[c] +
           "', \\\n  'disturbance.dat' using 1:" + std::to_string(3 + 2 * c) + " with lines lw 2 lc rgb '" + color +
           "' title 'worst case " + a.channel_labels[c] + "'";
  }
  return top + ", \\\n  " + Num(bound, 10) + " with lines lw 1.2 dt 2 lc rgb '#b2182b' title " +
         Enh("bounds ±d̄ = ±" + Num(bound) + " " + unit) + ", \\\n  " + Num(-bound, 10) +
         " with lines lw 1.2 dt 2 lc rgb '#b2182b' notitle";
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
  const std::string unit = ChannelUnit(a);
  const std::string ylabel = "τ_w [" + unit + "]";
  f.axis_labels = {"t [s]", ylabel, "Σ_i ‖e_i‖^2 [m^2]"};
  f.width = 1000;
  f.height = 860;
  f.data_files.push_back({"disturbance.dat", DisturbanceData(a)});
  const std::size_t nc = a.channel_labels.size();
  const std::string window = "set object 1 rect from " + Num(a.window_start, 8) + ", graph 0 to " + Num(a.horizon, 8) +
                             ", graph 1 behind fc rgb '#e8e8e8' fs solid 1.0 noborder\n";
  double bound = 0.0;
  for (const double b : a.channel_bounds) bound = std::max(bound, b);
  const std::string top = ChannelPlots(a, bound, unit);
  const std::string e0 = std::to_string(2 + 2 * nc), e1 = std::to_string(3 + 2 * nc);
  // From as long before the attack as the attack lasts (at least 20 s shown).
  const double x0 = std::max(0.0, std::min(a.attack_start - (a.horizon - a.attack_start), a.horizon - 20.0));
  f.script = "set multiplot layout 2,1 title " + Enh(f.title) + " font ',13'\nset xlabel 't [s]'\nset grid\n"
             "set key outside right top box opaque font ',10'\nset lmargin 12\nset rmargin 36\n"
             "set xrange [" + Num(x0, 8) + ":" + Num(a.horizon, 8) + "]\n" + window +
             "set title " + Enh("disturbance: the adversary acts on [" + Num(a.attack_start) + ", " + Num(a.horizon) +
                                   "] s; grey: the window of J") + " font ',11'\n"
             "set ylabel " + Enh(ylabel) + "\nset yrange [" + Num(-1.25 * bound, 8) + ":" + Num(1.25 * bound, 8) + "]\n"
             "plot " + top + "\nset title 'the formation error it causes' font ',11'\nset ylabel 'Σ_i ‖e_i‖^2 [m^2]'\n"
             "set autoscale y\nset logscale y\nset format y '10^{%L}'\n"
             "plot 'disturbance.dat' using 1:" + e0 + " with lines lw 1.5 lc rgb '#0072B2' title 'nominal disturbance', \\\n"
             "  'disturbance.dat' using 1:" + e1 + " with lines lw 2 lc rgb '#b2182b' title 'worst case found'\nunset multiplot\n";
  const double j_star = a.o6.J;
  f.caption = "Top: the disturbance channels the adversary searched (docs/theory.md §7), the scenario's own signal "
              "(dotted) and the worst case found (solid, piecewise linear between its control points, "
              "within ±d̄). Bottom: the sum over vehicles of the squared formation error under each. The "
              "objective J is the mean of that sum over the grey window; J* = " + Num(j_star) +
              " m². Before the attack both runs coincide (the figure starts " + Num(a.attack_start - x0) +
              " s before it).";
  f.source = "worst_disturbance.csv (the witness) re-simulated with the trajectory recorder; nominal: trajectory.csv";
  slot.content = std::move(f);
  return slot;
}

}  // namespace report
}  // namespace auvform
