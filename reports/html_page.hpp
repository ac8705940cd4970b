#pragma once
/// @file
/// index.html and summary.md of the stability report. The page is self-contained
/// and works offline: inline CSS, figures as SVG files beside it (<img>), no network
/// fetches (a Content-Security-Policy forbids them), and a small inline load check that
/// records failed images and script errors in data attributes of <html> for the browser
/// test (tests/reports/).

#include <string>
#include <vector>

#include "reports/figures.hpp"
#include "reports/report_facts.hpp"
#include "reports/report_model.hpp"

namespace auvform {
namespace report {

/// Everything the page and the summaries are made of.
struct ReportContent {
  const ReportData* data{nullptr};
  std::vector<VerdictRow> verdicts;
  std::vector<GroupVerdict> groups;
  std::vector<FigureSlot> figures;
  std::vector<TightnessRow> tightness;
  std::vector<AssumptionRow> assumptions;
  std::string created;  ///< ISO 8601 UTC
};

ReportContent MakeContent(const ReportData& data, std::vector<FigureSlot> figures);

/// The page's head (the report's style, the offline Content-Security-Policy, the load
/// check) up to and including <body>: shared by index.html and the campaign page.
std::string PageHead(const std::string& title);

/// index.html.
std::string RenderIndexHtml(const ReportContent& content);

/// summary.md: the verdict table and the key figures in Markdown.
std::string RenderSummaryMarkdown(const ReportContent& content);

/// The terminal summary: the obligations (id, verdict, margin), the key figures and the
/// path of index.html.
std::string RenderTerminalSummary(const ReportContent& content, const std::string& index_path);

/// The key figures as (label, value) pairs, shared by the three renderings.
std::vector<std::pair<std::string, std::string>> KeyFigures(const ReportContent& content);

/// The key figure "worst-case search": whether every Ipopt start of adversary.json converged,
/// else how many did not, a status and the smallest final dual infeasibility against tol.
std::string IpoptConvergenceText(const nlohmann::json& adversary);

/// Library versions and tools, as (name, version).
std::vector<std::pair<std::string, std::string>> LibraryVersions(const ReportData& data);

// Pieces of the page (html_sections.cpp).
std::string HtmlVerdictBadge(const std::string& verdict, bool sampled, const std::string& given = "");
std::string HtmlVerdictSection(const ReportContent& content);
std::string HtmlFigureSection(const ReportContent& content);
std::string HtmlTightnessSection(const ReportContent& content);
std::string HtmlAssumptionSection(const ReportContent& content);
std::string HtmlReproduceSection(const ReportContent& content);
/// "Certified tuning": the table of a tune.json (--tune DIR), or how to make one.
std::string HtmlTuneSection(const ReportContent& content);
/// "Campaign": the tables of a campaign.json (--campaign DIR), or how to make one.
std::string HtmlCampaignSection(const ReportContent& content);

}  // namespace report
}  // namespace auvform
