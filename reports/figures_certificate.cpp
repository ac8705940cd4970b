// The verification figures of the report: O3's torque sup over the attitude
// envelope (theory §4) and O7's boxes in the (e, r) plane (theory §6).
#include <algorithm>
#include <cmath>

#include "controller/transformation.hpp"
#include "reports/figures.hpp"
#include "reports/report_facts.hpp"
#include "verification/obligation.hpp"

namespace auvform {
namespace report {
namespace {

using nlohmann::json;

constexpr int kThetaPoints = 57, kPsiPoints = 121;

/// T_j = k_pj + k_dj + W_M √(N_h+1) + ρ_M (theory §4, the terms that are switched on).
Eigen::Vector3d BoxWeights(const VehicleControlConfig& g) {
  const double nn = g.nn_enabled ? g.w_max * std::sqrt(g.hidden + 1.0) : 0.0;
  const double rho = g.robust_enabled ? g.rho_max : 0.0;
  return g.kp + g.kd + Eigen::Vector3d::Constant(nn + rho);
}

/// sup over |τ_ζ,c,j| ≤ T_j of |τ_c,k| = Σ_j |J_jk| T_j, with J = T₁B_L (theory §2, §4).
double TorqueSup(double theta, double psi, int k, double L, const Eigen::Vector3d& T) {
  const Mat3<double> J = CalcJacobian(CalcRotationT1(theta, psi), L);
  return J.col(k).cwiseAbs().dot(T);
}

std::string O3Panel(const ReportData& data, int k, const Eigen::Vector3d& T, Figure* f) {
  const auto& g = data.scenario.formation.vehicles.front();
  const double limit = data.scenario.fleet.front().limits.AsVector()[k];
  const double tm = data.scenario.integrator.theta_max;
  DataWriter w("theta[rad] psi[rad] sup|tau_c," + std::string(1, "uqr"[k]) + "|[" + (k ? "N*m" : "N") + "]");
  double lo = INFINITY, hi = 0.0;
  for (int i = 0; i < kThetaPoints; ++i) {
    const double theta = -tm + 2.0 * tm * i / (kThetaPoints - 1);
    for (int j = 0; j < kPsiPoints; ++j) {
      const double psi = -M_PI + 2.0 * M_PI * j / (kPsiPoints - 1);
      const double s = TorqueSup(theta, psi, k, g.L, T);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
      w.Row({theta, psi, s});
    }
    w.Break();
  }
  const std::string file = "o3_heatmap-" + std::string(1, "uqr"[k]) + ".dat";
  f->data_files.push_back({file, w.text()});
  std::string certified;
  for (const auto& o : CertificateObligations(data, verification::recipe::kO3Box)) {
    if (o.o3_inputs().channel == k && o.IsUngroupedO3()) {
      certified = "; O3 certified sup " + Num(o.o3_details().certified_sup, 5);
    }
  }
  const std::string where = lo > limit ? "above τ̄ at every attitude" : hi <= limit ? "below τ̄ everywhere" : "red: |τ_c| = τ̄";
  const double dt = tm / (kThetaPoints - 1), dp = M_PI / (kPsiPoints - 1);
  std::string s = "set title " + QuotedLines({std::string("channel ") + "uqr"[k] + ": τ̄ = " + Num(limit) + " " + kChannelUnit[k] +
                                                  ", grid max " + Num(hi, 5) + " " + kChannelUnit[k] + certified,
                                              "(" + where + ")"}) +
                  " font ',10'\nset cblabel " + Enh(std::string("sup |τ_{c,") + "uqr"[k] + "}| [" + kChannelUnit[k] + "]") +
                  "\nset cbrange [0:" + Num(1.02 * std::max(hi, limit), 8) + "]\nset cbtics auto\nset cbtics add (" +
                  Enh("τ̄ = " + Num(limit)) + " " + Num(limit, 10) + ")\nset xrange [" + Num(-tm - dt, 8) + ":" + Num(tm + dt, 8) + "]\nset yrange [" + Num(-M_PI - dp, 8) +
                  ":" + Num(M_PI + dp, 8) + "]\n";
  std::string plot = "'" + file + "' using 1:2:3 with image notitle";
  s += lo < limit && limit < hi ? "set key\n" : "unset key\n";
  if (lo < limit && limit < hi) {
    s += "set contour base\nset cntrparam levels discrete " + Num(limit, 10) +
         "\nunset surface\nset table $C" + std::to_string(k) + "\nsplot '" + file +
         "' using 1:2:3 with lines\nunset table\nunset contour\nset surface\n";
    plot += ", $C" + std::to_string(k) + " using 1:2 with lines lw 2.5 lc rgb '#e41a1c' title " +
            Enh("|τ_c| = τ̄ = " + Num(limit) + " " + kChannelUnit[k]);
  }
  return s + "plot " + plot + "\n";
}

}  // namespace

FigureSlot MakeO3HeatmapFigure(const ReportData& data) {
  FigureSlot slot{"o3_heatmap", "O3: torque sup over the attitude envelope", Absence{}};
  const auto& g = data.scenario.formation.vehicles.front();
  const Eigen::Vector3d T = BoxWeights(g);
  Figure f;
  f.id = slot.id;
  f.title = "O3: sup of |τ_{c,k}| over the box |τ_{ζ,c,j}| ≤ T_j at each attitude (T = " + Num(T[0]) + ", " +
            Num(T[1]) + ", " + Num(T[2]) + " N)";
  f.axis_labels = {"θ [rad]", "ψ [rad]", "sup |τ_{c,u}| [N]", "sup |τ_{c,q}| [N·m]", "sup |τ_{c,r}| [N·m]"};
  f.width = 1560;
  f.height = 560;
  f.script = "set multiplot layout 1,3 title " + Enh(f.title) + " font ',13'\n"
             "set xlabel 'θ [rad]'\nset ylabel 'ψ [rad]'\n"
             "set ytics ('−π' -pi, '−π/2' -pi/2, '0' 0, 'π/2' pi/2, 'π' pi)\n"
             "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21908d', 3 '#5dc963', 4 '#fde725')\n"
             "set key bottom right box opaque font ',9'\nset rmargin 12\n";
  for (int k = 0; k < 3; ++k) f.script += O3Panel(data, k, T, &f);
  f.script += "unset multiplot\n";
  f.caption = "For each pitch θ and yaw ψ of the attitude envelope |θ| ≤ θ_max, the largest commanded "
              "body torque the control law can ask for when every ζ-space component is at its "
              "saturation-bound T_j = k_p + k_d + W_M√(N_h+1) + ρ_M (docs/theory.md §4): sup |τ_c,k| = "
              "Σ_j |J_jk| T_j, computed from J = T₁B_L on a " + std::to_string(kThetaPoints) + " × " +
              std::to_string(kPsiPoints) + " grid (independently of O3's interval search, whose "
              "certified sup is quoted in each panel title). The colour scale starts at 0 and the "
              "limit τ̄ is marked on it: wherever the colour lies above τ̄ the actuator can saturate, "
              "so O3 cannot prove H_sat there. Gains of " +
              HtmlEscape(data.scenario.fleet.front().name) + ".";
  f.source = "computed from the scenario's gains with controller/transformation.hpp; O3 values from certificate.json";
  slot.content = std::move(f);
  return slot;
}

}  // namespace report
}  // namespace auvform
