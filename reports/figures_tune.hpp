#pragma once
/// @file
/// The certified-tuning part of the report (docs/theory.md §8.9): the Pareto figure of
/// certified e_∞ against simulated late error from a `tune --sweep` tune.json, and its
/// table, both from the typed tune.json (tuning/tune_report.hpp). `auvform tune --sweep N`
/// draws the same figure into its own directory.

#include <functional>
#include <string>

#include "reports/figure.hpp"
#include "tuning/tune_report.hpp"

namespace auvform {
namespace report {

/// The Pareto figure (id "pareto") of the "sweep" part of a tune.json: every evaluated
/// point that counts (grey), the non-dominated front (line), the optimum of each
/// weighting (labelled w = …), the marked scenarios (red; a scenario without a certified
/// e_∞ sits at the right edge) and the goal box (tuning::kTuneGoal).
/// Throws std::invalid_argument when `tune` has no sweep or no point that counts.
Figure MakeParetoFigure(const tuning::TuneReport& tune);

/// tuning::TuneRequest::draw_pareto for `tune` writing to `dir`: renders MakeParetoFigure
/// into DIR/pareto.svg and returns that path.
std::function<std::string(const tuning::TuneReport&)> ParetoDrawer(const std::string& dir);

/// The HTML table of a tune.json: the tuned configuration's verdicts, certified e_∞, late
/// error, J* and wall time against the goal, and the marked scenarios of the sweep.
std::string TuneTableHtml(const tuning::TuneReport& tune);

}  // namespace report
}  // namespace auvform
