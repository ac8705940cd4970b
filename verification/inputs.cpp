#include "verification/inputs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "common/arb_interval.hpp"
#include "common/math.hpp"
#include "controller/formation_controller.hpp"
#include "controller/gains.hpp"
#include "controller/transformation.hpp"
#include "lyapunov/second_order.hpp"

namespace auvform {
namespace verification {
namespace {

/// Every parameter of a and b equal (masses, damping, restoring: O8's field and F_free read
/// them all).
bool SameParams(const AuvParams<double>& a, const AuvParams<double>& b) {
  for (const AuvParamSpec& p : kAuvParams) {
    if (a.*(p.field) != b.*(p.field)) return false;
  }
  return true;
}

/// The controller's nominal model of a vehicle: its stated one, else the plant's.
const AuvParams<double>& NominalOf(const VehicleConfig& v) { return v.nominal ? *v.nominal : v.params; }

/// Same verification inputs: gains (not the formation graph or seed), the plant's and the
/// nominal parameters, the compensation, limits, d̄.
bool SameInputs(const VehicleConfig& a, const VehicleControlConfig& ga, const VehicleConfig& b,
                const VehicleControlConfig& gb) {
  const bool params = SameParams(a.params, b.params) && SameParams(NominalOf(a), NominalOf(b));
  const bool limits = a.limits.tau_u == b.limits.tau_u && a.limits.tau_q == b.limits.tau_q &&
                      a.limits.tau_r == b.limits.tau_r;
  const bool gains = SameGainValues(ga, gb) && ga.hidden == gb.hidden &&
                     ga.nn_enabled == gb.nn_enabled && ga.robust_enabled == gb.robust_enabled &&
                     ga.compensation == gb.compensation;
  return params && limits && gains && a.disturbance.bound == b.disturbance.bound;
}

/// Vehicle i and every leader up its chain have nominal parameters equal to the plant's.
bool ChainModelExact(const Fleet& fleet, const FormationConfig& formation, int i) {
  for (int v = i, steps = 0; v >= 0 && steps <= static_cast<int>(fleet.size());
       v = formation.vehicles[static_cast<std::size_t>(v)].leader, ++steps) {
    const VehicleConfig& c = fleet[static_cast<std::size_t>(v)];
    if (!SameParams(NominalOf(c), c.params)) return false;
  }
  return true;
}

/// Upper end of the interval enclosure of V_e = ½rᵀMr + Σ k_pk ln cosh e_k (theory §5),
/// evaluated with the controller's own error signals in arithmetic I (Interval or ArbInterval).
template <class I>
double CalcComputableLyapunov(const FormationController& controller, int v,
                              const VecX<double>& y, const FleetLayout& layout,
                              const VehicleControlConfig& g, const AuvParams<double>& params) {
  const VecX<I> yi = y.cast<I>();
  const VehicleSignals<I> s = controller.CalcSignals<I>(v, 0.0, yi, layout);
  const Vec3<I> lambda_m = CalcLambdaM<I>(params, g.L);
  const Mat3<I> M = CalcInertiaM(s.T1, lambda_m);
  const Vec3<I> Mr = M * s.r;
  I v_e = I(0.5) * s.r.dot(Mr);
  for (int k = 0; k < 3; ++k) v_e += I::DecimalAndBinary(g.kp[k]) * math::LogCosh(s.e[k]);
  return v_e.upper();
}

/// A scenario number enclosed as decimal and binary, in arithmetic I.
template <class I = Interval>
I Lift(double x) { return I::DecimalAndBinary(x); }

template <class I>
I Norm(const I& a, const I& b, const I& c) {
  return sqrt(square(a) + square(b) + square(c));
}

/// One vehicle's body-frame bounds, decimal inputs enclosed: b̄ = [d̄_u,
/// d̄_r/L + m66 d̄_v/(L²m22), d̄_q/L + m55 d̄_w/(L²m33)] (theory §3) and
/// Λ_M = diag(m11, m66/L², m55/L²) (§2).
template <class I = Interval>
struct BodyBounds {
  std::array<I, 3> b, lambda_m;
};

template <class I = Interval>
BodyBounds<I> CalcBodyBounds(const AuvParams<double>& p, double L_value, const Eigen::Matrix<double, 5, 1>& d) {
  const I L = Lift<I>(L_value);
  const I L2 = L * L;
  BodyBounds<I> v;
  v.b = {Lift<I>(d[0]), Lift<I>(d[4]) / L + Lift<I>(p.m66) * Lift<I>(d[1]) / (L2 * Lift<I>(p.m22)),
         Lift<I>(d[3]) / L + Lift<I>(p.m55) * Lift<I>(d[2]) / (L2 * Lift<I>(p.m33))};
  v.lambda_m = {Lift<I>(p.m11), Lift<I>(p.m66) / L2, Lift<I>(p.m55) / L2};
  return v;
}

/// CalcDisturbancePartBound in arithmetic I.
template <class I>
I DisturbancePartBound(const Fleet& fleet, const FormationConfig& formation, int i, double theta_max) {
  const auto iu = static_cast<std::size_t>(i);
  const VehicleControlConfig& gi = formation.vehicles.at(iu);
  const BodyBounds<I> vi = CalcBodyBounds<I>(fleet.at(iu).params, gi.L, fleet[iu].disturbance.bound);
  const I own = Norm(vi.b[0], vi.b[1], vi.b[2]);
  if (gi.leader < 0) return own;
  const auto j = static_cast<std::size_t>(gi.leader);
  const BodyBounds<I> vj = CalcBodyBounds<I>(fleet.at(j).params, formation.vehicles.at(j).L, fleet[j].disturbance.bound);
  // ‖Λ_M,j⁻¹ b̄_j‖₂
  I leader_acc = Norm(vj.b[0] / vj.lambda_m[0], vj.b[1] / vj.lambda_m[1], vj.b[2] / vj.lambda_m[2]);
  if (gi.rotating_offset) {
    const I cos_min(cos(I(theta_max)).lower());
    if (!(cos_min.lower() > 0.0)) {
      throw std::invalid_argument("the rotating-offset disturbance bound needs theta_max < pi/2 rad");
    }
    const auto& dj = fleet[j].disturbance.bound;
    leader_acc += Lift<I>(dj[4]) * sqrt(square(Lift<I>(gi.offset[0])) + square(Lift<I>(gi.offset[1]))) /
                  (Lift<I>(fleet[j].params.m66) * cos_min);
  }
  const I m2 = max(vi.lambda_m[0], max(vi.lambda_m[1], vi.lambda_m[2]));
  return own + m2 * leader_acc;
}

/// F_free(x̄(0)) of a vehicle on the reference in both arithmetics (the state is the
/// scenario's binary doubles, the reference at t = 0 as the controller evaluates it).
StartForce CalcStartForce(const FormationController& controller, int v, const VecX<double>& y,
                          const FleetLayout& layout, const VehicleConfig& vehicle) {
  const ReferenceSample ref = EvalReference(controller.config().reference, 0.0);
  StartForce out;
  out.vehicle = vehicle.name;
  out.value = lyapunov::CalcFreeForceOnReference<double>(controller, v, ref, y, layout, vehicle.params);
  const Vec3<Interval> boost =
      lyapunov::CalcFreeForceOnReference<Interval>(controller, v, ref, y.cast<Interval>(), layout, vehicle.params);
  const VecX<ArbInterval> y_arb = y.unaryExpr([](double x) { return ArbInterval(x); });
  const Vec3<ArbInterval> arb =
      lyapunov::CalcFreeForceOnReference<ArbInterval>(controller, v, ref, y_arb, layout, vehicle.params);
  out.norm_lower = Norm(boost[0], boost[1], boost[2]).lower();
  out.norm_lower_arb = Norm(arb[0], arb[1], arb[2]).lower();
  return out;
}

/// A follower's start point (verification/leader_force.hpp): F⁰_i = F_free(x̄(0)) with its
/// leader's applied torque set to 0 in both arithmetics, and the numbers that bound that
/// torque's force (the leader's masses, L, attitude at t = 0 and limits; the follower's own).
FollowerStartForce CalcFollowerStartForce(const FormationController& controller, int v, const VecX<double>& y,
                                          const FleetLayout& layout, const Fleet& fleet) {
  const ReferenceSample ref = EvalReference(controller.config().reference, 0.0);
  const VehicleControlConfig& g = controller.vehicle(v);
  const auto i = static_cast<std::size_t>(v), j = static_cast<std::size_t>(g.leader);
  const AuvParams<double>& p = fleet[i].params;
  const AuvParams<double>& pj = fleet[j].params;
  FollowerStartForce out;
  out.vehicle = fleet[i].name;
  out.leader = fleet[j].name;
  out.value = lyapunov::CalcFollowerFreeForceWithoutLeaderTorque<double>(controller, v, ref, y, layout, p, pj);
  const Vec3<Interval> boost = lyapunov::CalcFollowerFreeForceWithoutLeaderTorque<Interval>(
      controller, v, ref, y.cast<Interval>(), layout, p, pj);
  const VecX<ArbInterval> y_arb = y.unaryExpr([](double x) { return ArbInterval(x); });
  const Vec3<ArbInterval> arb =
      lyapunov::CalcFollowerFreeForceWithoutLeaderTorque<ArbInterval>(controller, v, ref, y_arb, layout, p, pj);
  out.norm_lower = Norm(boost[0], boost[1], boost[2]).lower();
  out.norm_lower_arb = Norm(arb[0], arb[1], arb[2]).lower();
  const PlantState<double>& x = fleet[i].initial;
  const PlantState<double>& xj = fleet[j].initial;
  out.m11 = p.m11, out.m55 = p.m55, out.m66 = p.m66, out.L = g.L;
  out.theta = x[plant::kTheta], out.psi = x[plant::kPsi];
  out.leader_m11 = pj.m11, out.leader_m55 = pj.m55, out.leader_m66 = pj.m66;
  out.leader_L = controller.vehicle(static_cast<int>(j)).L;
  out.leader_theta = xj[plant::kTheta], out.leader_psi = xj[plant::kPsi];
  out.leader_limits = fleet[j].limits.AsVector();
  out.rotating_offset = g.rotating_offset;
  if (g.rotating_offset) out.offset = g.offset;
  return out;
}

}  // namespace

std::vector<InitialCoreState> CalcInitialCoreStates(const Fleet& fleet,
                                                    const FormationConfig& formation) {
  const FormationController controller(formation, fleet);
  std::vector<int> sizes;
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    sizes.push_back(controller.StateSize(static_cast<int>(i)));
  }
  const FleetLayout layout = FleetLayout::Make(sizes);
  VecX<double> y = VecX<double>::Zero(layout.total);
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    y.segment<kPlantSize>(layout.PlantOffset(static_cast<int>(i))) = fleet[i].initial;
  }
  std::vector<InitialCoreState> states;
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    const int v = static_cast<int>(i);
    const VehicleSignals<double> s = controller.CalcSignals<double>(v, 0.0, y, layout);
    const VehicleControlConfig& g = formation.vehicles[i];
    InitialCoreState c{s.e, s.e_dot, s.r,
                       CalcComputableLyapunov<Interval>(controller, v, y, layout, g, fleet[i].params)};
    c.v_e_arb = CalcComputableLyapunov<ArbInterval>(controller, v, y, layout, g, fleet[i].params);
    const EstimateLayout l = controller.Layout(v);
    if (l.nn) {
      std::vector<double> state(static_cast<std::size_t>(l.size()));
      controller.InitState(v, state.data());
      const Eigen::Map<const Eigen::VectorXd> vhat(state.data() + l.v_offset(), l.v_size());
      c.vhat_frobenius = vhat.norm();
    }
    if (formation.vehicles[i].leader < 0) {
      c.start_force = CalcStartForce(controller, v, y, layout, fleet[i]);
    } else {
      c.follower_force = CalcFollowerStartForce(controller, v, y, layout, fleet);
    }
    states.push_back(c);
  }
  return states;
}

std::string UncoveredBy(const Fleet& fleet, const FormationConfig& formation) {
  for (std::size_t i = 0; i < fleet.size() && i < formation.vehicles.size(); ++i) {
    if (fleet[i].uncertainty.Declared()) {
      return "vehicle " + fleet[i].name + " declares a model-uncertainty class ('uncertainty:'), which "
             "the certificate does not cover yet: its bounds would have to hold over the whole parameter "
             "box, not at the stated plant alone (docs/theory.md section 4.10)";
    }
  }
  return "";
}

void SetWindowStart(VerificationInputs* in, double start) {
  for (VehicleGroup& g : in->groups) g.window_start = start;
}

VerificationInputs MakeVerificationInputs(const Fleet& fleet, const FormationConfig& formation,
                                          double theta_max) {
  if (fleet.empty() || fleet.size() != formation.vehicles.size()) {
    throw std::invalid_argument("verification needs a formation scenario with one controller "
                                "entry per vehicle (fleet has " + std::to_string(fleet.size()) +
                                ", formation " + std::to_string(formation.vehicles.size()) + ")");
  }
  if (const std::string why = UncoveredBy(fleet, formation); !why.empty()) {
    throw std::invalid_argument(why);
  }
  const std::vector<InitialCoreState> initial = CalcInitialCoreStates(fleet, formation);
  VerificationInputs in;
  in.theta_max = theta_max;
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    VehicleGroup* group = nullptr;
    for (auto& g : in.groups) {
      const auto first = static_cast<std::size_t>(g.vehicles.front());
      if (SameInputs(fleet[first], formation.vehicles[first], fleet[i], formation.vehicles[i])) {
        group = &g;
      }
    }
    if (group == nullptr) {
      in.groups.emplace_back();
      group = &in.groups.back();
      group->gains = formation.vehicles[i];
      group->params = fleet[i].params;
      group->limits = fleet[i].limits;
      group->disturbance_bound = fleet[i].disturbance.bound;
      group->reference = formation.reference;
      group->compensation = formation.vehicles[i].compensation;
      group->nominal = NominalOf(fleet[i]);
    }
    group->vehicles.push_back(static_cast<int>(i));
    group->model_exact = group->model_exact && ChainModelExact(fleet, formation, static_cast<int>(i));
    AddInternalInputs(fleet, formation, static_cast<int>(i), group->params, &group->internal);
    group->e0_max = group->e0_max.cwiseMax(initial[i].e.cwiseAbs());
    group->r0_max = group->r0_max.cwiseMax(initial[i].r.cwiseAbs());
    group->v_e0_max = std::max(group->v_e0_max, initial[i].v_e);
    group->v_e0_max_arb = std::max(group->v_e0_max_arb, initial[i].v_e_arb);
    group->vhat0_frobenius = std::max(group->vhat0_frobenius, initial[i].vhat_frobenius);
    const Interval part = CalcDisturbancePartBound(fleet, formation, static_cast<int>(i), theta_max);
    group->f_dist_bound = std::max(group->f_dist_bound, part.upper());
    group->f_dist_bound_arb =
        std::max(group->f_dist_bound_arb, CalcDisturbancePartBoundArb(fleet, formation, static_cast<int>(i), theta_max).upper());
    if (initial[i].start_force) {
      group->start_forces.push_back(*initial[i].start_force);
    } else {
      ++group->followers;
      group->follower_forces.push_back(*initial[i].follower_force);
    }
    const bool follower = formation.vehicles[i].leader >= 0;
    if (group->f_dist_bound_source.empty() || follower) {
      group->f_dist_bound_source = follower ? "follower" : "leader";
    }
  }
  FinishInternalInputs(&in);
  if (in.groups.size() > 1) {
    for (auto& g : in.groups) {
      for (int v : g.vehicles) {
        g.tag += (g.tag.empty() ? "" : ",") + fleet[static_cast<std::size_t>(v)].name;
      }
    }
  }
  return in;
}

Interval CalcDisturbanceForceBound(const AuvParams<double>& p, double L,
                                   const Eigen::Matrix<double, 5, 1>& d_bar) {
  const BodyBounds<> v = CalcBodyBounds(p, L, d_bar);
  return Norm(v.b[0], v.b[1], v.b[2]);
}

Interval CalcDisturbancePartBound(const Fleet& fleet, const FormationConfig& formation, int i,
                                  double theta_max) {
  return DisturbancePartBound<Interval>(fleet, formation, i, theta_max);
}

ArbInterval CalcDisturbancePartBoundArb(const Fleet& fleet, const FormationConfig& formation, int i,
                                        double theta_max) {
  return DisturbancePartBound<ArbInterval>(fleet, formation, i, theta_max);
}

}  // namespace verification
}  // namespace auvform
