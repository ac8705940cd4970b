// index.html of the stability report: head, provenance, key figures and the page skeleton.
#include "reports/html_page.hpp"

#include <Eigen/Core>
#include <CLI/Version.hpp>
#include <boost/version.hpp>

#include <algorithm>
#include <ctime>

#include "common/verdict.hpp"
#include "common/version.hpp"
#include "reports/report_text.hpp"

namespace auvform {
namespace report {
namespace {

const char* const kStyle = R"css(
body{font-family:"DejaVu Sans",Arial,sans-serif;max-width:1240px;margin:0 auto;padding:0 18px 40px;color:#1b1b1b;line-height:1.45}
h1{font-size:1.7em;margin-top:18px}h2{border-bottom:2px solid #ccc;padding-bottom:3px;margin-top:34px}
table{border-collapse:collapse;margin:8px 0 14px}th,td{border:1px solid #c8c8c8;padding:4px 8px;vertical-align:top;text-align:left}
th{background:#f0f0f0}td.num,span.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
table.detail{width:100%;table-layout:fixed;font-size:.84em}table.detail td{overflow-wrap:anywhere}
table.detail .badge{font-size:.86em;padding:1px 4px}
.badge{display:inline-block;font-weight:bold;padding:2px 8px;border-radius:4px;white-space:nowrap;border:2px solid}
.v-proved{background:#dff3e4;color:#0f5323;border-color:#2e8540}.v-refuted{background:#fde0e0;color:#8b0000;border-color:#c62828}
.v-inconclusive{background:#fff1d6;color:#7a4100;border-color:#e08a00;border-style:dashed}.v-notrefuted{background:#eef5fb;color:#1b4f72;border-color:#5b8db8;border-style:dashed}.v-notrun{background:#ececec;color:#444;border-color:#888;border-style:dotted}
.sampled{font-size:.8em;color:#555;display:block}
.note{background:#f6f8fa;border-left:4px solid #888;padding:6px 10px;margin:10px 0}
.warn{background:#fff4e0;border-left:4px solid #e08a00;padding:6px 10px;margin:10px 0}
.absent{background:#f4f4f4;border:2px dashed #999;padding:14px;margin:10px 0;color:#333}
figure{margin:20px 0 30px;border-top:1px solid #e2e2e2;padding-top:10px}figure img{max-width:100%;height:auto;border:1px solid #ddd}
figcaption{font-size:.95em;margin-top:6px}code,pre{font-family:"DejaVu Sans Mono",monospace;font-size:.9em}
pre{background:#f6f8fa;padding:8px;overflow-x:auto;white-space:pre-wrap;word-break:break-all}
.witness{border:2px solid #c62828;background:#fff7f7;padding:8px 12px;margin:8px 0}
nav a{margin-right:14px}
)css";

// Load check for the browser test (tests/reports/report_browser_test.cpp): failed images,
// script errors and console.error calls end up in data attributes of <html>.
const char* const kLoadCheck = R"js(
(function(){var root=document.documentElement,errors=[];
function note(m){errors.push(m);root.setAttribute('data-errors',errors.join(' | '));}
window.addEventListener('error',function(e){var t=e.target;note(t&&t.tagName?'failed to load '+(t.src||t.href):'script error: '+e.message);},true);
var original=console.error;console.error=function(){note('console.error: '+Array.prototype.join.call(arguments,' '));original.apply(console,arguments);};
window.addEventListener('load',function(){var bad=[],imgs=document.images;
for(var i=0;i<imgs.length;i++){if(!imgs[i].complete||imgs[i].naturalWidth===0)bad.push(imgs[i].getAttribute('src'));}
root.setAttribute('data-images',String(imgs.length));root.setAttribute('data-broken-images',bad.join(' '));
root.setAttribute('data-height',String(document.body.scrollHeight));root.setAttribute('data-load-check','done');});})();
)js";

std::string Row2(const std::string& key, const std::string& value) {
  return "<tr><th>" + key + "</th><td>" + value + "</td></tr>\n";
}

std::string ProvenanceSection(const ReportContent& c) {
  const ReportData& d = *c.data;
  const Scenario& sc = d.scenario;
  std::string h = "<h2 id=\"provenance\">Scenario and provenance</h2>\n"
                  "<p class=\"warn\"><strong>docs/theory.md §§2–8 are a reconstruction of the paper (only its eqs. 1–6 "
                  "survive).</strong> The transformation, controller, tuning laws, Lyapunov analysis and default "
                  "scenario checked here are the project's reconstruction of K. Shojaei, Neurocomputing 194 (2016) "
                  "372–384, not the paper's own text. The mathematics, every hypothesis and what each verdict means "
                  "are written out in <a href=\"theory.md\">theory.md</a> (a copy of the project's docs/theory.md; "
                  "§10 lists the corrections this project found).</p>\n<table>\n";
  h += Row2("scenario", HtmlEscape(sc.name) + " (" + HtmlEscape(sc.display_path) + ")");
  h += Row2("scenario SHA-256", "<code>" + HtmlEscape(sc.hash) + "</code>");
  h += Row2("seed", std::to_string(sc.seed));
  h += Row2("vehicles", std::to_string(sc.fleet.size()));
  std::string horizon = Num(sc.integrator.t_final) + " s, RK4 step " + Num(sc.integrator.dt) + " s, output every " +
                        Num(sc.integrator.output_dt) + " s";
  if (d.options.quick && d.original_t_final != sc.integrator.t_final) {
    horizon += " — <strong>--quick: shortened from " + Num(d.original_t_final) + " s</strong>";
  }
  h += Row2("horizon", horizon);
  h += Row2("auvform version (git revision)", "<code>" + HtmlEscape(AuvformVersion()) + "</code>");
  std::string libs;
  for (const auto& [name, version] : LibraryVersions(d)) libs += HtmlEscape(name) + " " + HtmlEscape(version) + "<br>";
  h += Row2("libraries and tools", libs);
  h += Row2("created", HtmlEscape(c.created));
  h += Row2("command", "<code>" + HtmlEscape(d.reproduce_command) + "</code>");
  std::string stages;
  double total = 0.0;
  for (const StageTiming& t : d.timings) {
    stages += HtmlEscape(t.name) + ": " + Duration(t.seconds) + " (" + HtmlEscape(t.status) + ")<br>";
    total += t.seconds;
  }
  h += Row2("stages (wall time)", stages + "<strong>total " + Duration(total) + "</strong>");
  return h + "</table>\n";
}

std::string KeyFigureSection(const ReportContent& c) {
  std::string h = "<h2 id=\"key-figures\">Key figures</h2>\n<table>\n";
  for (const auto& [label, value] : KeyFigures(c)) h += Row2(HtmlEscape(label), HtmlEscape(value));
  h += "</table>\n";
  const ReportData& d = *c.data;
  if (d.runs.size() > 1) {
    h += "<h3>Ablation: full controller, NN off, NN and robust term off</h3>\n<table><tr><th>variant</th><th>vehicle</th><th>late max ‖e‖ [m] (t ≥ " +
         Num(0.5 * d.scenario.integrator.t_final) +
         " s)</th><th>peak |τ_u| [N]</th><th>peak |τ_q| [N·m]</th><th>peak |τ_r| [N·m]</th><th>status</th></tr>\n";
    for (const AblationVariant& v : d.runs) {
      const auto& rec = *v.result.recorder;
      for (std::size_t i = 0; i < rec.vehicle_names().size(); ++i) {
        const VehicleRunStats& s = rec.stats(static_cast<int>(i));
        h += "<tr><td>" + HtmlEscape(v.name + ": " + v.description) + "</td><td>" + HtmlEscape(rec.vehicle_names()[i]) +
             "</td><td class=\"num\">" + (s.late_error_max ? Num(*s.late_error_max) : "n/a") + "</td>";
        for (int k = 0; k < 3; ++k) h += "<td class=\"num\">" + Num(s.peak_tau_commanded[k]) + "</td>";
        h += "<td>" + HtmlEscape(v.result.failed ? "failed: " + v.result.error : "ok") + "</td></tr>\n";
      }
    }
    h += "</table>\n";
  }
  return h;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> LibraryVersions(const ReportData& d) {
  std::vector<std::pair<std::string, std::string>> v = {
      {"Eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                    std::to_string(EIGEN_MINOR_VERSION)},
      {"Boost", std::string(BOOST_LIB_VERSION)},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
                            "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
      {"CLI11", CLI11_VERSION},
      {"yaml-cpp", AUVFORM_YAML_CPP_VERSION},
      {"Ipopt", AUVFORM_IPOPT_VERSION},
      {"compiler", std::string("g++ ") + __VERSION__},
      {"plotting", d.gnuplot_version}};
  return v;
}

ReportContent MakeContent(const ReportData& data, std::vector<FigureSlot> figures) {
  ReportContent c;
  c.data = &data;
  c.verdicts = CollectVerdicts(data);
  c.groups = SummariseGroups(c.verdicts);
  c.figures = std::move(figures);
  c.tightness = CollectTightness(data);
  c.assumptions = CollectAssumptions(data);
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  c.created = buf;
  return c;
}

std::string PageHead(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src 'self' data:; "
         "style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         HtmlEscape(title) + "</title>\n<style>" + kStyle + "</style>\n<script>" + kLoadCheck + "</script>\n</head>\n<body>\n";
}

std::string RenderIndexHtml(const ReportContent& c) {
  const ReportData& d = *c.data;
  std::string h = PageHead("auvform stability report: " + d.scenario.name);
  h += "<h1>Stability report: " + HtmlEscape(d.scenario.name) + "</h1>\n";
  h += "<nav><a href=\"#provenance\">Provenance</a><a href=\"#verdicts\">Verdicts</a><a href=\"#key-figures\">Key figures</a>"
       "<a href=\"#figures\">Figures</a><a href=\"#bounds\">Bounds vs findings</a><a href=\"#assumptions\">Assumptions</a>"
       "<a href=\"#tuning\">Tuning</a><a href=\"#campaign\">Campaign</a><a href=\"#reproduce\">Reproduce</a></nav>\n";
  if (d.options.quick) {
    h += "<p class=\"warn\"><strong>Quick report (--quick):</strong> shortened horizon and search budgets; run without "
         "--quick for the full report.</p>\n";
  }
  h += "<p class=\"note\">Verdicts: <span class=\"badge v-proved\">✔ PROVED</span> " +
       HtmlEscape(VerdictMeaning(Verdict::kProved)) + " · <span class=\"badge v-refuted\">✘ REFUTED</span> " +
       HtmlEscape(VerdictMeaning(Verdict::kRefuted)) + " · <span class=\"badge v-notrefuted\">○ NOT REFUTED</span> " +
       HtmlEscape(VerdictMeaning(Verdict::kNotRefuted)) + " — <strong>not a proof</strong> · <span class=\"badge "
       "v-inconclusive\">? INCONCLUSIVE</span> " + HtmlEscape(VerdictMeaning(Verdict::kInconclusive)) +
       " — <strong>not a pass</strong> · <span class=\"badge v-notrun\">– NOT RUN</span> the stage did not run. "
       "A check marked <em>sampled</em> was measured on this run only and is never PROVED.</p>\n";
  h += ProvenanceSection(c);
  h += HtmlVerdictSection(c);
  h += KeyFigureSection(c);
  h += HtmlFigureSection(c);
  h += HtmlTightnessSection(c);
  h += HtmlAssumptionSection(c);
  h += HtmlTuneSection(c);
  h += HtmlCampaignSection(c);
  h += HtmlReproduceSection(c);
  return h + "</body>\n</html>\n";
}

}  // namespace report
}  // namespace auvform
