#include "lyapunov/nn_features.hpp"

#include <algorithm>

namespace auvform {
namespace lyapunov {

Eigen::VectorXd HiddenLayer(const Eigen::Ref<const Eigen::MatrixXd>& v_hat, double v_max,
                            const NnInput& xbar) {
  const double sv = BallScale(v_hat.squaredNorm(), v_max);
  Eigen::VectorXd z(v_hat.cols()), dsigma(v_hat.cols()), sigma_bar(v_hat.cols() + 1);
  EvalHiddenLayer(v_hat, sv, xbar, &z, &sigma_bar, &dsigma);
  return sigma_bar;
}

Eigen::MatrixXd ReadOutputWeights(const FormationController& ctl, int i,
                                  const Eigen::VectorXd& y, const FleetLayout& layout) {
  const EstimateLayout l = ctl.Layout(i);
  const double* base = y.data() + layout.ControllerOffset(i) + l.w_offset();
  return Eigen::Map<const Eigen::MatrixXd>(base, l.hidden + 1, 3);
}

Eigen::MatrixXd ReadInputWeights(const FormationController& ctl, int i,
                                 const Eigen::VectorXd& y, const FleetLayout& layout) {
  const EstimateLayout l = ctl.Layout(i);
  const double* base = y.data() + layout.ControllerOffset(i) + l.v_offset();
  return Eigen::Map<const Eigen::MatrixXd>(base, kNnInputs, l.hidden);
}

AdaptiveTerms<double> EvalAdaptiveTerms(const FormationController& ctl, int i,
                                        const ReferenceSample& ref,
                                        const VehicleSignals<double>& s,
                                        const Eigen::VectorXd& y, const FleetLayout& layout) {
  return ctl.CalcAdaptiveTerms(i, ref, y, layout, s);
}

}  // namespace lyapunov
}  // namespace auvform
