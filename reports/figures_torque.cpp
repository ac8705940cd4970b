// Commanded vs applied torques per channel, with the limits and the saturated intervals
// (theory §1 actuators, §3 τ_c vs τ_s).
#include <algorithm>
#include <cmath>

#include "reports/figures.hpp"
#include "reports/trace_view.hpp"

namespace auvform {
namespace report {
namespace {

const char* const kChannelLabel[3] = {"τ_u [N]", "τ_q [N·m]", "τ_r [N·m]"};

struct Interval1 {
  double begin, end;
};

/// Maximal runs of output samples with |τ_c,k| > τ̄_k, each extended to the next sample.
std::vector<Interval1> SaturatedIntervals(const TraceView& view, int i, int k, double limit) {
  const int c = view.Index(i, std::string("tau_c_") + "uqr"[k], k == 0 ? "N" : "N*m");
  std::vector<Interval1> out;
  bool open = false;
  for (std::size_t r = 0; r < view.rows(); ++r) {
    const bool sat = std::fabs(view.At(r, c)) > limit;
    const double t = view.Time(r);
    if (sat && !open) out.push_back({t, t});
    if (sat) out.back().end = r + 1 < view.rows() ? view.Time(r + 1) : t;
    open = sat;
  }
  return out;
}

/// The zoom window [0, T_z] on the saturated start of the run, or 0 when none is needed:
/// T_z = 5 s past the last saturated interval (rounded up to 5 s, at least 10 s), used when
/// that is well before the end of the run.
double ZoomWindow(const std::vector<std::vector<Interval1>>& sat, double t_end) {
  double last = -1.0;
  for (const auto& list : sat) {
    if (!list.empty()) last = std::max(last, list.back().end);
  }
  if (last < 0.0) return 0.0;
  const double zoom = std::max(10.0, std::ceil((last + 5.0) / 5.0) * 5.0);
  return zoom < 0.6 * t_end ? zoom : 0.0;
}

struct PanelSpec {
  int k;
  double limit, x0, x1;
  std::string data_file;
  const std::vector<Interval1>* sat;
};

std::string Panel(const TraceView& view, int i, const PanelSpec& p, Figure* f) {
  const int k = p.k;
  const int c = view.Index(i, std::string("tau_c_") + "uqr"[k], k == 0 ? "N" : "N*m");
  double peak = 0.0;
  for (std::size_t r = 0; r < view.rows(); ++r) {
    if (view.Time(r) >= p.x0 - 1e-9 && view.Time(r) <= p.x1 + 1e-9) peak = std::max(peak, std::fabs(view.At(r, c)));
  }
  const double span = 1.15 * std::max(peak, p.limit);
  std::string title = std::string("channel ") + "uqr"[k] + ", t ∈ [" + Num(p.x0) + ", " + Num(p.x1) + "] s: peak |τ_c| = " +
                      Num(peak) + " " + kChannelUnit[k] + (peak > p.limit ? " > τ̄" : " ≤ τ̄");
  std::string s = "set title " + Enh(title) + " font ',11'\nset ylabel " + Enh(kChannelLabel[k]) + "\nset xrange [" +
                  Num(p.x0, 8) + ":" + Num(p.x1, 8) + "]\nset yrange [" + Num(-span, 8) + ":" + Num(span, 8) + "]\n";
  std::string plot;
  std::vector<Interval1> shown;
  for (const auto& iv : *p.sat) {
    if (iv.end >= p.x0 && iv.begin <= p.x1) shown.push_back(iv);
  }
  if (!shown.empty()) {
    DataWriter w("t_mid[s] 0 t_begin[s] t_end[s] y_low y_high: intervals with |tau_c| > tau_bar");
    for (const auto& iv : shown) w.Row({0.5 * (iv.begin + iv.end), 0.0, iv.begin, iv.end, -span, span});
    const std::string sat_file = p.data_file.substr(0, p.data_file.size() - 4) + "-sat" + "uqr"[k] + ".dat";
    f->data_files.push_back({sat_file, w.text()});
    plot += "'" + sat_file + "' using 1:2:3:4:5:6 with boxxyerror fs solid 0.45 noborder lc rgb '#f4a582' "
            "title 'saturated: |τ_c| > τ̄', \\\n  ";
  }
  const std::string col_c = std::to_string(2 + k), col_s = std::to_string(5 + k);
  plot += "'" + p.data_file + "' using 1:" + col_c + " with lines lw 1.3 lc rgb '#0072B2' title 'commanded τ_c', \\\n  '" +
          p.data_file + "' using 1:" + col_s + " with lines lw 2 dt 2 lc rgb '#000000' title 'applied τ_s = sat(τ_c)', \\\n  " +
          Num(p.limit, 8) + " with lines lw 1.2 lc rgb '#b2182b' title " + Enh("limits ±τ̄ = ±" + Num(p.limit) + " " + kChannelUnit[k]) +
          ", \\\n  " + Num(-p.limit, 8) + " with lines lw 1.2 lc rgb '#b2182b' notitle";
  return s + "plot " + plot + "\n";
}

/// Rows of one vehicle's torques, every `stride`-th row in [x0, x1].
std::string TorqueData(const TraceView& view, int i, double x0, double x1, std::size_t stride) {
  DataWriter w("t[s] tau_c_u[N] tau_c_q[N*m] tau_c_r[N*m] tau_s_u[N] tau_s_q[N*m] tau_s_r[N*m] of " + view.name(i));
  const int c = view.Index(i, "tau_c_u", "N"), s = view.Index(i, "tau_s_u", "N");
  for (std::size_t r = 0; r < view.rows(); ++r) {
    const double t = view.Time(r);
    if (t < x0 - 1e-9 || t > x1 + 1e-9 || (r % stride != 0 && r + 1 != view.rows())) continue;
    w.Row({t, view.At(r, c), view.At(r, c + 1), view.At(r, c + 2), view.At(r, s), view.At(r, s + 1), view.At(r, s + 2)});
  }
  return w.text();
}

}  // namespace

std::vector<FigureSlot> MakeTorqueFigures(const ReportData& data) {
  std::vector<FigureSlot> out;
  const TraceView view(*data.runs.front().result.recorder);
  const double t_end = view.rows() ? view.Time(view.rows() - 1) : 0.0;
  for (int i = 0; i < view.vehicles(); ++i) {
    const Eigen::Vector3d limits = data.scenario.fleet[static_cast<std::size_t>(i)].limits.AsVector();
    std::vector<std::vector<Interval1>> sat;
    for (int k = 0; k < 3; ++k) sat.push_back(SaturatedIntervals(view, i, k, limits[k]));
    const double zoom = ZoomWindow(sat, t_end);
    Figure f;
    f.id = "torques-" + std::to_string(i);
    f.title = "Commanded vs applied torques of " + EnhancedLiteral(view.name(i)) +
              (zoom > 0 ? " (right: zoom on the saturated start)" : "");
    f.axis_labels = {"t [s]", kChannelLabel[0], kChannelLabel[1], kChannelLabel[2]};
    f.width = zoom > 0 ? 1400 : 1000;
    f.height = 900;
    const std::string file = "torques-" + std::to_string(i) + ".dat", zoom_file = "torques-" + std::to_string(i) + "-zoom.dat";
    f.data_files.push_back({file, TorqueData(view, i, 0.0, t_end, std::max<std::size_t>(1, view.rows() / 1500))});
    if (zoom > 0) f.data_files.push_back({zoom_file, TorqueData(view, i, 0.0, zoom, 1)});
    f.script = "set multiplot layout 3," + std::string(zoom > 0 ? "2" : "1") + " title " + Enh(f.title) + " font ',14'\n"
               "set xlabel 't [s]'\nset grid\nset key outside right top box opaque font ',9'\n";
    for (int k = 0; k < 3; ++k) {
      f.script += Panel(view, i, {k, limits[k], 0.0, t_end, file, &sat[k]}, &f);
      if (zoom > 0) f.script += Panel(view, i, {k, limits[k], 0.0, zoom, zoom_file, &sat[k]}, &f);
    }
    f.script += "unset multiplot\n";
    f.caption = "Blue: the torque the controller commands (τ_c, docs/theory.md §4); black dashed: the torque "
                "the actuator applies, τ_s = sat(τ_c); red lines: the limits ±τ̄. Orange bands mark "
                "the output samples at which |τ_c| exceeded its limit — there τ_s ≠ τ_c and the "
                "no-saturation hypothesis H_sat of §5 fails." +
                std::string(zoom > 0 ? " Left: the whole run; right: the first " + Num(zoom) +
                                           " s, where the saturation happened, enlarged."
                                     : "");
    f.source = "trajectory.csv (NAME.tau_c_*, NAME.tau_s_*) of the full controller";
    out.push_back({f.id, "Commanded vs applied torques of " + view.name(i), std::move(f)});
  }
  return out;
}

}  // namespace report
}  // namespace auvform
