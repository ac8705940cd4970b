#pragma once
/// @file
/// The figures of the stability report, each built from the report's data as a
/// gnuplot script plus data files (reports/figure.hpp). Builders whose input is missing
/// return an Absence that the page shows in the figure's place.

#include <string>
#include <variant>
#include <vector>

#include "reports/figure.hpp"
#include "reports/gnuplot.hpp"
#include "reports/report_model.hpp"
#include "reports/report_text.hpp"

namespace auvform {
namespace report {

/// A figure, or why it could not be drawn.
struct FigureSlot {
  std::string id;     ///< the figure's id (also when absent)
  std::string title;  ///< plain text
  std::variant<Figure, Absence> content;
  bool present() const { return std::holds_alternative<Figure>(content); }
};

/// 3-D trajectories ζ_i(t) of the formation with the leader's reference ζ_r(t).
FigureSlot MakeTrajectoryFigure(const ReportData& data);
/// ‖e_i(t)‖ per vehicle, log scale, with O4's ultimate bound when it exists.
FigureSlot MakeErrorFigure(const ReportData& data);
/// max_i ‖e_i(t)‖ of the three ablation variants, log scale.
FigureSlot MakeAblationFigure(const ReportData& data);
/// Commanded τ_c vs applied τ_s per channel, limits drawn, saturated intervals shaded;
/// one figure per vehicle.
std::vector<FigureSlot> MakeTorqueFigures(const ReportData& data);
/// V_e(t) per vehicle against the §5 envelope V_env(t), or a note when it does not exist.
FigureSlot MakeLyapunovFigure(const ReportData& data);
/// ‖Ŵ‖_F, ‖V̂‖_F and ρ̂ per vehicle against W_M, V_M, ρ_M.
FigureSlot MakeAdaptationFigure(const ReportData& data);
/// The worst-case disturbance next to the nominal one, and the errors they cause.
FigureSlot MakeDisturbanceFigure(const ReportData& data);
/// O3: sup over the τ_ζ,c box of |τ_c,k| at each attitude (θ, ψ), per channel.
FigureSlot MakeO3HeatmapFigure(const ReportData& data);
/// O7: the decided and undecided boxes in the (e, r) plane, one figure per O7 obligation.
std::vector<FigureSlot> MakeO7Figures(const ReportData& data);

/// Every figure of the report in page order.
/// The Pareto figure of `tune --sweep` (reports/figures_tune.hpp) from ReportOptions::tune.
FigureSlot MakeParetoSlot(const ReportData& data);
/// Every figure of the report, in order.
std::vector<FigureSlot> MakeAllFigures(const ReportData& data);

/// The colour of vehicle i in every figure (Okabe–Ito palette, colour-blind safe).
std::string VehicleColor(int i);

}  // namespace report
}  // namespace auvform
