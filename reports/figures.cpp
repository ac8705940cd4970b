#include "reports/figures.hpp"

#include "reports/figures_tune.hpp"
#include "reports/report_campaign.hpp"

namespace auvform {
namespace report {

std::string VehicleColor(int i) {
  static const char* const kPalette[8] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                          "#E69F00", "#56B4E9", "#000000", "#F0E442"};
  return kPalette[static_cast<unsigned>(i) % 8];
}

FigureSlot MakeParetoSlot(const ReportData& data) {
  FigureSlot slot{"pareto", "Certified tuning: certified e_inf against simulated late error", Absence{}};
  const std::string command = "auvform tune --sweep 10 --out DIR, then auvform report --tune DIR";
  if (!data.options.tune) {
    slot.content = Absence{command, "no tune.json was given (--tune DIR)"};
  } else if (!(data.options.tune->searched && data.options.tune->searched->sweep)) {
    slot.content = Absence{command, "the tune.json given was written without --sweep"};
  } else {
    try {
      slot.content = MakeParetoFigure(*data.options.tune);
    } catch (const std::invalid_argument& e) {
      slot.content = Absence{command, e.what()};
    }
  }
  return slot;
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
  out.push_back(MakeParetoSlot(data));
  if (data.options.campaign) {  // only when given: the campaign section says how to make one
    try {
      for (Figure& f : MakeCampaignFigures(*data.options.campaign)) {
        const std::string title = f.title;
        out.push_back(FigureSlot{f.id, title, std::move(f)});
      }
    } catch (const std::invalid_argument& e) {
      out.push_back(FigureSlot{"campaign-late-error", "Campaign histograms",
                               Absence{"auvform campaign FILE --out DIR, then auvform report --campaign DIR", e.what()}});
    }
  }
  return out;
}

}  // namespace report
}  // namespace auvform
