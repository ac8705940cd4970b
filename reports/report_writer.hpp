#pragma once
/// @file
/// Writes the stability report into a temporary sibling of its folder and renames
/// it into place when complete: index.html, summary.md, report.json (the verdict rows),
/// certificate.json, the CSV traces and JSON outputs of the stages, and figures/ with one
/// SVG per figure plus the gnuplot script and data it was drawn from.

#include <string>

#include "reports/report_model.hpp"

namespace auvform {
namespace report {

struct WrittenReport {
  std::string directory;         ///< the report folder as given (options.out_dir)
  std::string index_path;        ///< its index.html
  std::string terminal_summary;  ///< obligations, key figures, path of index.html
};

/// Throws ReportWriteError (unwritable target, full disk: nothing is left behind and a
/// previous report stays as it was) or GnuplotError.
WrittenReport WriteReport(const ReportData& data);

}  // namespace report
}  // namespace auvform
