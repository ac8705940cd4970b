// The campaign part of the report format (reports/report_campaign.hpp).
#include "reports/report_campaign.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "common/verdict.hpp"
#include "reports/gnuplot.hpp"
#include "reports/html_page.hpp"
#include "reports/report_text.hpp"

namespace auvform {
namespace report {
namespace {

using campaign::CampaignSummary;
using campaign::ValueSummary;

std::string CodeTag(const std::string& s) { return "<code>" + HtmlEscape(s) + "</code>"; }

/// The bars of one summary's histogram (bin centre, count, width) and its x range; false
/// when the summary has no finite sample.
bool HistogramBars(const ValueSummary& summary, DataWriter* out, double* x_lo, double* x_hi) {
  if (summary.count == 0) return false;
  const campaign::Histogram& h = summary.histogram;
  const double lo = h.lo, hi = summary.max;
  const std::vector<int>& counts = h.counts;
  // All samples equal (or within rounding): one bar of a visible width around the value.
  const double spread = hi - lo, floor = 1e-3 * std::max(1.0, std::fabs(lo));
  const double width = spread > floor ? h.bin_width : floor;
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

/// A one-panel histogram figure of `summary` (named `key` in campaign.json); false when it
/// has no finite sample.
bool SingleHistogram(const ValueSummary& summary, const char* key, const std::string& id, const std::string& title,
                     const std::string& x_label, const std::string& colour, Figure* f) {
  DataWriter bars(std::string(key) + " samples width");
  double lo = 0, hi = 0;
  if (!HistogramBars(summary, &bars, &lo, &hi)) return false;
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

std::string CampaignSummaryRow(const std::string& label, const ValueSummary& s) {
  if (s.count == 0) {
    return "<tr><td>" + label + "</td><td colspan=\"5\">no finite value</td></tr>\n";
  }
  const std::string unit = " " + HtmlEscape(s.unit);
  std::string h = "<tr><td>" + label + "</td>";
  for (double x : {s.min, s.median, s.p95, s.max, s.mean}) h += "<td class=\"num\">" + Num(x) + unit + "</td>";
  return h + "</tr>\n";
}

std::string TorqueChannel(int ch) { return ch == 0 ? "u" : ch == 1 ? "q" : "r"; }

}  // namespace

std::vector<Figure> MakeCampaignFigures(const CampaignSummary& c) {
  std::vector<Figure> out;
  const std::string source = "campaign.json (\"histogram\" of each summary) written by auvform campaign";
  {
    Figure f;
    if (!SingleHistogram(c.late_error, "late_error", "campaign-late-error", "Late error over the campaign's samples",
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
    std::string script = "set multiplot layout 3,1 title " + Enh(f.title) + " font ',12'\nset grid\nset yrange [0:*]\n"
                         "set ylabel 'samples'\nset key top left\n";
    const char* units[3] = {"N", "N·m", "N·m"};
    const ValueSummary* peaks[3] = {&c.peak_tau_u, &c.peak_tau_q, &c.peak_tau_r};
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int ch = 0; ch < 3; ++ch) {
      const std::string file = "campaign-peak-tau-" + TorqueChannel(ch) + ".dat";
      DataWriter bars("peak_tau_" + TorqueChannel(ch) + " samples width");
      double lo = 0, hi = 0;
      if (!HistogramBars(*peaks[ch], &bars, &lo, &hi)) continue;
      const double limit = !c.torque_limits ? nan
                           : ch == 0        ? c.torque_limits->tau_u
                           : ch == 1        ? c.torque_limits->tau_q
                                            : c.torque_limits->tau_r;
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
    if (SingleHistogram(c.saturated_time, "saturated_time", "campaign-saturated-time", "Time in saturation over the campaign's samples",
                        "time with some |τ_c,k| above its limit [s]", "#009E73", &f)) {
      f.caption = "Total time of each run during which at least one actuator saturated.";
      out.push_back(std::move(f));
    }
  }
  return out;
}

std::string CampaignTablesHtml(const CampaignSummary& c) {
  std::string h;
  const campaign::CampaignManifest& m = c.manifest;
  h += "<p>Campaign " + CodeTag(m.campaign) + " (" + CodeTag(m.campaign_file) + ") over scenario " + CodeTag(m.scenario) +
       ": " + std::to_string(c.counts.samples) + " samples (" + std::to_string(c.counts.ok) + " ok, " +
       std::to_string(c.counts.failed) + " failed), campaign seed " + std::to_string(m.seed) + ", analyses";
  for (campaign::Analysis a : c.analyses) h += " " + CodeTag(campaign::AnalysisName(a));
  h += ". Sample k draws from a seed derived from (campaign seed, k) alone, so these numbers do not depend on how "
       "the samples were spread over processes (docs/theory.md §8.10).</p>\n";
  if (c.partial) {
    h += "<p class=\"warn\"><strong>Partial:</strong> the campaign was interrupted; <code>--resume</code> finishes it.</p>\n";
  }
  h += "<h3>What varies</h3>\n<table>\n<tr><th>field</th><th>distribution</th><th>unit</th><th>drawn</th></tr>\n";
  for (const auto& v : c.vary) {
    h += "<tr><td>" + CodeTag(v.field) + "</td><td>" + HtmlEscape(v.distribution) + "</td><td>" + HtmlEscape(v.unit) +
         "</td><td>" +
         (v.shared ? std::string("once per sample, shared") : "per vehicle (" + std::to_string(v.vehicles) + ")") +
         "</td></tr>\n";
  }
  h += "</table>\n<h3>Summaries</h3>\n<table>\n<tr><th>quantity</th><th>min</th><th>median</th><th>95 %</th><th>max</th>"
       "<th>mean</th></tr>\n";
  h += CampaignSummaryRow("late error", c.late_error);
  h += CampaignSummaryRow("peak |τ<sub>c,u</sub>|", c.peak_tau_u);
  h += CampaignSummaryRow("peak |τ<sub>c,q</sub>|", c.peak_tau_q);
  h += CampaignSummaryRow("peak |τ<sub>c,r</sub>|", c.peak_tau_r);
  h += CampaignSummaryRow("saturated time", c.saturated_time);
  if (c.j_star) h += CampaignSummaryRow("J* (budgeted adversary)", *c.j_star);
  h += "</table>\n";
  if (c.torque_limits) {
    h += "<p>Torque limits of the base scenario: τ<sub>u</sub> " + Num(c.torque_limits->tau_u) + " N, τ<sub>q</sub> " +
         Num(c.torque_limits->tau_q) + " N·m, τ<sub>r</sub> " + Num(c.torque_limits->tau_r) + " N·m.</p>\n";
  }
  h += "<h3>Verdicts per obligation</h3>\n";
  if (c.verdict_counts.empty()) {
    h += "<p>No analysis with verdicts ran (add <code>lyapunov</code>, <code>verify</code> or <code>adversary</code> to "
         "<code>analyses</code>).</p>\n";
  } else {
    const Verdict kinds[] = {Verdict::kProved, Verdict::kRefuted, Verdict::kNotRefuted, Verdict::kInconclusive};
    h += "<table>\n<tr><th>obligation / check</th>";
    for (Verdict k : kinds) h += "<th>" + HtmlEscape(VerdictName(k)) + "</th>";
    h += "<th>why INCONCLUSIVE (its first such sample)</th></tr>\n";
    for (const auto& [id, per] : c.verdict_counts) {
      h += "<tr><td>" + CodeTag(id.Text()) + (id.evidence() == Evidence::kSampled ? " (sampled)" : "") + "</td>";
      for (Verdict k : kinds) {
        const auto n = per.find(k);
        h += "<td class=\"num\">" + std::to_string(n == per.end() ? 0 : n->second) + "</td>";
      }
      const auto why = c.inconclusive_reasons.find(id);
      h += "<td>" + (why == c.inconclusive_reasons.end()
                         ? std::string()
                         : "sample " + std::to_string(why->second.k) + ": " + HtmlEscape(why->second.reason)) +
           "</td></tr>\n";
    }
    h += "</table>\n<p class=\"note\">Counts of samples. A sampled check (<code>lyapunov.*</code>) that is NOT REFUTED "
         "was not contradicted on that run — not a proof; <code>verify.*</code> verdicts are rigorous for that sample's "
         "scenario (docs/theory.md §6).</p>\n";
  }
  if (c.budget_test) {  // the runs' refutation of A_NN with A_rho's budget, with its numbers
    h += "<p class=\"budget-test\"><strong>" + HtmlEscape(c.budget_test->Line()) + "</strong></p>\n";
  }
  h += "<h3>Worst samples</h3>\n<table>\n<tr><th>k</th><th>late error</th><th>re-run it alone (trajectory, summary)</th></tr>\n";
  for (const auto& w : c.worst_late_error) {
    h += "<tr><td class=\"num\">" + std::to_string(w.k) + "</td><td class=\"num\">" + Num(w.late_error_m) +
         " m</td><td>" + CodeTag(w.rerun) + "</td></tr>\n";
  }
  h += "</table>\n";
  if (!c.failures.empty()) {
    h += "<h3>Failed samples</h3>\n<table>\n<tr><th>k</th><th>error</th><th>re-run</th></tr>\n";
    for (const auto& f : c.failures) {
      h += "<tr><td class=\"num\">" + std::to_string(f.k) + "</td><td>" + HtmlEscape(f.error) + "</td><td>" +
           CodeTag(f.rerun) + "</td></tr>\n";
    }
    h += "</table>\n";
  }
  h += "<h3>Throughput</h3>\n<p>" + Num(c.timing.wall_seconds) + " s wall on " + std::to_string(c.timing.ranks) +
       " rank(s) (or shards): " + Num(c.timing.samples_per_second) +
       " samples/s. The only part of the campaign that depends on the process layout and the machine.</p>\n";
  return h;
}

std::string WriteCampaignPage(const std::string& dir) {
  CampaignSummary c;
  {
    std::ifstream in(dir + "/campaign.json");
    if (!in) throw std::runtime_error("cannot read " + dir + "/campaign.json");
    c = CampaignSummary::FromJson(nlohmann::json::parse(in));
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
  const std::string& name = c.manifest.campaign;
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
