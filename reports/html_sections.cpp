// The sections of index.html: verdicts, figures, bounds vs findings, assumptions and how
// to reproduce each figure.
#include <cmath>

#include "common/verdict.hpp"
#include "reports/figures_tune.hpp"
#include "reports/report_campaign.hpp"
#include "reports/html_page.hpp"
#include "reports/report_text.hpp"

namespace auvform {
namespace report {
namespace {

std::string Code(const std::string& s) { return "<code>" + HtmlEscape(s) + "</code>"; }

std::string Margin(const VerdictRow& r) {
  if (std::isnan(r.margin)) return "—";
  return "<span class=\"num\">" + Num(r.margin) + "</span><br><small>" + HtmlEscape(r.margin_unit) + "</small>";
}

std::string WitnessBox(const VerdictRow& r) {
  return "<div class=\"witness\" id=\"witness-" + HtmlEscape(r.id) + "\"><strong>Witness for " + HtmlEscape(r.id) +
         " (REFUTED)</strong>" + (r.reason.empty() ? "" : ": " + HtmlEscape(r.reason)) + "<pre>" +
         HtmlEscape(r.witness.is_null() ? std::string("(see the reason)") : r.witness.dump()) +
         "</pre>Replay it with:<pre>" + HtmlEscape(r.replay) + "</pre></div>\n";
}

std::string FigureHtml(const ReportContent& c, const FigureSlot& slot) {
  if (!slot.present()) {
    const Absence& a = std::get<Absence>(slot.content);
    return "<div class=\"absent\" id=\"fig-" + HtmlEscape(slot.id) + "\"><h3>" + HtmlEscape(slot.title) +
           "</h3><p><strong>Not drawn:</strong> " + HtmlEscape(a.reason) + ". This figure is produced by " +
           Code(a.command) + ".</p></div>\n";
  }
  const Figure& f = std::get<Figure>(slot.content);
  return "<figure id=\"fig-" + HtmlEscape(f.id) + "\"><h3>" + HtmlEscape(slot.title) + "</h3>\n<img src=\"figures/" +
         HtmlEscape(f.id) + ".svg\" alt=\"" + HtmlEscape(slot.title) + "\" width=\"" + std::to_string(f.width) +
         "\" height=\"" + std::to_string(f.height) + "\">\n<figcaption>" + f.caption + "<br><small>Data: " + f.source +
         ". Redraw from the kept data: " + Code("cd " + OutputPath(*c.data, "figures") + " && gnuplot " + f.id + ".gp") +
         "</small></figcaption></figure>\n";
}

}  // namespace

std::string HtmlVerdictBadge(const std::string& verdict, bool sampled, const std::string& given) {
  std::string cls = "v-notrun", icon = "–";
  if (verdict == "PROVED") cls = "v-proved", icon = "✔";
  if (verdict == "REFUTED") cls = "v-refuted", icon = "✘";
  if (verdict == "INCONCLUSIVE") cls = "v-inconclusive", icon = "?";
  if (verdict == "NOT REFUTED") cls = "v-notrefuted", icon = "○";
  return "<span class=\"badge " + cls + "\">" + icon + " " + HtmlEscape(verdict) + "</span>" +
         (sampled ? "<span class=\"sampled\">sampled on this run</span>" : "") +
         (given.empty() ? "" : "<span class=\"sampled\">" + HtmlEscape(given) + "</span>");
}

/// "theory.md §6.N" for obligation group "ON", linked to the copy of docs/theory.md that
/// the report folder carries; empty for any other group name.
std::string TheoryLink(const std::string& group) {
  if (group.size() != 2 || group[0] != 'O' || group[1] < '1' || group[1] > '9') return "";
  // O1–O7 are §6.1–§6.7; O8 came after the certificate (§6.8) and the verdicts (§6.9).
  const std::string section = group == "O8" ? "10" : group.substr(1);
  return "<br><small>statement, method and verdict meaning: <a href=\"theory.md\">theory.md</a> §6." + section +
         "</small>";
}

std::string HtmlVerdictSection(const ReportContent& c) {
  std::string h = "<h2 id=\"verdicts\">Verdicts O1–O8</h2>\n<table><tr><th>obligation</th><th>what it states</th>"
                  "<th>verdict</th><th>checks</th></tr>\n";
  for (const GroupVerdict& g : c.groups) {
    h += "<tr><td><strong>" + g.group + "</strong></td><td>" + HtmlEscape(g.title) + TheoryLink(g.group) + "</td><td>" +
         HtmlVerdictBadge(g.verdict, false) + "</td><td class=\"num\">" + std::to_string(g.rows) + "</td></tr>\n";
  }
  h += "</table>\n<p>A group is REFUTED if any of its checks is, INCONCLUSIVE if any is inconclusive (and no check "
       "is refuted).</p>\n<table class=\"detail\"><colgroup><col style=\"width:20%\"><col style=\"width:11%\">"
       "<col style=\"width:12%\"><col style=\"width:24%\"><col style=\"width:6%\"><col style=\"width:27%\">"
       "</colgroup>\n<tr><th>id and statement</th><th>verdict</th><th>margin</th><th>method (arithmetic)</th><th>time</th>"
       "<th>rests on / reason</th></tr>\n";
  std::string witnesses;
  for (const VerdictRow& r : c.verdicts) {
    std::string why = HtmlEscape(r.hypothesis);
    if (!r.reason.empty()) why += (why.empty() ? "" : "<br>") + std::string("<strong>") + HtmlEscape(r.reason) + "</strong>";
    if (r.verdict == "REFUTED") why += "<br><a href=\"#witness-" + HtmlEscape(r.id) + "\">witness and replay command</a>";
    const std::string method = r.method.empty() ? "" : HtmlEscape(r.method) + " <em>(" + HtmlEscape(r.arithmetic) + ")</em>";
    h += "<tr id=\"row-" + HtmlEscape(r.id) + "\"><td>" + Code(r.id) + "<br><small>" + HtmlEscape(r.statement) + "</small></td><td>" +
         HtmlVerdictBadge(r.verdict, r.sampled, r.given) + "</td><td>" + Margin(r) + "</td><td>" + method + "</td><td class=\"num\">" +
         (r.verdict == kNotRun ? "—" : Duration(r.seconds)) + "</td><td>" + why + "</td></tr>\n";
    if (r.verdict == "REFUTED") witnesses += WitnessBox(r);
  }
  h += "</table>\n";
  if (!witnesses.empty()) h += "<h3 id=\"witnesses\">Witnesses of the REFUTED verdicts</h3>\n" + witnesses;
  return h;
}

std::string HtmlFigureSection(const ReportContent& c) {
  std::string h = "<h2 id=\"figures\">Figures</h2>\n";
  for (const FigureSlot& slot : c.figures) h += FigureHtml(c, slot);
  return h;
}

std::string HtmlTightnessSection(const ReportContent& c) {
  std::string h = "<h2 id=\"bounds\">The theorem's bounds versus what simulation and the adversary found</h2>\n"
                  "<p>Ratio = found / bound. A ratio ≤ 1 is consistent with the bound, a ratio ≪ 1 means the bound is "
                  "loose, a ratio &gt; 1 contradicts it (unless a hypothesis of the bound failed on that run).</p>\n"
                  "<table><tr><th>quantity</th><th>bound</th><th>found</th><th>ratio</th><th>source</th></tr>\n";
  for (const TightnessRow& r : c.tightness) {
    h += std::string("<tr><td>") + (r.bug ? "<span class=\"badge v-refuted\">BUG</span> " : "") + HtmlEscape(r.quantity) +
         "</td><td>" + HtmlEscape(r.bound) + "</td><td>" + HtmlEscape(r.found) +
         "</td><td class=\"num\">" + (std::isnan(r.ratio) ? std::string("— (no bound)") : Num(r.ratio, 3)) + "</td><td>" +
         HtmlEscape(r.source) + "</td></tr>\n";
  }
  return h + "</table>\n";
}

std::string HtmlAssumptionSection(const ReportContent& c) {
  const ReportData& d = *c.data;
  std::string h = "<h2 id=\"assumptions\">Assumptions measured on the run</h2>\n";
  if (!d.monitor) {
    return h + "<div class=\"absent\"><strong>Not measured:</strong> " + HtmlEscape(d.monitor_absence.reason) +
           ". These values are produced by " + Code(d.monitor_absence.command) + ".</div>\n";
  }
  h += "<p>Measured a posteriori on the full run (label: <em>sampled</em>): they are what the §5 theorem assumes, "
       "checked along this one trajectory, not proved. The ideal weights W* are fitted by least squares.</p>\n"
       "<table><tr><th>vehicle</th><th>assumption</th><th>measured</th><th>required</th><th>status</th></tr>\n";
  for (const AssumptionRow& a : c.assumptions) {
    const bool refuted = a.status.rfind(VerdictName(Verdict::kRefuted), 0) == 0;
    const std::string status = a.status == "measured" ? "<span class=\"badge v-notrun\">measured</span>"
                               : refuted ? "<span class=\"badge v-refuted\">✘ " + HtmlEscape(a.status) + "</span>"
                                         : "<span class=\"badge v-notrefuted\">○ " + HtmlEscape(a.status) + "</span>";
    h += "<tr><td>" + HtmlEscape(a.vehicle) + "</td><td>" + HtmlEscape(a.assumption) + "</td><td>" + HtmlEscape(a.measured) +
         "</td><td>" + HtmlEscape(a.required) + "</td><td>" + status + "</td></tr>\n";
  }
  return h + "</table>\n";
}

std::string HtmlTuneSection(const ReportContent& c) {
  const ReportData& d = *c.data;
  std::string h = "<h2 id=\"tuning\">Certified tuning</h2>\n";
  if (!d.options.tune) {
    return h + "<p>Not in this report: no tune.json was given. <code>auvform tune --sweep 10 --out DIR</code> searches "
               "the gains the proof covers (docs/theory.md §8.8–8.9); <code>auvform report --tune DIR</code> then adds "
               "its table and Pareto figure here.</p>\n";
  }
  h += "<p>From " + Code(d.options.tune_dir + "/tune.json") + " (scenario " +
       HtmlEscape(d.options.tune->scenario) + ", objective " +
       HtmlEscape(d.options.tune->objective) +
       "). The tuned gains were re-verified by <code>verify</code>, simulated with the Lyapunov monitor and attacked "
       "by a budgeted adversary; the numbers below are theirs, not the solve's (<a href=\"theory.md\">theory.md</a> "
       "§8.9). The Pareto figure is in <a href=\"#fig-pareto\">Figures</a>.</p>\n";
  return h + TuneTableHtml(*d.options.tune);
}

std::string HtmlCampaignSection(const ReportContent& c) {
  const ReportData& d = *c.data;
  std::string h = "<h2 id=\"campaign\">Campaign</h2>\n";
  if (!d.options.campaign) {
    return h + "<p>Not in this report: no campaign was given. <code>auvform campaign scenarios/campaign_default.yaml "
               "--out DIR</code> runs a few hundred samples around the default (initial offsets, headings, masses, "
               "disturbance phases; docs/theory.md §8.10); <code>auvform report --campaign DIR</code> then adds its "
               "histograms, verdict counts and worst samples here.</p>\n";
  }
  h += "<p>From " + Code(d.options.campaign_dir + "/campaign.json") +
       ". The histograms are in <a href=\"#fig-campaign-late-error\">Figures</a>.</p>\n";
  return h + CampaignTablesHtml(*d.options.campaign);
}

std::string HtmlReproduceSection(const ReportContent& c) {
  const ReportData& d = *c.data;
  std::string h = "<h2 id=\"reproduce\">How to reproduce</h2>\n<p>The whole report (every figure, table and file in this "
                  "folder):</p><pre>" + HtmlEscape(d.reproduce_command) + "</pre>\n"
                  "<table><tr><th>figure</th><th>redraw from the data kept in figures/</th><th>data from</th></tr>\n";
  for (const FigureSlot& slot : c.figures) {
    const std::string redraw = slot.present() ? Code("cd " + OutputPath(d, "figures") + " && gnuplot " + slot.id + ".gp")
                                              : "not drawn (" + Code(std::get<Absence>(slot.content).command) + ")";
    const std::string source = slot.present() ? std::get<Figure>(slot.content).source : "";
    h += "<tr><td><a href=\"#fig-" + HtmlEscape(slot.id) + "\">" + HtmlEscape(slot.title) + "</a></td><td>" + redraw +
         "</td><td>" + source + "</td></tr>\n";
  }
  h += "</table>\n<p>The stages one by one" +
       std::string(d.options.quick ? " (note: these run the scenario's full horizon and budgets, not the --quick ones)" : "") +
       ":</p><pre>" +
       HtmlEscape(Command(d, "simulate", "--out out/simulate") + "            # trajectory.csv, summary.json\n" +
                  Command(d, "simulate", "--ablation --out out/ablation") + "   # ablation.json\n" +
                  Command(d, "lyapunov", "--out out/lyapunov") + "            # O5: lyapunov.csv, lyapunov.json\n" +
                  Command(d, "verify", "--out out/verify") + "                # O1-O4, O7, O8: certificate.json\n" +
                  "./auvform check-certificate " + ShellWord(OutputPath(d, "certificate.json")) +
                  "   # independent re-check of this report's certificate\n" +
                  Command(d, "adversary", "--out out/adversary") + "          # O6: adversary.json, worst_disturbance.csv" +
                  (d.adversary ? "\n./auvform replay " +
                                     ShellWord(d.options.scenario_argument.empty() ? "scenarios/paper_default.yaml"
                                                                                   : d.options.scenario_argument) +
                                     " " + ShellWord(OutputPath(d, d.adversary->witness_file)) +
                                     "   # re-simulates this report's worst case and checks its J"
                               : std::string())) +
       "</pre>\n";
  return h;
}

}  // namespace report
}  // namespace auvform
