#pragma once
/// @file
/// The stages of `auvform report`, run in-process on one scenario: the full
/// simulation observed by the Lyapunov monitor (O5), the ablation, the interval
/// verification (O1–O4, O7) and a budgeted adversarial search (O6). A stage that fails
/// leaves its part of the report empty with the reason; progress goes to stderr.

#include <string>

#include "reports/report_model.hpp"

namespace auvform {
namespace report {

/// The horizon of --quick [s]: the scenario's, capped here.
inline constexpr double kQuickHorizon = 100.0;

/// The options for --quick or a full report (budgets, see ReportOptions).
ReportOptions MakeReportOptions(const std::string& scenario_argument, const std::string& out_dir, bool quick);

/// Runs every stage. Throws std::invalid_argument for a scenario without the formation
/// controller; every other failure is recorded in the data.
ReportData RunReportStages(const Scenario& scenario, const ReportOptions& options);

/// The adversarial stage (report_adversary.cpp).
void RunAdversaryStage(const ReportOptions& options, ReportData* data);

}  // namespace report
}  // namespace auvform
