// The campaign part of the report format (reports/report_campaign.hpp).
#include "reports/report_campaign.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "reports/gnuplot.hpp"
#include "reports/html_page.hpp"
#include "reports/report_text.hpp"

namespace auvform {
namespace report {
namespace {

using nlohmann::json;

std::string CodeTag(const std::string& s) { return "<code>" + HtmlEscape(s) + "</code>"; }

double Field(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>()
                                                                    : std::numeric_limits<double>::quiet_NaN();
}

/// The bars of one summary's histogram (bin centre, count, width) and its x range; false
/// when the summary has no finite sample.
bool HistogramBars(const json& summary, DataWriter* out, double* x_lo, double* x_hi) {
  if (!summary.is_object() || !summary.contains("histogram") || summary.value("count", 0) == 0) return false;
  const json& h = summary.at("histogram");
  const double lo = h.at("lo").get<double>(), hi = Field(summary, "max");
  const auto counts = h.at("counts").get<std::vector<int>>();
  // All samples equal (or within rounding): one bar of a visible width around the value.
  const double spread = hi - lo, floor = 1e-3 * std::max(1.0, std::fabs(lo));
  const double width = spread > floor ? h.at("bin_width").get<double>() : floor;
  if (spread > floor) {
    for (std::size_t i = 0; i < counts.size(); ++i) out->Row({lo + (static_cast<double>(i) + 0.5) * width, double(counts[i]), width});
    *x_lo = lo - 0.5 * width;
    *x_hi = lo + (static_cast<double>(counts.size()) + 0.5) * width;
  } else {
    int total = 0;
    for (int c : counts) total += c;
    out->Row({lo, double(total), width});
    *x_lo = lo - 5 * width;
    *x_hi = lo + 5 * width;
  }
  return true;
}

std::string HistogramPlot(const std::string& file, const std::string& colour, const std::string& title) {
  return "plot '" + file + "' using 1:2:3 with boxes fs solid 0.6 lc rgb '" + colour + "' title " + Enh(title);
}

/// A one-panel histogram figure of summary `key` of a campaign.json; false when it has no
/// finite sample.
bool SingleHistogram(const json& c, const char* key, const std::string& id, const std::string& title,
                     const std::string& x_label, const std::string& colour, Figure* f) {
  DataWriter bars(std::string(key) + " samples width");
  double lo = 0, hi = 0;
  if (!HistogramBars(c.value(key, json::object()), &bars, &lo, &hi)) return false;
  f->id = id;
  f->title = title;
  f->axis_labels = {x_label, "samples"};
  f->data_files = {{id + ".dat", bars.text()}};
  f->script = "set title " + Enh(f->title) + " font ',12'\nset xlabel " + Enh(f->axis_labels[0]) + "\nset ylabel " +
              Enh(f->axis_labels[1]) + "\nset grid\nset yrange [0:*]\nset xrange [" + Num(lo, 10) + ":" + Num(hi, 10) +
              "]\nset key top right\n" + HistogramPlot(id + ".dat", colour, "samples per bin") + "\n";
  f->source = "campaign.json (\"histogram\" of each summary) written by auvform campaign";
  return true;
}

std::string CampaignSummaryRow(const std::string& label, const json& s) {
  if (!s.is_object() || s.value("count", 0) == 0) {
    return "<tr><td>" + label + "</td><td colspan=\"5\">no finite value</td></tr>\n";
  }
  const std::string unit = " " + HtmlEscape(s.value("unit", std::string()));
  std::string h = "<tr><td>" + label + "</td>";
  for (const char* key : {"min", "median", "p95", "max", "mean"}) h += "<td class=\"num\">" + Num(Field(s, key)) + unit + "</td>";
  return h + "</tr>\n";
}

std::string TorqueChannel(int ch) { return ch == 0 ? "u" : ch == 1 ? "q" : "r"; }

}  // namespace

std::vector<Figure> MakeCampaignFigures(const json& c) {
  std::vector<Figure> out;
  const std::string source = "campaign.json (\"histogram\" of each summary) written by auvform campaign";
  {
    Figure f;
    if (!SingleHistogram(c, "late_error", "campaign-late-error", "Late error over the campaign's samples",
                         "late error max_i ‖e_i(t)‖, t ≥ t_f/2 [m]", "#0072B2", &f)) {
      throw std::invalid_argument("the campaign has no sample with a finite late error (nothing to draw)");
    }
    f.caption = "How many samples ended with each late error: the largest distance of any vehicle from its slot over "
                "the second half of the run. The worst samples are listed below with the command that re-runs each.";
    out.push_back(std::move(f));
  }
  {
    Figure f;
    f.id = "campaign-peak-torque";
    f.title = "Peak commanded torque over the campaign's samples, against the limits";
    f.axis_labels = {"peak |τ_{c,u}| [N]; peak |τ_{c,q}|, |τ_{c,r}| [N·m]", "samples"};
    f.height = 760;
    const json limits = c.value("torque_limits", json::object());
    std::string script = "set multiplot layout 3,1 title " + Enh(f.title) + " font ',12'\nset grid\nset yrange [0:*]\n"
                         "set ylabel 'samples'\nset key top left\n";
    const char* units[3] = {"N", "N·m", "N·m"};
    for (int ch = 0; ch < 3; ++ch) {
      const std::string name = "peak_tau_" + TorqueChannel(ch), file = "campaign-peak-tau-" + TorqueChannel(ch) + ".dat";
      DataWriter bars("peak_tau_" + TorqueChannel(ch) + " samples width");
      double lo = 0, hi = 0;
      if (!HistogramBars(c.value(name, json::object()), &bars, &lo, &hi)) continue;
      const double limit = Field(limits, ("tau_" + TorqueChannel(ch)).c_str());
      if (std::isfinite(limit)) {
        lo = std::min(lo, limit - 0.02 * std::fabs(limit));
        hi = std::max(hi, limit + 0.02 * std::fabs(limit));
      }
      const double pad = 0.03 * (hi - lo);
      lo -= pad;
      hi += pad;
      f.data_files.push_back({file, bars.text()});
      script += "set xlabel " + Enh("peak |τ_{c," + TorqueChannel(ch) + "}| [" + units[ch] + "]") + "\nset xrange [" +
                Num(lo, 10) + ":" + Num(hi, 10) + "]\n";
      script += std::isfinite(limit) ? "set arrow 1 from " + Num(limit, 10) + ", graph 0 to " + Num(limit, 10) +
                                           ", graph 1 nohead lw 2 dt 2 lc rgb '#c62828'\n"
                                     : "unset arrow 1\n";
      script += HistogramPlot(file, "#D55E00", "samples per bin") +
                (std::isfinite(limit) ? ", NaN with lines lw 2 dt 2 lc rgb '#c62828' title " +
                                            Enh("limit " + Num(limit) + " " + units[ch])
                                      : std::string()) +
                "\n";
    }
    if (f.data_files.empty()) throw std::invalid_argument("the campaign has no sample with a finite peak torque");
    f.script = script + "unset multiplot\n";
    f.caption = "Peak |τ_c| per channel: the commanded torque before saturation. Bars right of the dashed red limit "
                "are samples whose controller asked for more than the actuator gives (O3's claim is that this never "
                "happens).";
    f.source = source;
    out.push_back(std::move(f));
  }
  {
    Figure f;
    if (SingleHistogram(c, "saturated_time", "campaign-saturated-time", "Time in saturation over the campaign's samples",
                        "time with some |τ_c,k| above its limit [s]", "#009E73", &f)) {
      f.caption = "Total time of each run during which at least one actuator saturated.";
      out.push_back(std::move(f));
    }
  }
  return out;
}

std::string CampaignTablesHtml(const json& c) {
  std::string h;
  const json counts = c.value("counts", json::object());
  h += "<p>Campaign " + CodeTag(c.value("campaign", std::string("?"))) + " (" + CodeTag(c.value("campaign_file", std::string("?"))) +
       ") over scenario " + CodeTag(c.value("scenario", std::string("?"))) + ": " + std::to_string(counts.value("samples", 0)) +
       " samples (" + std::to_string(counts.value("ok", 0)) + " ok, " + std::to_string(counts.value("failed", 0)) +
       " failed), campaign seed " + std::to_string(c.value("seed", 0)) + ", analyses";
  for (const auto& a : c.value("analyses", json::array())) h += " " + CodeTag(a.get<std::string>());
  h += ". Sample k draws from a seed derived from (campaign seed, k) alone, so these numbers do not depend on how "
       "the samples were spread over processes (docs/theory.md §8.10).</p>\n";
  if (c.value("partial", false)) {
    h += "<p class=\"warn\"><strong>Partial:</strong> the campaign was interrupted; <code>--resume</code> finishes it.</p>\n";
  }
  h += "<h3>What varies</h3>\n<table>\n<tr><th>field</th><th>distribution</th><th>unit</th><th>drawn</th></tr>\n";
  for (const auto& v : c.value("vary", json::array())) {
    h += "<tr><td>" + CodeTag(v.value("field", std::string())) + "</td><td>" + HtmlEscape(v.value("distribution", std::string())) +
         "</td><td>" + HtmlEscape(v.value("unit", std::string())) + "</td><td>" +
         (v.value("shared", false) ? std::string("once per sample, shared") :
                                     "per vehicle (" + std::to_string(v.value("vehicles", 0)) + ")") + "</td></tr>\n";
  }
  h += "</table>\n<h3>Summaries</h3>\n<table>\n<tr><th>quantity</th><th>min</th><th>median</th><th>95 %</th><th>max</th>"
       "<th>mean</th></tr>\n";
  h += CampaignSummaryRow("late error", c.value("late_error", json::object()));
  h += CampaignSummaryRow("peak |τ<sub>c,u</sub>|", c.value("peak_tau_u", json::object()));
  h += CampaignSummaryRow("peak |τ<sub>c,q</sub>|", c.value("peak_tau_q", json::object()));
  h += CampaignSummaryRow("peak |τ<sub>c,r</sub>|", c.value("peak_tau_r", json::object()));
  h += CampaignSummaryRow("saturated time", c.value("saturated_time", json::object()));
  if (c.contains("J_star")) h += CampaignSummaryRow("J* (budgeted adversary)", c.at("J_star"));
  h += "</table>\n";
  const json limits = c.value("torque_limits", json::object());
  if (!limits.empty()) {
    h += "<p>Torque limits of the base scenario: τ<sub>u</sub> " + Num(Field(limits, "tau_u")) + " N, τ<sub>q</sub> " +
         Num(Field(limits, "tau_q")) + " N·m, τ<sub>r</sub> " + Num(Field(limits, "tau_r")) + " N·m.</p>\n";
  }
  h += "<h3>Verdicts per obligation</h3>\n";
  const json vc = c.value("verdict_counts", json::object());
  if (vc.empty()) {
    h += "<p>No analysis with verdicts ran (add <code>lyapunov</code>, <code>verify</code> or <code>adversary</code> to "
         "<code>analyses</code>).</p>\n";
  } else {
    std::vector<std::string> kinds = {"PROVED", "REFUTED", "NOT REFUTED", "INCONCLUSIVE"};
    for (const auto& [name, per] : vc.items()) {
      for (const auto& [verdict, n] : per.items()) {
        if (std::find(kinds.begin(), kinds.end(), verdict) == kinds.end()) kinds.push_back(verdict);
      }
    }
    h += "<table>\n<tr><th>obligation / check</th>";
    for (const auto& k : kinds) h += "<th>" + HtmlEscape(k) + "</th>";
    h += "</tr>\n";
    for (const auto& [name, per] : vc.items()) {
      h += "<tr><td>" + CodeTag(name) + "</td>";
      for (const auto& k : kinds) h += "<td class=\"num\">" + std::to_string(per.value(k, 0)) + "</td>";
      h += "</tr>\n";
    }
    h += "</table>\n<p class=\"note\">Counts of samples. A sampled check (<code>lyapunov.*</code>) that is NOT REFUTED "
         "was not contradicted on that run — not a proof; <code>verify.*</code> verdicts are rigorous for that sample's "
         "scenario (docs/theory.md §6).</p>\n";
  }
  h += "<h3>Worst samples</h3>\n<table>\n<tr><th>k</th><th>late error</th><th>re-run it alone (trajectory, summary)</th></tr>\n";
  for (const auto& w : c.value("worst_late_error", json::array())) {
    h += "<tr><td class=\"num\">" + std::to_string(w.value("k", -1)) + "</td><td class=\"num\">" + Num(Field(w, "late_error_m")) +
         " m</td><td>" + CodeTag(w.value("rerun", std::string())) + "</td></tr>\n";
  }
  h += "</table>\n";
  const json failures = c.value("failures", json::array());
  if (!failures.empty()) {
    h += "<h3>Failed samples</h3>\n<table>\n<tr><th>k</th><th>error</th><th>re-run</th></tr>\n";
    for (const auto& f : failures) {
      h += "<tr><td class=\"num\">" + std::to_string(f.value("k", -1)) + "</td><td>" + HtmlEscape(f.value("error", std::string())) +
           "</td><td>" + CodeTag(f.value("rerun", std::string())) + "</td></tr>\n";
    }
    h += "</table>\n";
  }
  const json t = c.value("timing", json::object());
  h += "<h3>Throughput</h3>\n<p>" + Num(Field(t, "wall_seconds")) + " s wall on " + std::to_string(t.value("ranks", 1)) +
       " rank(s) (or shards): " + Num(Field(t, "samples_per_second")) +
       " samples/s. The only part of the campaign that depends on the process layout and the machine.</p>\n";
  return h;
}

std::string WriteCampaignPage(const std::string& dir) {
  json c;
  {
    std::ifstream in(dir + "/campaign.json");
    if (!in) throw std::runtime_error("cannot read " + dir + "/campaign.json");
    c = json::parse(in);
  }
  std::string figures;
  try {
    EnsureWritableDirectory(dir + "/figures");
    for (const Figure& f : MakeCampaignFigures(c)) {
      try {
        RenderFigure(f, dir + "/figures");
        figures += "<figure id=\"fig-" + HtmlEscape(f.id) + "\"><h3>" + HtmlEscape(f.title) + "</h3>\n<img src=\"figures/" +
                   HtmlEscape(f.id) + ".svg\" alt=\"" + HtmlEscape(f.title) + "\" width=\"" + std::to_string(f.width) +
                   "\" height=\"" + std::to_string(f.height) + "\">\n<figcaption>" + f.caption + "<br><small>Data: " +
                   f.source + ". Redraw: " + CodeTag("cd " + dir + "/figures && gnuplot " + f.id + ".gp") +
                   "</small></figcaption></figure>\n";
      } catch (const std::exception& e) {
        figures += "<div class=\"absent\"><h3>" + HtmlEscape(f.title) + "</h3><p><strong>Not drawn:</strong> " +
                   HtmlEscape(e.what()) + "</p></div>\n";
      }
    }
  } catch (const std::invalid_argument& e) {
    figures = "<div class=\"absent\"><p><strong>No figures:</strong> " + HtmlEscape(e.what()) + "</p></div>\n";
  }
  const std::string name = c.value("campaign", std::string("?"));
  std::string h = PageHead("auvform campaign: " + name);
  h += "<h1>Campaign: " + HtmlEscape(name) + "</h1>\n";
  h += CampaignTablesHtml(c);
  h += "<h2 id=\"figures\">Figures</h2>\n" + figures;
  h += "<p class=\"note\">Files beside this page: <code>campaign.json</code> (these numbers), <code>samples.csv</code> "
       "(one row per sample: its drawn values, results and verdicts), <code>samples.jsonl</code> (the log "
       "<code>--resume</code> reads). The stability report shows the same section with "
       "<code>auvform report --campaign " + HtmlEscape(dir) + "</code>.</p>\n";
  h += "</body>\n</html>\n";
  const std::string path = dir + "/index.html";
  WriteFileAtomic(path, h);
  return path;
}

}  // namespace report
}  // namespace auvform
