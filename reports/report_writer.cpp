#include "reports/report_writer.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/version.hpp"
#include "common/atomic_file.hpp"
#include "common/interrupt.hpp"
#include "lyapunov/monitor_output.hpp"
#include "reports/figures.hpp"
#include "reports/gnuplot.hpp"
#include "reports/html_page.hpp"
#include "reports/staging_dir.hpp"

namespace auvform {
/// docs/theory.md, embedded at build time (reports/CMakeLists.txt): the report folder carries it.
extern const char kTheoryMarkdown[];

namespace report {
namespace {

using nlohmann::json;

/// Runs WriteFileAtomic and turns its std::runtime_error into a ReportWriteError.
void Write(const std::string& dir, const std::string& name, const std::string& content) {
  try {
    WriteFileAtomic(dir + "/" + name, content);
  } catch (const GnuplotError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw ReportWriteError(e.what());
  }
}

json VerdictsJson(const ReportContent& c) {
  json rows = json::array();
  for (const VerdictRow& r : c.verdicts) {
    rows.push_back({{"group", r.group}, {"id", r.id}, {"verdict", r.verdict}, {"given", r.given}, {"sampled", r.sampled},
                    {"margin", std::isfinite(r.margin) ? json(r.margin) : json(nullptr)}, {"margin_unit", r.margin_unit},
                    {"method", r.method}, {"arithmetic", r.arithmetic}, {"hypothesis", r.hypothesis},
                    {"seconds", r.seconds}, {"reason", r.reason}, {"witness", r.witness}, {"replay", r.replay}});
  }
  json groups = json::array();
  for (const GroupVerdict& g : c.groups) groups.push_back({{"group", g.group}, {"title", g.title}, {"verdict", g.verdict}});
  const ReportData& d = *c.data;
  return {{"format", "auvform-report"}, {"version", AuvformVersion()}, {"created", c.created},
          {"scenario", {{"name", d.scenario.name}, {"file", d.scenario.display_path}, {"sha256", d.scenario.hash},
                        {"seed", d.scenario.seed}}},
          {"quick", d.options.quick}, {"t_final", d.scenario.integrator.t_final},
          {"partial", d.interrupted || InterruptRequested()}, {"interrupted", d.interrupted || InterruptRequested()},
          {"note", "docs/theory.md §§2-8 are a reconstruction of the paper (only its eqs. 1-6 survive)"},
          {"groups", groups}, {"obligations", rows}};
}

void WriteTraces(const ReportData& d, const std::string& dir) {
  for (std::size_t v = 0; v < d.runs.size(); ++v) {
    const std::string name = v == 0 ? "trajectory.csv" : "trajectory-" + d.runs[v].name + ".csv";
    Write(dir, name, d.runs[v].result.recorder->Csv());
  }
  Write(dir, "summary.json", MakeSummary(d.scenario, d.runs.front().result).dump(2) + "\n");
  Write(dir, "ablation.json", AblationJson(d.scenario, d.runs).dump(2) + "\n");
  if (d.monitor) {
    Write(dir, "lyapunov.csv", lyapunov::MonitorCsv(*d.monitor));
    Write(dir, "lyapunov.json", lyapunov::MonitorJson(*d.monitor).dump(2) + "\n");
  }
  if (d.certificate) Write(dir, "certificate.json", d.certificate->dump(1) + "\n");
  if (d.adversary) {
    Write(dir, "adversary.json", d.adversary->result.dump(2) + "\n");
    Write(dir, d.adversary->witness_file, d.adversary->witness_csv);
    Write(dir, d.adversary->witness_sidecar_file, d.adversary->witness_sidecar);
  }
}

void Progress(const std::string& what) {
  std::fprintf(stderr, "auvform report: %s\n", what.c_str());
  std::fflush(stderr);
}

}  // namespace

WrittenReport WriteReport(const ReportData& data) {
  StagingDirectory staging(data.options.out_dir);
  const std::string figures_dir = staging.MakeSubdirectory("figures");
  std::vector<FigureSlot> figures = MakeAllFigures(data);
  json manifest = json::array();
  Progress("drawing " + std::to_string(figures.size()) + " figures with " + GnuplotProgram() + " ...");
  for (FigureSlot& slot : figures) {
    if (data.interrupted || InterruptRequested()) {  // Ctrl-C: write at once, without gnuplot
      slot.content = Absence{"auvform report", "not drawn: the report was interrupted (Ctrl-C)"};
    }
    if (!slot.present()) continue;
    try {
      RenderFigure(std::get<Figure>(slot.content), figures_dir);
    } catch (const std::runtime_error& e) {
      if (InterruptRequested()) {  // gnuplot got the terminal's Ctrl-C as well
        slot.content = Absence{"auvform report", "not drawn: the report was interrupted (Ctrl-C)"};
        continue;
      }
      if (dynamic_cast<const GnuplotError*>(&e) != nullptr) throw;
      throw ReportWriteError(e.what());
    }
    manifest.push_back(FigureManifestEntry(std::get<Figure>(slot.content)));
  }
  Write(figures_dir, "manifest.json", manifest.dump(2) + "\n");
  Progress("writing the traces, index.html and summary.md ...");
  WriteTraces(data, staging.path());
  const ReportContent content = MakeContent(data, std::move(figures));
  Write(staging.path(), "report.json", VerdictsJson(content).dump(2) + "\n");
  Write(staging.path(), "summary.md", RenderSummaryMarkdown(content));
  Write(staging.path(), "index.html", RenderIndexHtml(content));
  Write(staging.path(), "theory.md", kTheoryMarkdown);
  staging.Commit();
  WrittenReport out;
  out.directory = data.options.out_dir;
  out.index_path = OutputPath(data, "index.html");
  out.terminal_summary = RenderTerminalSummary(content, out.index_path);
  return out;
}

}  // namespace report
}  // namespace auvform
