// The Lyapunov function against the theorem's envelope, and the adaptive estimates
// against their bounds (theory §4 projection, §5 envelope).
#include <algorithm>
#include <cmath>
#include <set>

#include "reports/figures.hpp"
#include "reports/trace_view.hpp"

namespace auvform {
namespace report {
namespace {

constexpr std::size_t kMaxAdaptationPoints = 4000;

/// The note drawn when no vehicle has an envelope.
std::string NoEnvelopeNote(const lyapunov::VehicleResult& v) {
  const auto& b = v.semi_global.bounds;
  if (b.exists != Tribool::kTrue) {
    return "No envelope V_{env}: the semi-global condition of §5 fails (c = " + Num(b.c) +
           " W ≥ min λ · min k_p = " + Num(b.threshold) + " W), so the theorem bounds nothing here";
  }
  return "No envelope V_{env}: " + EnhancedLiteral(v.envelope.reason);
}

}  // namespace

FigureSlot MakeLyapunovFigure(const ReportData& data) {
  FigureSlot slot{"lyapunov", "V_e against the theorem's envelope", Absence{}};
  if (!data.monitor) {
    slot.content = data.monitor_absence;
    return slot;
  }
  const auto& m = *data.monitor;
  Figure f;
  f.id = slot.id;
  f.title = "Computable Lyapunov part V_e(t) = ½rᵀMr + Σ_k k_{p,k} ln cosh e_k and the §5 envelope V_{env}(t)";
  bool any_envelope = false;
  for (const auto& v : m.vehicles) any_envelope = any_envelope || v.envelope.verdict != Verdict::kInconclusive;
  if (!any_envelope) f.title = "Computable Lyapunov part V_e(t) = ½rᵀMr + Σ_k k_{p,k} ln cosh e_k (no §5 envelope exists: see the note)";
  f.axis_labels = {"t [s]", "V_e, V_{env} [J]"};
  DataWriter w("t[s] then per vehicle V_e[J] V_env[J] (NaN: no envelope)");
  const std::size_t n = m.row_times.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + kMaxAdaptationPoints - 1) / kMaxAdaptationPoints);
  for (std::size_t r = 0; r < n; r += stride) {
    std::vector<double> row{m.row_times[r]};
    for (const auto& v : m.rows[r]) {
      row.push_back(std::max(v.v_e, 1e-12));
      row.push_back(v.v_env);
    }
    w.Row(row);
  }
  f.data_files.push_back({"lyapunov.dat", w.text()});
  std::string plot;
  for (std::size_t i = 0; i < m.vehicles.size(); ++i) {
    const auto& v = m.vehicles[i];
    const std::string color = VehicleColor(static_cast<int>(i));
    plot += std::string(i ? ", \\\n  " : "") + "'lyapunov.dat' using 1:" + std::to_string(2 + 2 * i) +
            " with lines lw 1.5 lc rgb '" + color + "' title " + Enh("V_e of " + EnhancedLiteral(v.name));
    if (v.envelope.verdict != Verdict::kInconclusive) {
      plot += ", \\\n  'lyapunov.dat' using 1:" + std::to_string(3 + 2 * i) + " with lines dt 2 lw 2 lc rgb '" +
              color + "' title " + Enh("envelope V_{env} of " + EnhancedLiteral(v.name));
    }
  }
  f.script = "set title " + Enh(f.title) + " font ',12'\nset xlabel 't [s]'\nset ylabel " +
             Enh(any_envelope ? "V_e, V_{env} [J]" : "V_e [J]") +
             "\nset logscale y\nset format y '10^{%L}'\nset grid\nset key at screen 0.5, screen 0.015 center bottom horizontal box opaque\nset bmargin 6\n";
  if (!any_envelope) {
    f.axis_labels = {"t [s]", "V_e [J]"};
    f.script += "set tmargin 5\nset title offset 0,1.5\nset label 1 " + Enh(NoEnvelopeNote(m.vehicles.front())) +
                " at graph 0, graph 1.04 left front font ',11' tc rgb '#8a4b00'\n";
  }
  f.script += "plot " + plot + "\n";
  f.caption = "Solid lines: the computable part V_e of the Lyapunov function of docs/theory.md §5 along the "
              "run, per vehicle (log scale). " +
              std::string(any_envelope
                              ? "Dashed lines: the finite-time envelope V_env(t) = V̄e^{−αt} + (c/α)(1 − e^{−αt}); "
                                "the theorem says each solid line stays below its dashed line while H_sat holds."
                              : "The theorem's envelope does not exist for these gains (the note on the figure "
                                "says why), so there is no curve to compare with: the run is shown for scale only.");
  f.source = "lyapunov.csv (NAME.V_e, NAME.V_env) of the Lyapunov monitor on the full run";
  slot.content = std::move(f);
  return slot;
}

FigureSlot MakeAdaptationFigure(const ReportData& data) {
  FigureSlot slot{"adaptation", "NN weight norms and ρ̂ against their bounds", Absence{}};
  const TraceView view(*data.runs.front().result.recorder);
  Figure f;
  f.id = slot.id;
  f.title = "Adaptive estimates against their projection bounds";
  f.axis_labels = {"t [s]", "‖Ŵ‖_F [N]", "‖V̂‖_F [-]", "ρ̂ [N]"};
  f.width = 1000;
  f.height = 900;
  DataWriter w("t[s] then per vehicle ||W_hat||_F[N] ||V_hat||_F[-] rho_hat[N]");
  std::vector<int> cols;
  for (int i = 0; i < view.vehicles(); ++i) cols.push_back(view.Index(i, "W_norm", "-"));
  for (const std::size_t r : SampleRows(view.rows(), kMaxAdaptationPoints)) {
    std::vector<double> row{view.Time(r)};
    for (const int c : cols) {
      for (int j = 0; j < 3; ++j) row.push_back(view.At(r, c + j));
    }
    w.Row(row);
  }
  f.data_files.push_back({"adaptation.dat", w.text()});
  struct Quantity {
    const char* label;
    const char* name;
    double VehicleControlConfig::*bound;
    const char* bound_name;
  };
  const Quantity q[3] = {{"‖Ŵ‖_F [N]", "‖Ŵ‖_F", &VehicleControlConfig::w_max, "W_M"},
                         {"‖V̂‖_F [-]", "‖V̂‖_F", &VehicleControlConfig::v_max, "V_M"},
                         {"ρ̂ [N]", "ρ̂", &VehicleControlConfig::rho_max, "ρ_M"}};
  f.script = "set multiplot layout 3,1 title " + Enh(f.title) + " font ',14'\nset xlabel 't [s]'\nset grid\n"
             "set key outside right top box opaque font ',10'\nset lmargin 12\nset rmargin 30\n";
  for (int j = 0; j < 3; ++j) {
    std::set<double> bounds;
    double peak = 0.0;
    for (const auto& v : data.scenario.formation.vehicles) bounds.insert(v.*(q[j].bound));
    std::string plot;
    for (int i = 0; i < view.vehicles(); ++i) {
      plot += std::string(i ? ", \\\n  " : "") + "'adaptation.dat' using 1:" + std::to_string(2 + 3 * i + j) +
              " with lines lw 1.5 lc rgb '" + VehicleColor(i) + "' title " + Quoted(view.name(i));
      for (std::size_t r = 0; r < view.rows(); ++r) peak = std::max(peak, view.At(r, cols[static_cast<std::size_t>(i)] + j));
    }
    for (const double b : bounds) {
      plot += ", \\\n  " + Num(b, 10) + " with lines dt 2 lw 2 lc rgb '#b2182b' title " +
              Enh(std::string("bound ") + q[j].bound_name + " = " + Num(b));
    }
    f.script += "set title " + Enh(std::string(q[j].name) + ": largest value " + Num(peak) + " (" +
                                      Num(100.0 * peak / *bounds.rbegin(), 3) + " % of " + q[j].bound_name + ")") +
                " font ',11'\nset ylabel " + Enh(q[j].label) + "\nset yrange [0:" + Num(1.08 * std::max(peak, *bounds.rbegin()), 8) +
                "]\nplot " + plot + "\n";
  }
  f.script += "unset multiplot\n";
  f.caption = "The Frobenius norms of the NN output weights Ŵ and input weights V̂, and the robust "
              "gain estimate ρ̂, per vehicle; the red dashed lines are the projection bounds W_M, "
              "V_M and ρ_M of docs/theory.md §4 (the estimates are kept inside them). Ŵ multiplies the "
              "dimensionless σ̄ to give a force, hence its unit N; V̂ has mixed units (shown as -).";
  f.source = "trajectory.csv (NAME.W_norm, NAME.V_norm, NAME.rho_hat) of the full controller";
  slot.content = std::move(f);
  return slot;
}

}  // namespace report
}  // namespace auvform
