// One law, three users: the controller, the Lyapunov monitor and the adversary's
// simulation evaluate the same x̄, NN output, ρ̂, state derivative and after-step
// projection for the same state, bit for bit. A second copy of any §4 piece (theory §4.2–
// §4.5) that drifts from the controller's fails here.
#include <catch2/catch.hpp>

#include <cmath>

#include "adversary/simulation.hpp"
#include "lyapunov/nn_features.hpp"
#include "model/simulate.hpp"
#include "tests/controller/default_scenario.hpp"

namespace auvform {
namespace law_agreement_test_file {

/// The default scenario after 3 s of flight, with vehicle 1's estimates pushed past their
/// balls and vehicle 2's ρ̂ below 0, so the clamps and the projection are active.
Eigen::VectorXd TestState(const test::FormationSystem& system) {
  Eigen::VectorXd y = system.InitialState();
  IntegratorSettings st = test::DefaultIntegrator(3.0);
  Simulate(system, &y, st, nullptr);
  const FormationController& c = system.controller();
  const int off1 = system.layout().ControllerOffset(1);
  const EstimateLayout l1 = c.Layout(1);
  for (int k = 0; k < l1.w_size() + l1.v_size(); ++k) y[off1 + k] = 50.0 * std::sin(1.0 + k);
  y[off1 + l1.rho_offset()] = c.vehicle(1).rho_max + 5.0;
  y[system.layout().ControllerOffset(2) + c.Layout(2).rho_offset()] = -1.0;
  return y;
}

TEST_CASE("controller, Lyapunov monitor and adversary evaluate the law identically") {
  const test::FormationScenario sc = test::DefaultScenario(10.0);
  const test::FormationSystem system = test::MakeSystem(sc);
  const FormationController& c = system.controller();
  const Eigen::VectorXd y = TestState(system);
  const double t = 3.0;
  const ReferenceSample ref = EvalReference(c.config().reference, t);

  // The adversary's system with the scenario's own disturbance (no channel replaced).
  adversary::AdversarySource<double> source;
  source.start = 0.0;
  source.slot.assign(sc.fleet.size(), {-1, -1, -1, -1, -1});
  for (const VehicleConfig& veh : sc.fleet) source.params.push_back(veh.params);
  const adversary::AdversarialSystem<double> adversarial(
      sc.fleet, FormationController(sc.formation, sc.fleet), source);

  for (int i = 0; i < system.vehicle_count(); ++i) {
    INFO("vehicle " << i);
    const VehicleSignals<double> s = c.CalcSignals<double>(i, ref, y, system.layout());
    const AdaptiveTerms<double> law = c.CalcAdaptiveTerms(i, ref, y, system.layout(), s);
    const AdaptiveTerms<double> monitor = lyapunov::EvalAdaptiveTerms(c, i, ref, s, y, system.layout());
    const VehicleSignals<double> sa =
        adversarial.controller().CalcSignals<double>(i, ref, y, adversarial.layout());
    const AdaptiveTerms<double> adv =
        adversarial.controller().CalcAdaptiveTerms(i, ref, y, adversarial.layout(), sa);
    CHECK(monitor.xbar == law.xbar);
    CHECK(adv.xbar == law.xbar);
    CHECK(monitor.nn_output == law.nn_output);
    CHECK(adv.nn_output == law.nn_output);
    CHECK(monitor.rho_hat == law.rho_hat);
    CHECK(adv.rho_hat == law.rho_hat);
    // x̄ as theory §4.2 lists it, from the plant state directly.
    const PlantState<double> x = y.segment<kPlantSize>(system.layout().PlantOffset(i));
    CHECK(law.xbar[13] == std::sin(x[plant::kTheta]));
    CHECK(law.xbar[16] == std::cos(x[plant::kPsi]));
    CHECK(law.xbar.segment<5>(17) == x.segment<5>(plant::kU));
    // The commanded torque is the law's terms put together (theory §4.1).
    Vec3<double> tau_zeta = law.nn_output;
    const VehicleControlConfig& cfg = c.vehicle(i);
    for (int k = 0; k < 3; ++k) {
      tau_zeta[k] = -cfg.kp[k] * s.tanh_e[k] - cfg.kd[k] * s.tanh_r[k] + law.nn_output[k] -
                    law.rho_hat * std::tanh(s.r[k] / cfg.epsilon);
    }
    const Torque<double> tau = c.CalcVehicle<double>(i, t, y, system.layout(), nullptr, nullptr);
    CHECK((tau - CalcBodyTorque(s.T1, tau_zeta, cfg.L)).cwiseAbs().maxCoeff() <= 1e-12 * tau.norm());
  }
  CHECK(c.Layout(1).rho_offset() >= 0);
  CHECK(lyapunov::EvalAdaptiveTerms(c, 1, ref, c.CalcSignals<double>(1, ref, y, system.layout()), y,
                                    system.layout()).rho_hat == c.vehicle(1).rho_max);

  // The whole vector field, and the after-step projection, in the two simulations.
  Eigen::VectorXd dy_plain(y.size()), dy_adversarial(y.size());
  system.CalcDerivative(t, y, &dy_plain, nullptr);
  adversarial.CalcDerivative(t, y, &dy_adversarial, nullptr);
  CHECK(dy_adversarial == dy_plain);
  Eigen::VectorXd projected_plain = y, projected_adversarial = y;
  system.PostStep(&projected_plain);
  adversary::PostStepAll(adversarial.controller(), adversarial.layout(), &projected_adversarial);
  CHECK(projected_adversarial == projected_plain);
  CHECK(projected_plain != y);  // the projection was active
  const int off1 = system.layout().ControllerOffset(1);
  const EstimateLayout l1 = c.Layout(1);
  CHECK(projected_plain.segment(off1 + l1.w_offset(), l1.w_size()).norm() ==
        Approx(c.vehicle(1).w_max).epsilon(1e-14));
  CHECK(projected_plain.segment(off1 + l1.v_offset(), l1.v_size()).norm() ==
        Approx(c.vehicle(1).v_max).epsilon(1e-14));
}

}  // namespace law_agreement_test_file
}  // namespace auvform
