/// @file
/// The worst-case disturbance figure (reports/figures_adversary.cpp): one panel per searched
/// channel, each with its own bound ±d̄ and unit, every searched vehicle on its channel's
/// panel, and the error panel last.

#include <catch2/catch.hpp>

#include "report_test_support.hpp"
#include "reports/figures.hpp"

namespace auvform::report_test {
namespace disturbance_figure_test_file {

TEST_CASE("the disturbance figure has one panel per searched channel with its own bound and unit",
          "[reports][adversary]") {
  report::ReportData data;
  report::AdversarySection a;
  a.t = {0.0, 1.0, 2.0};
  a.channel_labels = {"leader τ_{w,u} [N]", "leader τ_{w,r} [N·m]", "f1 τ_{w,u} [N]"};
  a.channel_kinds = {0, 4, 0};
  a.channel_bounds = {15.0, 2.0, 12.0};
  a.nominal_channel = a.worst_channel = {{0, 1, 2}, {0, 0.5, 1}, {0, -1, -2}};
  a.nominal_error = a.worst_error = {1.0, 0.5, 0.2};
  a.attack_start = 1.0;
  a.horizon = 2.0;
  a.window_start = 1.5;
  a.result = {{"config", {{"objective", "late"}}}};
  data.adversary = a;
  const report::FigureSlot slot = report::MakeDisturbanceFigure(data);
  REQUIRE(slot.present());
  const report::Figure& f = std::get<report::Figure>(slot.content);
  CHECK(f.script.find("set multiplot layout 3,1") != std::string::npos);
  const std::size_t u = f.script.find("channel u:"), r = f.script.find("channel r:"), e = f.script.find("the formation error");
  REQUIRE(u != std::string::npos);
  REQUIRE(r != std::string::npos);
  CHECK(u < r);
  CHECK(r < e);
  // u's panel: both vehicles (columns 2-3 and 6-7) and the larger bound 15 N; r's: 2 N·m.
  const std::string u_panel = f.script.substr(u, r - u), r_panel = f.script.substr(r, e - r);
  CHECK(u_panel.find("using 1:3 ") != std::string::npos);
  CHECK(u_panel.find("using 1:7 ") != std::string::npos);
  CHECK(u_panel.find("±15 N'") != std::string::npos);
  CHECK(r_panel.find("using 1:5 ") != std::string::npos);
  CHECK(r_panel.find("using 1:3 ") == std::string::npos);
  CHECK(r_panel.find("±2 N·m'") != std::string::npos);
  CHECK(f.caption.find("J (late)") != std::string::npos);
}

}  // namespace disturbance_figure_test_file
}  // namespace auvform::report_test
