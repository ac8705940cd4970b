// The motion figures of the report: 3-D trajectories, formation error, ablation.
#include <algorithm>
#include <cmath>

#include "reports/figures.hpp"
#include "reports/report_facts.hpp"
#include "reports/report_text.hpp"
#include "reports/trace_view.hpp"

namespace auvform {
namespace report {
namespace {

constexpr std::size_t kMaxMotionPoints = 2000;

const TrajectoryRecorder& FullRun(const ReportData& data) { return *data.runs.front().result.recorder; }

std::string TrajectorySource(const ReportData& data) {
  return "trajectory.csv (columns NAME.zeta_*, NAME.zeta_d_*, NAME.e_*) of the full controller";
}

/// Segments leader j → follower i at the last sample, for the formation shape.
std::string FormationLinks(const ReportData& data, const TraceView& view) {
  DataWriter links("x[m] y[m] z[m]: leader-follower links at the last sample");
  const std::size_t last = view.rows() - 1;
  auto point = [&](int i) {
    return std::vector<double>{view.At(last, view.Index(i, "zeta_x", "m")),
                               view.At(last, view.Index(i, "zeta_y", "m")),
                               view.At(last, view.Index(i, "zeta_z", "m"))};
  };
  for (int i = 0; i < view.vehicles(); ++i) {
    const int j = data.scenario.formation.vehicles[static_cast<std::size_t>(i)].leader;
    if (j < 0) continue;
    links.Row(point(j)).Row(point(i)).Break();
  }
  return links.text();
}

/// One data file per vehicle (ζ and ζ_d), the start points, and their splot clauses; the
/// first vehicle that follows the reference is returned in `reference_vehicle`.
std::string VehiclePaths(const ReportData& data, const TraceView& view, Figure* f, int* reference_vehicle) {
  const auto rows = SampleRows(view.rows(), kMaxMotionPoints);
  std::string plot;
  DataWriter starts("x[m] y[m] z[m]: zeta_i(0)");
  for (int i = 0; i < view.vehicles(); ++i) {
    DataWriter w("t[s] zeta_x[m] zeta_y[m] zeta_z[m] zeta_d_x[m] zeta_d_y[m] zeta_d_z[m] of " + view.name(i));
    const int zx = view.Index(i, "zeta_x", "m"), dx = view.Index(i, "zeta_d_x", "m");
    for (const std::size_t r : rows) {
      w.Row({view.Time(r), view.At(r, zx), view.At(r, zx + 1), view.At(r, zx + 2), view.At(r, dx), view.At(r, dx + 1),
             view.At(r, dx + 2)});
    }
    starts.Row({view.At(0, zx), view.At(0, zx + 1), view.At(0, zx + 2)});
    const std::string file = "trajectories-" + std::to_string(i) + ".dat";
    f->data_files.push_back({file, w.text()});
    plot += ", \\\n  '" + file + "' using 2:3:4 with lines lw 1.6 lc rgb '" + VehicleColor(i) + "' title " +
            Quoted(view.name(i));
    if (*reference_vehicle < 0 && data.scenario.formation.vehicles[static_cast<std::size_t>(i)].leader < 0) {
      *reference_vehicle = i;
    }
  }
  f->data_files.push_back({"trajectories-start.dat", starts.text()});
  return plot;
}

}  // namespace

FigureSlot MakeTrajectoryFigure(const ReportData& data) {
  FigureSlot slot{"trajectories", "Formation trajectories and the leader's reference", Absence{}};
  const TraceView view(FullRun(data));
  if (view.rows() < 2) {
    slot.content = Absence{"auvform simulate", "the run has fewer than two output samples"};
    return slot;
  }
  Figure f;
  f.id = slot.id;
  f.title = "Formation trajectories ζ_i(t) and the leader's reference ζ_r(t)";
  f.axis_labels = {"x [m]", "y [m]", "z [m] (positive down)"};
  f.width = 1000;
  f.height = 720;
  int reference_vehicle = -1;
  const std::string plot = VehiclePaths(data, view, &f, &reference_vehicle);
  f.data_files.push_back({"trajectories-links.dat", FormationLinks(data, view)});
  std::string ref;
  if (reference_vehicle >= 0) {
    ref = "'trajectories-" + std::to_string(reference_vehicle) +
          ".dat' using 5:6:7 with lines dt 2 lw 2.2 lc rgb '#000000' title 'reference ζ_r(t) of " +
          EnhancedLiteral(view.name(reference_vehicle)) + "'";
  }
  f.script = "set title " + Enh(f.title) + "\n" +
             "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m] (positive down)' rotate parallel\n"
             "set view 60, 35, 1.0, 1.15\nset zrange [*:*] reverse\nset ticslevel 0\nset grid\n"
             "set key at screen 0.01, screen 0.95 left top Left reverse box opaque font ',10' samplen 2\n"
             "set border 4095\n"
             "set lmargin 4\nset rmargin 2\n"
             "splot " + (ref.empty() ? std::string("1/0 notitle") : ref) + plot +
             ", \\\n  'trajectories-start.dat' using 1:2:3 with points pt 7 ps 1.2 lc rgb '#555555' title 'start ζ_i(0)'";
  const bool has_followers = std::any_of(data.scenario.formation.vehicles.begin(),
                                         data.scenario.formation.vehicles.end(),
                                         [](const auto& v) { return v.leader >= 0; });
  if (has_followers) {
    f.script += ", \\\n  'trajectories-links.dat' using 1:2:3 with linespoints lw 1 dt 3 pt 6 ps 1 "
                "lc rgb '#333333' title 'formation at t_{end} (leader–follower links)'";
  }
  f.script += "\n";
  f.caption = "Each coloured line is the path of one vehicle's output point ζ_i (docs/theory.md §2, a "
              "distance L ahead of its centre); the dashed black line is the leader's reference "
              "ζ_r(t). Grey dots mark the starts, the dotted segments join each follower to its "
              "leader at the last sample, i.e. the formation shape reached. The z axis points down "
              "(NED-like frame of the paper), so deeper is lower on the figure.";
  f.source = TrajectorySource(data);
  slot.content = std::move(f);
  return slot;
}

FigureSlot MakeErrorFigure(const ReportData& data) {
  FigureSlot slot{"formation_error", "Formation error per vehicle", Absence{}};
  const TraceView view(FullRun(data));
  Figure f;
  f.id = slot.id;
  f.title = "Formation error ‖e_i(t)‖ = ‖ζ_i − ζ_{d,i}‖ per vehicle (log scale)";
  f.axis_labels = {"t [s]", "‖e_i‖ [m]"};
  std::vector<std::vector<double>> norms;
  for (int i = 0; i < view.vehicles(); ++i) norms.push_back(view.ErrorNorm(i));
  DataWriter w("t[s] then ||e_i||[m] per vehicle (floored at 1e-9 m for the log scale)");
  for (const std::size_t r : SampleRows(view.rows(), 4 * kMaxMotionPoints)) {
    std::vector<double> row{view.Time(r)};
    for (const auto& n : norms) row.push_back(std::max(n[r], 1e-9));
    w.Row(row);
  }
  f.data_files.push_back({"formation_error.dat", w.text()});
  std::string plot;
  for (int i = 0; i < view.vehicles(); ++i) {
    plot += std::string(i ? ", \\\n  " : "") + "'formation_error.dat' using 1:" + std::to_string(i + 2) +
            " with lines lw 1.5 lc rgb '" + VehicleColor(i) + "' title " + Quoted(view.name(i));
  }
  const UltimateBound bound = FindUltimateBound(data);
  f.script = "set title " + Enh(f.title) + "\nset xlabel 't [s]'\nset ylabel '‖e_i‖ [m]'\n"
             "set logscale y\nset format y '10^{%L}'\nset grid xtics ytics mytics\n"
             "set key at screen 0.5, screen 0.015 center bottom horizontal box opaque\nset bmargin 6\nset mytics 10\n";
  if (bound.available) {
    plot += ", \\\n  " + Num(bound.error_norm, 8) + " with lines dt 2 lw 2 lc rgb '#000000' title " +
            Enh("O4 ultimate bound ‖e‖ ≤ " + Num(bound.error_norm) + " m (t → ∞)");
  } else {
    f.script += "set tmargin 5\nset title offset 0,1.5\nset label 1 " + Enh("No ultimate bound drawn: " + EnhancedLiteral(bound.reason)) +
                " at graph 0, graph 1.04 left front font ',11' tc rgb '#8a4b00'\n";
  }
  f.script += "plot " + plot + "\n";
  f.caption = "The distance of each vehicle's output point from its slot in the formation, on a "
              "logarithmic axis: the initial offsets of several metres fall by orders of magnitude "
              "and then stay at the level the disturbances allow. " +
              std::string(bound.available
                              ? "The dashed line is the ultimate bound certified by O4 (it holds as t → ∞)."
                              : "O4 gives no ultimate bound for these gains, so none is drawn (" +
                                    HtmlEscape(bound.reason) + ").");
  f.source = TrajectorySource(data);
  slot.content = std::move(f);
  return slot;
}

FigureSlot MakeAblationFigure(const ReportData& data) {
  FigureSlot slot{"ablation", "Ablation: full controller, NN off, NN and robust term off", Absence{}};
  if (data.runs.size() < 2) {
    slot.content = Absence{"auvform simulate --ablation", "the ablation did not run"};
    return slot;
  }
  static const char* const kColors[3] = {"#0072B2", "#D55E00", "#009E73"};
  Figure f;
  f.id = slot.id;
  f.title = "Ablation: largest formation error max_i ‖e_i(t)‖ of each controller variant";
  f.axis_labels = {"t [s]", "max_i ‖e_i‖ [m]"};
  std::string plot;
  for (std::size_t v = 0; v < data.runs.size(); ++v) {
    const TraceView view(*data.runs[v].result.recorder);
    DataWriter w("t[s] max_i||e_i||[m] of variant " + data.runs[v].name);
    std::vector<std::vector<double>> norms;
    for (int i = 0; i < view.vehicles(); ++i) norms.push_back(view.ErrorNorm(i));
    for (const std::size_t r : SampleRows(view.rows(), 4 * kMaxMotionPoints)) {
      double m = 1e-9;
      for (const auto& n : norms) m = std::max(m, n[r]);
      w.Row({view.Time(r), m});
    }
    const std::string file = "ablation-" + data.runs[v].name + ".dat";
    f.data_files.push_back({file, w.text()});
    std::string label = data.runs[v].name + ": " + data.runs[v].description;
    if (data.runs[v].result.failed) label += " (run failed at t = " + Num(view.rows() ? view.Time(view.rows() - 1) : 0) + " s)";
    plot += std::string(v ? ", \\\n  " : "") + "'" + file + "' using 1:2 with lines lw 1.6 lc rgb '" +
            kColors[v % 3] + "' title " + Quoted(label);
  }
  f.script = "set title " + Enh(f.title) + "\nset xlabel 't [s]'\nset ylabel 'max_i ‖e_i‖ [m]'\n"
             "set logscale y\nset format y '10^{%L}'\nset mytics 10\nset grid xtics ytics\n"
             "set key inside right top box opaque\nplot " + plot + "\n";
  f.caption = "The same scenario run three times: with the full controller of docs/theory.md §4, with the "
              "neural network switched off, and with both the network and the robust term off. "
              "Each line is the worst vehicle's formation error at each time; the gap between the "
              "lines late in the run is what the adaptive terms buy.";
  f.source = "the three runs of the ablation (auvform simulate --ablation)";
  slot.content = std::move(f);
  return slot;
}

}  // namespace report
}  // namespace auvform
