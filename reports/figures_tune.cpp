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

using nlohmann::json;

double Get(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>()
                                                                    : std::numeric_limits<double>::quiet_NaN();
}

std::string Cell(double x, const char* unit) { return std::isfinite(x) ? Num(x) + " " + unit : "none"; }

}  // namespace

Figure MakeParetoFigure(const json& tune) {
  if (!tune.contains("sweep") || !tune.at("sweep").is_object()) {
    throw std::invalid_argument("tune.json has no sweep (run `auvform tune --sweep N`)");
  }
  const json& s = tune.at("sweep");
  Figure f;
  f.id = "pareto";
  f.title = "Certified e_∞ against simulated late error (auvform tune --sweep, docs/theory.md §8.9)";
  f.axis_labels = {"certified e_∞ [m]", "late error max ‖e‖, t ≥ t_f/2 [m]"};
  f.width = 1000;
  f.height = 640;
  double x_lo = 1.0, x_hi = 1.0, y_lo = 0.3, y_hi = 0.3;
  auto extend = [&](double x, double y) {
    if (std::isfinite(x) && x > 0.0) x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
    if (std::isfinite(y) && y > 0.0) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  };
  DataWriter all("e_inf[m] late[m]: every evaluated point that counts");
  int counted = 0;
  for (const auto& p : s.value("evaluated", json::array())) {
    all.Row({Get(p, "e_inf_m"), Get(p, "late_error_m")});
    extend(Get(p, "e_inf_m"), Get(p, "late_error_m"));
    ++counted;
  }
  if (counted == 0) throw std::invalid_argument("the sweep has no point that counts (certified and run to the end)");
  DataWriter front("e_inf[m] late[m]: the non-dominated front");
  for (const auto& p : s.value("front", json::array())) front.Row({Get(p, "certified_e_inf_m"), Get(p, "late_error_m")});
  std::string labels;
  DataWriter optima("e_inf[m] late[m] weight: the optimum of each weighting");
  int n_label = 0;
  // Weightings with the same optimum share one label ("w = 0.44, 0.33").
  std::vector<std::pair<std::array<double, 2>, std::string>> points;
  for (const auto& o : s.value("optima", json::array())) {
    if (!o.contains("point") || o.at("point").is_null()) continue;
    const double x = Get(o.at("point"), "certified_e_inf_m"), y = Get(o.at("point"), "late_error_m");
    optima.Row({x, y, Get(o, "weight")});
    const std::string w = Num(Get(o, "weight"), 2);
    auto same = std::find_if(points.begin(), points.end(), [&](const auto& p) {
      return std::fabs(std::log(p.first[0] / x)) < 0.01 && std::fabs(std::log(p.first[1] / y)) < 0.01;
    });
    if (same == points.end()) {
      points.push_back({{x, y}, "w = " + w});
    } else {
      same->second += ", " + w;
    }
  }
  for (const auto& [xy, text] : points) {
    labels += "set label " + std::to_string(++n_label + 10) + " " + Enh(text) + " at " + Num(xy[0], 10) + ", " +
              Num(xy[1], 10) + " offset 0.6, 0.6 font ',9' tc rgb '#08519c'\n";
  }
  // Marks without a certified e_∞ go to the right edge.
  DataWriter marks("e_inf[m] late[m]: marked scenarios (e_inf at the right edge when none is certified)");
  std::vector<std::pair<std::string, std::array<double, 2>>> mark_points;
  for (const auto& m : s.value("marks", json::array())) extend(Get(m, "e_inf_m"), Get(m, "late_error_m"));
  const double edge = x_hi * 3.0;
  for (const auto& m : s.value("marks", json::array())) {
    double x = Get(m, "e_inf_m");
    const double y = Get(m, "late_error_m");
    if (!std::isfinite(y)) continue;
    std::string label = EnhancedLiteral(m.value("label", std::string("?")));  // names are plain text
    if (!std::isfinite(x)) {
      x = edge;
      label += " (no certified e_∞)";
    }
    marks.Row({x, y});
    labels += "set label " + std::to_string(++n_label + 10) + " " + Enh(label) + " at " + Num(x, 10) + ", " + Num(y, 10) +
              " offset -1, -1.2 right font ',9' tc rgb '#b2182b'\n";
  }
  f.data_files = {{"pareto-all.dat", all.text()}, {"pareto-front.dat", front.text()},
                  {"pareto-optima.dat", optima.text()}, {"pareto-marks.dat", marks.text()}};
  f.script = "set title " + Enh(f.title) + " font ',12'\nset logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n"
             "set xlabel " + Enh(f.axis_labels[0]) + "\nset ylabel " + Enh(f.axis_labels[1]) +
             "\nset grid\nset key outside right top box font ',10'\n"
             "set xrange [" + Num(x_lo / 3.0, 8) + ":" + Num(edge * 3.0, 8) + "]\nset yrange [" + Num(y_lo / 2.0, 8) + ":" +
             Num(y_hi * 2.0, 8) + "]\n"
             "set object 1 rect from graph 0, graph 0 to 1, 0.3 behind fc rgb '#e5f5e0' fs solid 1.0 noborder\n" + labels +
             "plot 'pareto-all.dat' using 1:2 with points pt 7 ps 0.5 lc rgb '#bdbdbd' title 'evaluated (certified, run to the end)', \\\n"
             "  'pareto-front.dat' using 1:2 with linespoints lw 2 pt 7 ps 0.8 lc rgb '#2171b5' title 'non-dominated front', \\\n"
             "  'pareto-optima.dat' using 1:2 with points pt 6 ps 1.6 lc rgb '#08519c' title 'optimum of weighting w', \\\n"
             "  'pareto-marks.dat' using 1:2 with points pt 9 ps 1.6 lc rgb '#b2182b' title 'scenarios', \\\n"
             "  NaN with boxes fc rgb '#e5f5e0' fs solid title " + Enh("goal: e_∞ ≤ 1 m, late ≤ 0.3 m") + "\n";
  f.caption = "Each point is a configuration the certified solve allows (O3 with the joint NN bound, the O4 criterion, "
              "A_ρ, a certified level) whose run stays in the attitude envelope: x its certified ultimate error e_∞, y "
              "the simulated late error. The weighting w trades them: w = 1 minimises ln e_∞ (objective certified), "
              "w = 0 ln late (objective tracking). The green box is the goal. Scenarios marked in red have their own "
              "gains; one without a certified e_∞ sits at the right edge.";
  f.source = "tune.json (\"sweep\") written by auvform tune --sweep";
  return f;
}

std::string TuneTableHtml(const json& t) {
  std::string h = "<table>\n<tr><th>configuration</th><th>certified e<sub>∞</sub></th><th>late error</th>"
                  "<th>O3</th><th>O4</th><th>J* (budgeted)</th></tr>\n";
  std::string o3, o4;
  if (t.contains("verify") && t.at("verify").contains("obligations")) {
    for (const auto& o : t.at("verify").at("obligations")) {
      const std::string id = o.value("id", std::string());
      if (id.rfind("O3", 0) == 0) o3 += (o3.empty() ? "" : "<br>") + HtmlEscape(id + ": " + o.value("verdict", std::string()));
      if (id.rfind("O4", 0) == 0) o4 += (o4.empty() ? "" : "<br>") + HtmlEscape(o.value("verdict_text", std::string()));
    }
  }
  const json verify = t.value("verify", json::object()), sim = t.value("simulate", json::object()),
             adv = t.value("adversary", json::object());
  h += "<tr><td>tuned (" + HtmlEscape(t.value("objective", std::string())) + ")</td><td>" +
       Cell(Get(verify, "certified_e_inf_m"), "m") + "</td><td>" + Cell(Get(sim, "late_error_max_m"), "m") + "</td><td>" +
       o3 + "</td><td>" + o4 + "</td><td>" + Cell(Get(adv, "J_star_m2"), "m²") + "</td></tr>\n";
  if (t.contains("sweep")) {
    for (const auto& m : t.at("sweep").value("marks", json::array())) {
      h += "<tr><td>" + HtmlEscape(m.value("label", std::string())) + "</td><td>" + Cell(Get(m, "e_inf_m"), "m") +
           "</td><td>" + Cell(Get(m, "late_error_m"), "m") + "</td><td colspan=\"3\">(see its own report)</td></tr>\n";
    }
  }
  h += "</table>\n";
  const json goal = t.value("goal", json::object());
  h += "<p>Goal (certified e<sub>∞</sub> ≤ 1 m, late error ≤ 0.3 m, no REFUTED hypothesis, no failed sampled "
       "assumption): <strong>" + std::string(goal.value("met", false) ? "met" : "not met") + "</strong>. Sampled "
       "assumptions on the tuned run: W* " + std::string(sim.value("w_star_within_W_M", false) ? "within" : "above") +
       " W<sub>M</sub>, ρ needed " + std::string(sim.value("rho_needed_within_rho_M", false) ? "within" : "above") +
       " ρ<sub>M</sub>. Wall time of tune: " + Cell(Get(t, "wall_seconds"), "s") + ".</p>\n";
  return h;
}

}  // namespace report
}  // namespace auvform
