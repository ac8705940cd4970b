// The certified-tuning figure and table of the report (reports/figures_tune.hpp).
#include "reports/figures_tune.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "reports/gnuplot.hpp"
#include "reports/report_text.hpp"

namespace auvform {
namespace report {
namespace {

std::string Cell(double x, const char* unit) { return std::isfinite(x) ? Num(x) + " " + unit : "none"; }

/// The plot's extent: the goal box and every point that extends it (positive, finite).
struct ParetoRange {
  double x_lo, x_hi, y_lo, y_hi;
  explicit ParetoRange(const tuning::TuneGoal& goal)
      : x_lo(goal.e_inf_max_m), x_hi(goal.e_inf_max_m), y_lo(goal.late_error_max_m), y_hi(goal.late_error_max_m) {}
  void Extend(double x, double y) {
    if (std::isfinite(x) && x > 0.0) x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
    if (std::isfinite(y) && y > 0.0) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  }
};

/// gnuplot labels, numbered from 11 (below are the plot's own objects).
struct Labels {
  std::string script;
  int count{0};
  void Add(const std::string& enhanced, double x, double y, const char* style) {
    script += "set label " + std::to_string(++count + 10) + " " + Enh(enhanced) + " at " + Num(x, 10) + ", " +
              Num(y, 10) + " " + style + "\n";
  }
};

/// Every evaluated point that counts (grey); they extend the range.
std::string EvaluatedData(const tuning::SweepReport& s, ParetoRange* range) {
  DataWriter all("e_inf[m] late[m]: every evaluated point that counts");
  for (const auto& p : s.evaluated) {
    all.Row({p.e_inf_m, p.late_error_m});
    range->Extend(p.e_inf_m, p.late_error_m);
  }
  if (s.evaluated.empty()) throw std::invalid_argument("the sweep has no point that counts (certified and run to the end)");
  return all.text();
}

std::string FrontData(const tuning::SweepReport& s) {
  DataWriter front("e_inf[m] late[m]: the non-dominated front");
  for (const auto& p : s.front) front.Row({p.certified_e_inf_m, p.late_error_m});
  return front.text();
}

/// The optimum of each weighting; weightings with the same optimum share one label
/// ("w = 0.44, 0.33").
std::string OptimaData(const tuning::SweepReport& s, Labels* labels) {
  DataWriter optima("e_inf[m] late[m] weight: the optimum of each weighting");
  std::vector<std::pair<std::array<double, 2>, std::string>> points;
  for (const auto& o : s.optima) {
    if (!o.point) continue;
    const double x = o.point->certified_e_inf_m, y = o.point->late_error_m;
    optima.Row({x, y, o.weight});
    const std::string w = Num(o.weight, 2);
    auto same = std::find_if(points.begin(), points.end(), [&](const auto& p) {
      return std::fabs(std::log(p.first[0] / x)) < 0.01 && std::fabs(std::log(p.first[1] / y)) < 0.01;
    });
    if (same == points.end()) {
      points.push_back({{x, y}, "w = " + w});
    } else {
      same->second += ", " + w;
    }
  }
  for (const auto& [xy, text] : points) labels->Add(text, xy[0], xy[1], "offset 0.6, 0.6 font ',9' tc rgb '#08519c'");
  return optima.text();
}

/// The marked scenarios (red); one without a certified e_∞ goes to the right edge `edge`.
std::string MarksData(const tuning::SweepReport& s, double edge, Labels* labels) {
  DataWriter marks("e_inf[m] late[m]: marked scenarios (e_inf at the right edge when none is certified)");
  for (const auto& m : s.marks) {
    double x = m.e_inf_m;
    const double y = m.late_error_m;
    if (!std::isfinite(y)) continue;
    std::string label = EnhancedLiteral(m.label);  // names are plain text
    if (!std::isfinite(x)) {
      x = edge;
      label += " (no certified e_∞)";
    }
    marks.Row({x, y});
    labels->Add(label, x, y, "offset -1, -1.2 right font ',9' tc rgb '#b2182b'");
  }
  return marks.text();
}

std::string ParetoScript(const Figure& f, const ParetoRange& r, double edge, const std::string& labels) {
  const tuning::TuneGoal& goal = tuning::kTuneGoal;
  const std::string e = tuning::GoalNumber(goal.e_inf_max_m), late = tuning::GoalNumber(goal.late_error_max_m);
  return "set title " + Enh(f.title) + " font ',12'\nset logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n"
         "set xlabel " + Enh(f.axis_labels[0]) + "\nset ylabel " + Enh(f.axis_labels[1]) +
         "\nset grid\nset key outside right top box font ',10'\n"
         "set xrange [" + Num(r.x_lo / 3.0, 8) + ":" + Num(edge * 3.0, 8) + "]\nset yrange [" + Num(r.y_lo / 2.0, 8) + ":" +
         Num(r.y_hi * 2.0, 8) + "]\n"
         "set object 1 rect from graph 0, graph 0 to " + e + ", " + late +
         " behind fc rgb '#e5f5e0' fs solid 1.0 noborder\n" + labels +
         "plot 'pareto-all.dat' using 1:2 with points pt 7 ps 0.5 lc rgb '#bdbdbd' title 'evaluated (certified, run to the end)', \\\n"
         "  'pareto-front.dat' using 1:2 with linespoints lw 2 pt 7 ps 0.8 lc rgb '#2171b5' title 'non-dominated front', \\\n"
         "  'pareto-optima.dat' using 1:2 with points pt 6 ps 1.6 lc rgb '#08519c' title 'optimum of weighting w', \\\n"
         "  'pareto-marks.dat' using 1:2 with points pt 9 ps 1.6 lc rgb '#b2182b' title 'scenarios', \\\n"
         "  NaN with boxes fc rgb '#e5f5e0' fs solid title " + Enh("goal: e_∞ ≤ " + e + " m, late ≤ " + late + " m") + "\n";
}

}  // namespace

Figure MakeParetoFigure(const tuning::TuneReport& tune) {
  if (!tune.searched || !tune.searched->sweep) {
    throw std::invalid_argument("tune.json has no sweep (run `auvform tune --sweep N`)");
  }
  const tuning::SweepReport& s = *tune.searched->sweep;
  Figure f;
  f.id = "pareto";
  f.title = "Certified e_∞ against simulated late error (auvform tune --sweep, docs/theory.md §8.9)";
  f.axis_labels = {"certified e_∞ [m]", "late error max ‖e‖, t ≥ t_f/2 [m]"};
  f.width = 1000;
  f.height = 640;
  ParetoRange range(tuning::kTuneGoal);
  Labels labels;
  const std::string all = EvaluatedData(s, &range);
  const std::string front = FrontData(s);
  const std::string optima = OptimaData(s, &labels);
  for (const auto& m : s.marks) range.Extend(m.e_inf_m, m.late_error_m);
  const double edge = range.x_hi * 3.0;
  const std::string marks = MarksData(s, edge, &labels);
  f.data_files = {{"pareto-all.dat", all}, {"pareto-front.dat", front},
                  {"pareto-optima.dat", optima}, {"pareto-marks.dat", marks}};
  f.script = ParetoScript(f, range, edge, labels.script);
  f.caption = "Each point is a configuration the certified solve allows (O3 with the joint NN bound, the O4 criterion, "
              "A_ρ, a certified level) whose run stays in the attitude envelope: x its certified ultimate error e_∞, y "
              "the simulated late error. The weighting w trades them: w = 1 minimises ln e_∞ (objective certified), "
              "w = 0 ln late (objective tracking). The green box is the goal. Scenarios marked in red have their own "
              "gains; one without a certified e_∞ sits at the right edge.";
  f.source = "tune.json (\"sweep\") written by auvform tune --sweep";
  return f;
}

std::string TuneTableHtml(const tuning::TuneReport& t) {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  const tuning::TunedStage* tuned = t.tuned ? &*t.tuned : nullptr;  // none: no configuration was found
  std::string h = "<table>\n<tr><th>configuration</th><th>certified e<sub>∞</sub></th><th>late error</th>"
                  "<th>O3</th><th>O4</th><th>J* (budgeted)</th></tr>\n";
  std::string o3, o4;
  if (tuned != nullptr) {
    for (const auto& o : tuned->verify.obligations) {
      if (o.id.rfind("O3", 0) == 0) o3 += (o3.empty() ? "" : "<br>") + HtmlEscape(o.id + ": " + o.verdict);
      if (o.id.rfind("O4", 0) == 0) o4 += (o4.empty() ? "" : "<br>") + HtmlEscape(o.verdict_text);
    }
  }
  const double e_inf = tuned ? tuned->verify.certified_e_inf_m : kNone;
  const double late = tuned ? tuned->simulate.late_error_max_m : kNone;
  const double j_star = tuned && tuned->adversary.run ? tuned->adversary.J_star_m2 : kNone;
  h += "<tr><td>tuned (" + HtmlEscape(t.objective) + ")</td><td>" + Cell(e_inf, "m") + "</td><td>" + Cell(late, "m") +
       "</td><td>" + o3 + "</td><td>" + o4 + "</td><td>" + Cell(j_star, "m²") + "</td></tr>\n";
  if (t.searched && t.searched->sweep) {
    for (const auto& m : t.searched->sweep->marks) {
      h += "<tr><td>" + HtmlEscape(m.label) + "</td><td>" + Cell(m.e_inf_m, "m") + "</td><td>" +
           Cell(m.late_error_m, "m") + "</td><td colspan=\"3\">(see its own report)</td></tr>\n";
    }
  }
  h += "</table>\n";
  const tuning::TuneGoal& goal = tuning::kTuneGoal;
  const bool met = tuned && tuned->goal.met, w_within = tuned && tuned->simulate.w_star_within_W_M,
             rho_within = tuned && tuned->simulate.rho_needed_within_rho_M;
  h += "<p>Goal (certified e<sub>∞</sub> ≤ " + tuning::GoalNumber(goal.e_inf_max_m) + " m, late error ≤ " +
       tuning::GoalNumber(goal.late_error_max_m) + " m, no REFUTED hypothesis, no failed sampled "
       "assumption): <strong>" + std::string(met ? "met" : "not met") + "</strong>. Sampled "
       "assumptions on the tuned run: W* " + std::string(w_within ? "within" : "above") +
       " W<sub>M</sub>, ρ needed " + std::string(rho_within ? "within" : "above") +
       " ρ<sub>M</sub>. Wall time of tune: " + Cell(tuned ? tuned->wall_seconds : kNone, "s") + ".</p>\n";
  return h;
}

std::function<std::string(const tuning::TuneReport&)> ParetoDrawer(const std::string& dir) {
  return [dir](const tuning::TuneReport& r) {
    RenderFigure(MakeParetoFigure(r), dir);
    return dir + "/pareto.svg";
  };
}

}  // namespace report
}  // namespace auvform
