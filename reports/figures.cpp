#include "reports/figures.hpp"

namespace auvform {
namespace report {

std::string VehicleColor(int i) {
  static const char* const kPalette[8] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                          "#E69F00", "#56B4E9", "#000000", "#F0E442"};
  return kPalette[static_cast<unsigned>(i) % 8];
}

std::vector<FigureSlot> MakeAllFigures(const ReportData& data) {
  std::vector<FigureSlot> out;
  out.push_back(MakeTrajectoryFigure(data));
  out.push_back(MakeErrorFigure(data));
  out.push_back(MakeAblationFigure(data));
  for (auto& slot : MakeTorqueFigures(data)) out.push_back(std::move(slot));
  out.push_back(MakeLyapunovFigure(data));
  out.push_back(MakeAdaptationFigure(data));
  out.push_back(MakeDisturbanceFigure(data));
  out.push_back(MakeO3HeatmapFigure(data));
  for (auto& slot : MakeO7Figures(data)) out.push_back(std::move(slot));
  return out;
}

}  // namespace report
}  // namespace auvform
