#include "lyapunov/nn_features.hpp"

#include <algorithm>

namespace auvform {
namespace lyapunov {

NnInput BuildNnInput(const VehicleSignals<double>& s, const PlantState<double>& x,
                     const Eigen::Vector3d& a_ff) {
  NnInput xbar;
  xbar[0] = 1.0;
  xbar.segment<3>(1) = s.tanh_e;
  xbar.segment<3>(4) = s.e_dot;
  xbar.segment<3>(7) = s.target.velocity;
  xbar.segment<3>(10) = a_ff;
  xbar[13] = std::sin(x[plant::kTheta]);
  xbar[14] = std::cos(x[plant::kTheta]);
  xbar[15] = std::sin(x[plant::kPsi]);
  xbar[16] = std::cos(x[plant::kPsi]);
  xbar.segment<5>(17) = x.segment<5>(plant::kU);
  return xbar;
}

Eigen::VectorXd HiddenLayer(const Eigen::Ref<const Eigen::MatrixXd>& v_hat, double v_max,
                            const NnInput& xbar) {
  const double sv = BallScale(v_hat.squaredNorm(), v_max);
  const Eigen::VectorXd z = sv * (v_hat.transpose() * xbar);
  Eigen::VectorXd sigma_bar(z.size() + 1);
  sigma_bar[0] = 1.0;
  for (Eigen::Index k = 0; k < z.size(); ++k) sigma_bar[k + 1] = math::Sigmoid(z[k]);
  return sigma_bar;
}

Eigen::MatrixXd ReadOutputWeights(const FormationController& ctl, int i,
                                  const Eigen::VectorXd& y, const FleetLayout& layout) {
  const int nh = ctl.vehicle(i).hidden;
  const double* base = y.data() + layout.ControllerOffset(i) + ctl.WOffset(i);
  return Eigen::Map<const Eigen::MatrixXd>(base, nh + 1, 3);
}

Eigen::MatrixXd ReadInputWeights(const FormationController& ctl, int i,
                                 const Eigen::VectorXd& y, const FleetLayout& layout) {
  const int nh = ctl.vehicle(i).hidden;
  const double* base = y.data() + layout.ControllerOffset(i) + ctl.VOffset(i);
  return Eigen::Map<const Eigen::MatrixXd>(base, kNnInputs, nh);
}

AdaptiveTerms EvalAdaptiveTerms(const FormationController& ctl, int i,
                                const VehicleSignals<double>& s, const Eigen::Vector3d& a_ff,
                                const Eigen::VectorXd& y, const FleetLayout& layout) {
  const VehicleControlConfig& cfg = ctl.vehicle(i);
  AdaptiveTerms out;
  if (cfg.nn_enabled) {
    const PlantState<double> x = y.segment<kPlantSize>(layout.PlantOffset(i));
    out.xbar = BuildNnInput(s, x, a_ff);
    const Eigen::MatrixXd w_hat = ReadOutputWeights(ctl, i, y, layout);
    const Eigen::MatrixXd v_hat = ReadInputWeights(ctl, i, y, layout);
    const double sw = BallScale(w_hat.squaredNorm(), cfg.w_max);
    out.nn_output = sw * (w_hat.transpose() * HiddenLayer(v_hat, cfg.v_max, out.xbar));
  }
  if (cfg.robust_enabled) {
    const double rho = y[layout.ControllerOffset(i) + ctl.RhoOffset(i)];
    out.rho_hat = std::min(std::max(rho, 0.0), cfg.rho_max);
  }
  return out;
}

}  // namespace lyapunov
}  // namespace auvform
