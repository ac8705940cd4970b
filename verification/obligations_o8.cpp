// O8 (docs/theory.md §6.10): A0 decided by a robustly forward-invariant box of the internal
// dynamics (θ, β, v, w). For every face x_k = hi_k (lo_k) the k-th field component must be
// < 0 (> 0) over the face times every drive input, decided by interval branch and bound.
#include "verification/obligations_o8.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"
#include "controller/reference.hpp"
#include "verification/inputs.hpp"
#include "verification/internal_dynamics.hpp"
#include "verification/obligations.hpp"
#include "verification/predicate_util.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {

using nlohmann::json;

namespace {

constexpr double kPi = 3.141592653589793;

json Numbers(const std::vector<double>& xs) {
  json out = json::array();
  for (double x : xs) out.push_back(NumberJson(x));
  return out;
}

std::vector<double> NumbersFrom(const json& j) {
  std::vector<double> out;
  for (const json& x : j) out.push_back(NumberFrom(x));
  return out;
}

template <std::size_t N>
std::array<double, N> FixedFrom(const json& j) {
  const std::vector<double> v = NumbersFrom(j);
  if (v.size() != N) throw std::invalid_argument("expected " + std::to_string(N) + " numbers, got " + j.dump());
  std::array<double, N> out{};
  std::copy(v.begin(), v.end(), out.begin());
  return out;
}

}  // namespace

// ---- JSON forms ----

json O8Inputs::ToJson() const {
  json init = json::array();
  for (const auto& x : initial) init.push_back(Numbers({x.begin(), x.end()}));
  return {{"L", L}, {"m11", m11}, {"m22", m22}, {"m33", m33}, {"d22", d22}, {"d33", d33},
          {"d22q", d22q}, {"d33q", d33q}, {"d_bar_v", d_bar_v}, {"d_bar_w", d_bar_w},
          {"theta_max", theta_max}, {"reference", reference},
          {"reference_numbers", Numbers({reference_numbers.begin(), reference_numbers.end()})},
          {"lambda", Numbers({lambda.begin(), lambda.end()})},
          {"e_bar", e_bar ? NumberJson(*e_bar) : json()}, {"r_bar", r_bar ? NumberJson(*r_bar) : json()},
          {"initial", init}, {"followers", followers}, {"follower_depth", follower_depth},
          {"damping_differs", damping_differs}};
}

O8Inputs O8Inputs::FromJson(const json& j) {
  O8Inputs in;
  for (const auto& [key, field] : {std::pair<const char*, double*>{"L", &in.L}, {"m11", &in.m11}, {"m22", &in.m22},
                                   {"m33", &in.m33}, {"d22", &in.d22}, {"d33", &in.d33}, {"d22q", &in.d22q},
                                   {"d33q", &in.d33q}, {"d_bar_v", &in.d_bar_v}, {"d_bar_w", &in.d_bar_w},
                                   {"theta_max", &in.theta_max}}) {
    *field = j.at(key).get<double>();
  }
  in.reference = j.at("reference").get<std::string>();
  in.reference_numbers = FixedFrom<3>(j.at("reference_numbers"));
  in.lambda = FixedFrom<3>(j.at("lambda"));
  if (!j.at("e_bar").is_null()) in.e_bar = NumberFrom(j.at("e_bar"));
  if (!j.at("r_bar").is_null()) in.r_bar = NumberFrom(j.at("r_bar"));
  for (const json& x : j.at("initial")) in.initial.push_back(FixedFrom<4>(x));
  in.followers = j.at("followers").get<int>();
  in.follower_depth = j.at("follower_depth").get<int>();
  in.damping_differs = j.at("damping_differs").get<bool>();
  return in;
}

json O8Blocking::ToJson() const {
  return {{"face", face}, {"point", Numbers(point)}, {"field", NumberJson(field)}, {"confirmed", confirmed},
          {"reason", reason}};
}

O8Blocking O8Blocking::FromJson(const json& j) {
  return {j.at("face").get<std::string>(), NumbersFrom(j.at("point")), NumberFrom(j.at("field")),
          j.at("confirmed").get<bool>(), j.at("reason").get<std::string>()};
}

json O8Claims::ToJson() const {
  json b = json::array();
  for (const auto& side : box) b.push_back(Numbers({side[0], side[1]}));
  json f = json::array();
  for (const auto& [name, proved] : faces) f.push_back({{"face", name}, {"inward", proved}});
  return {{"not_checked", not_checked}, {"box", b}, {"initial_inside", initial_inside},
          {"theta_inside", theta_inside}, {"faces", f}, {"blocking", blocking ? blocking->ToJson() : json()}};
}

O8Claims O8Claims::FromJson(const json& j) {
  O8Claims c;
  c.not_checked = j.at("not_checked").get<std::string>();
  const json& b = j.at("box");
  if (b.size() != 4) throw std::invalid_argument("O8 box: expected 4 sides, got " + b.dump());
  for (std::size_t k = 0; k < 4; ++k) c.box[k] = FixedFrom<2>(b[k]);
  c.initial_inside = j.at("initial_inside").get<bool>();
  c.theta_inside = j.at("theta_inside").get<bool>();
  for (const json& f : j.at("faces")) c.faces.push_back({f.at("face").get<std::string>(), f.at("inward").get<bool>()});
  if (!j.at("blocking").is_null()) c.blocking = O8Blocking::FromJson(j.at("blocking"));
  return c;
}

// ---- the scenario's part ----

void AddInternalInputs(const Fleet& fleet, const FormationConfig& formation, int i,
                       const AuvParams<double>& params, InternalGroupInputs* group) {
  const auto iu = static_cast<std::size_t>(i);
  const AuvParams<double>& p = fleet.at(iu).params;
  if (p.d22 != params.d22 || p.d33 != params.d33 || p.d22q != params.d22q || p.d33q != params.d33q) {
    group->damping_differs = true;
  }
  const PlantState<double>& x = fleet[iu].initial;
  const Eigen::Vector3d vel = EvalReference(formation.reference, 0.0).velocity;
  const double chi = std::hypot(vel[0], vel[1]) > 0.0 ? std::atan2(vel[1], vel[0]) : 0.0;
  const double beta = std::remainder(x[plant::kPsi] - chi, 2.0 * kPi);
  const std::array<double, 4> initial{x[plant::kTheta], beta, x[plant::kV], x[plant::kW]};
  if (formation.vehicles.at(iu).leader < 0) {
    group->initial.push_back(initial);
    return;
  }
  FollowerChain chain;
  chain.initial = initial;
  for (int k = i; formation.vehicles.at(static_cast<std::size_t>(k)).leader >= 0;
       k = formation.vehicles[static_cast<std::size_t>(k)].leader) {
    chain.rotating = chain.rotating || formation.vehicles[static_cast<std::size_t>(k)].rotating_offset;
    chain.leaders.push_back(formation.vehicles[static_cast<std::size_t>(k)].leader);
    if (chain.leaders.size() > formation.vehicles.size()) {  // a cycle (the loader refuses them)
      chain.rotating = true;
      break;
    }
  }
  group->chains.push_back(std::move(chain));
}

void FinishInternalInputs(VerificationInputs* in) {
  for (VehicleGroup& g : in->groups) {
    for (const FollowerChain& chain : g.internal.chains) {
      bool inside = !chain.rotating;
      for (int j : chain.leaders) {
        inside = inside && std::find(g.vehicles.begin(), g.vehicles.end(), j) != g.vehicles.end();
      }
      if (!inside) {
        ++g.internal.followers;
        continue;
      }
      g.internal.initial.push_back(chain.initial);
      g.internal.follower_depth = std::max(g.internal.follower_depth, static_cast<int>(chain.leaders.size()));
    }
  }
}

std::string O8NotCheckedReason(const O8Inputs& in) {
  if (in.reference == "waypoints") {
    return "waypoint reference: it starts at rest and turns at its corners, so its heading rate is not bounded here";
  }
  if (in.initial.empty()) {
    return "follower: the target velocity is the leader's (in another group, or with a rotating offset), "
           "not bounded here";
  }
  if (in.damping_differs) return "the group's vehicles differ in sway or heave damping";
  if (!(in.theta_max < kPi / 2)) return "theta_max >= pi/2: psi_dot = r / cos(theta) is singular in the envelope";
  return "";
}

namespace {

// ---- the drive ranges and the field, in arithmetic I ----

template <class I>
I Lift(double x) { return I::DecimalAndBinary(x); }

/// The ranges of the 6 drive inputs (docs/theory.md §6.10): ζ̇_path = (V_h, 0, v_z) + R_z(χ_d)ᵀė
/// with |ė_k| ≤ r̄ + λ_k tanh ē and ‖ė‖ ≤ √(r̄² + 2λ_max² ln cosh ē) (the smaller of the two), so
/// the horizontal part of R_z(χ_d)ᵀė has each component within ρ, the smaller of
/// ‖(ė_x, ė_y)‖'s per-axis bound and the joint one; χ̇_d; |τ_wv| ≤ d̄_v, |τ_ww| ≤ d̄_w.
template <class I>
std::array<I, 6> DriveRanges(const O8Inputs& in) {
  const auto& n = in.reference_numbers;
  const I sym(-1.0, 1.0);
  I speed, climb, rate;
  if (in.reference == "helix") {
    speed = abs(Lift<I>(n[0]) * Lift<I>(n[1]));
    climb = Lift<I>(n[2]);
    rate = Lift<I>(n[1]);
  } else {
    speed = sqrt(square(Lift<I>(n[0])) + square(Lift<I>(n[1])));
    climb = Lift<I>(n[2]);
    rate = I(0.0);
  }
  // Without O4's level box the box is checked for perfect tracking (e_dot = 0) only. A
  // follower k links from the reference sees the k leaders' e_dot too.
  std::array<I, 3> e_dot{I(0.0), I(0.0), I(0.0)};
  I rho(0.0);
  if (in.e_bar && in.r_bar) {
    const I e_bar(*in.e_bar), r_bar(*in.r_bar), links(static_cast<double>(1 + in.follower_depth));
    for (int k = 0; k < 3; ++k) e_dot[k] = links * (r_bar + Lift<I>(in.lambda[k]) * tanh(e_bar));
    rho = sqrt(square(e_dot[0]) + square(e_dot[1]));
    // On {V <= V_bar}: 1/2 m1 |r|^2 + k_p sum ln cosh e_k <= V_bar and tanh^2 <= 2 ln cosh, so
    // |e_dot| <= |r| + lambda_max |tanh e| <= sqrt(r_bar^2 + 2 lambda_max^2 ln cosh e_bar) by
    // Cauchy-Schwarz (docs/theory.md §6.10): one bound for the whole vector, kept where smaller.
    I lambda_max = Lift<I>(in.lambda[0]);
    for (int k = 1; k < 3; ++k) lambda_max = max(lambda_max, Lift<I>(in.lambda[k]));
    const I joint = links * sqrt(square(r_bar) + I(2.0) * square(lambda_max) * math::LogCosh(e_bar));
    auto tighter = [](const I& a, const I& b) { return b.upper() < a.upper() ? b : a; };
    for (int k = 0; k < 3; ++k) e_dot[k] = tighter(e_dot[k], joint);
    rho = tighter(rho, joint);
  }
  // c ± radius (c itself for a zero radius: outward rounding would widen 0 · [−1, 1]).
  auto spread = [&sym](const I& c, const I& radius) { return radius.upper() == 0.0 ? c : c + sym * radius; };
  return {spread(speed, rho), spread(I(0.0), rho), spread(climb, e_dot[2]), rate,
          spread(I(0.0), Lift<I>(in.d_bar_v)), spread(I(0.0), Lift<I>(in.d_bar_w))};
}

/// The masses and damping that enter θ̇, β̇, v̇, ẇ, each through `lift`; the surge, pitch and
/// yaw coefficients do not enter them (m55 = m66 = 1 only keeps their unused rows finite).
template <class T, class LiftFn>
AuvParams<T> ParamsWith(const O8Inputs& in, LiftFn lift) {
  AuvParams<T> p = AuvParams<double>{}.Cast<T>();
  p.m11 = lift(in.m11);
  p.m22 = lift(in.m22);
  p.m33 = lift(in.m33);
  p.d22 = lift(in.d22);
  p.d33 = lift(in.d33);
  p.d22q = lift(in.d22q);
  p.d33q = lift(in.d33q);
  p.m55 = p.m66 = T(1.0);
  return p;
}

/// Enclosed as decimal and binary, in arithmetic I.
template <class I>
AuvParams<I> ParamsOf(const O8Inputs& in) {
  return ParamsWith<I>(in, [](double x) { return Lift<I>(x); });
}

/// The same numbers in double (the point slack, the equilibrium and the blocking value).
AuvParams<double> ParamsOfDouble(const O8Inputs& in) {
  return ParamsWith<double>(in, [](double x) { return x; });
}

/// Field component k at a 10-D point or box (θ, β, v, w, along, across, down, χ̇_d, τ_wv, τ_ww).
template <class T, class TP>
T FieldComponent(const AuvParams<TP>& params, const T& L, const std::vector<T>& b, int k) {
  const InternalState<T> x{b[0], b[1], b[2], b[3]};
  const InternalDrive<T> d{b[4], b[5], b[6], b[7], b[8], b[9]};
  return CalcInternalDerivative(params, L, x, d)[static_cast<std::size_t>(k)];
}

double FieldAt(const O8Inputs& in, const std::vector<double>& point, int face) {
  return FieldComponent(ParamsOfDouble(in), in.L, point, face / 2);
}

std::string FaceName(int face) { return std::string(internal::kNames[face / 2]) + (face % 2 ? "_hi" : "_lo"); }

/// The dimensions worth splitting on face k: those that occur more than once in its field
/// component (χ̇_d, τ and the state a component is linear in are exact as intervals).
std::vector<int> SplitDims(int k) {
  switch (k) {
    case internal::kTheta: return {1, 4, 5, 6};
    case internal::kBeta: return {0, 4, 5};
    default: return {0, 1, 4, 5, 6};
  }
}

}  // namespace

Box O8FaceDomain(const O8Inputs& in, const std::array<std::array<double, 2>, 4>& box, int face) {
  Box d;
  for (int k = 0; k < 4; ++k) {
    const auto& side = box[static_cast<std::size_t>(k)];
    if (k == face / 2) {
      d.emplace_back(side[face % 2]);
    } else {
      d.emplace_back(side[0], side[1]);
    }
  }
  for (const Interval& r : DriveRanges<Interval>(in)) d.push_back(r);
  return d;
}

Predicate O8FacePredicate(const O8Inputs& in, const std::array<std::array<double, 2>, 4>& box, int face) {
  const int k = face / 2;
  const bool hi = face % 2 == 1;
  Predicate p;
  SetEvaluate(&p, [in, k, hi](auto tag) {
    using I = typename decltype(tag)::type;
    const AuvParams<I> params = ParamsOf<I>(in);
    const I L = Lift<I>(in.L);
    return [params, L, k, hi](const std::vector<I>& b) {
      const I f = FieldComponent(params, L, b, k);
      // Inward: f < 0 on the upper face, f > 0 on the lower one.
      return Positive(hi ? -f : f, hi ? "-(field component) on the face" : "field component on the face");
    };
  });
  p.point_slack = [in, face, hi](const Point& x) {
    const double f = FieldAt(in, x, face);
    return hi ? -f : f;
  };
  const std::vector<int> dims = SplitDims(k);
  const Box domain = O8FaceDomain(in, box, face);
  // The widest relative to the face's domain among the dimensions worth splitting.
  p.split_dimension = [dims, domain](const Box& b) {
    int best = -1;
    double widest = 0.0;
    for (int d : dims) {
      const auto du = static_cast<std::size_t>(d);
      const double ratio = b[du].width() / std::max(domain[du].width(), 1e-300);
      if (ratio > widest && CanSplit(b, d)) {
        widest = ratio;
        best = d;
      }
    }
    return best;
  };
  return p;
}

namespace {

using Box4 = std::array<std::array<double, 2>, 4>;

/// Whether |θ| ≤ θ_max on the box (θ_max enclosed: its lower end).
bool ThetaInside(const O8Inputs& in, const Box4& box) {
  const double t = Lift<Interval>(in.theta_max).lower();
  return -t <= box[0][0] && box[0][1] <= t;
}

/// Whether every initial state lies in the box with room 10⁻¹²(1 + |x|) on each side: β(0)
/// is ψ(0) − χ_r(0) rounded, so a state on a face would not certainly be inside.
bool InitialInside(const O8Inputs& in, const Box4& box) {
  for (const auto& x : in.initial) {
    for (std::size_t k = 0; k < 4; ++k) {
      const double room = 1e-12 * (1.0 + std::fabs(x[k]));
      if (!(box[k][0] <= x[k] - room && x[k] + room <= box[k][1])) return false;
    }
  }
  return true;
}

/// PROVED: a box was checked with O4's level box, it holds the initial set, lies in the
/// envelope and every face points inward, and every member is on the reference.
Verdict O8Verdict(const O8Inputs& in, const O8Claims& c) {
  bool faces = !c.faces.empty();
  for (const auto& f : c.faces) faces = faces && f.second;
  const bool level_box = in.e_bar && in.r_bar;
  const bool proved =
      c.not_checked.empty() && level_box && faces && c.initial_inside && c.theta_inside && in.followers == 0;
  return proved ? Verdict::kProved : Verdict::kInconclusive;
}

double FieldOfPoint(const O8Inputs& in, const std::vector<double>& point, const std::string& face_name) {
  for (int face = 0; face < 8; ++face) {
    if (FaceName(face) == face_name) return FieldAt(in, point, face);
  }
  throw std::invalid_argument("O8: no face '" + face_name + "'");
}

/// The blocking point of a face that is not proved: its confirmed outward point, else the
/// midpoint of its widest undecided box.
O8Blocking BlockingOf(const O8Inputs& in, int face, const BnbResult& r) {
  O8Blocking b;
  b.face = FaceName(face);
  if (r.witness) {
    b.point = r.witness->point;
    b.confirmed = true;
    b.reason = r.witness->reason;
  } else {
    const Box& box = r.blocking_box.empty() ? r.domain : r.blocking_box;
    for (const Interval& side : box) b.point.push_back(SplitPoint(side.lower(), side.upper()));
    b.reason = r.blocking;
  }
  b.field = FieldAt(in, b.point, face);
  return b;
}

/// The inward slack at the blocking point (negative when it points outward): the margin of
/// a box that is not invariant.
double BlockingSlack(const O8Blocking& b) {
  const bool hi = b.face.size() > 3 && b.face.compare(b.face.size() - 3, 3, "_hi") == 0;
  return hi ? -b.field : b.field;
}

/// A confirmed outward point among the face domain's grid points (3 levels on the states,
/// the corners of the drive ranges), before any search: most blocked faces end here.
std::optional<Witness> SampleOutward(const Box& domain, const Predicate& p) {
  std::vector<int> levels;
  long count = 1;
  for (std::size_t d = 0; d < domain.size(); ++d) {
    levels.push_back(domain[d].width() > 0.0 ? (d < 4 ? 3 : 2) : 1);
    count *= levels.back();
  }
  for (long n = 0; n < count; ++n) {
    Point x;
    long rest = n;
    for (std::size_t d = 0; d < domain.size(); ++d) {
      const int level = static_cast<int>(rest % levels[d]);
      rest /= levels[d];
      const double lo = domain[d].lower(), hi = domain[d].upper();
      x.push_back(levels[d] == 1 ? lo : level == 0 ? lo : level == levels[d] - 1 ? hi : SplitPoint(lo, hi));
    }
    if (p.point_slack(x) < 0.0) {
      if (auto w = ConfirmWitness(p, x)) return w;
    }
  }
  return std::nullopt;
}

/// A face left untried once an earlier one is blocked: one undecided leaf, not evaluated.
BnbResult NotTried(const Box& domain) {
  BnbResult r;
  r.domain = domain;
  r.tree = "U";
  r.leaves.push_back({domain, LeafKind::kUndecided, 0.0, 0});
  r.undecided = 1;
  r.undecided_volume = Volume(domain);
  r.blocking = kNotEvaluatedTerms[2];
  r.blocking_box = domain;
  r.margin = kInf;
  return r;
}

json DerivedDetails(const O8Inputs& in, const O8Claims& c, Verdict verdict);  // below

/// One face: a sampled outward point (its domain then one leaf), else branch and bound.
BnbResult CheckFace(const Box& domain, const Predicate& p, const BnbOptions& options) {
  if (auto w = SampleOutward(domain, p)) {
    BnbResult r = EvaluateSingleBox(domain, p);
    r.witness = std::move(w);
    r.verdict = Verdict::kInconclusive;  // an outward point rules out this box, not A0: the face stays undecided
    return r;
  }
  return RunBranchAndBound(domain, p, options);
}

}  // namespace

void CheckO8Box(const Box4& box, const BnbOptions& options, Obligation* o) {
  const O8Inputs in = O8Inputs::FromJson(o->inputs);
  O8Claims c;
  c.box = box;
  c.initial_inside = InitialInside(in, box);
  c.theta_inside = ThetaInside(in, box);
  o->parts.clear();
  o->margin = kInf;
  for (int face = 0; face < 8; ++face) {
    BnbOptions opt = options;
    opt.label = o->id + "/" + FaceName(face);
    const Box domain = O8FaceDomain(in, box, face);
    BnbResult r = c.blocking ? NotTried(domain) : CheckFace(domain, O8FacePredicate(in, box, face), opt);
    const bool proved = r.verdict == Verdict::kProved;
    c.faces.push_back({FaceName(face), proved});
    if (!proved && !c.blocking) c.blocking = BlockingOf(in, face, r);
    o->margin = std::min(o->margin, r.margin);
    o->parts.push_back({FaceName(face), std::move(r)});
  }
  o->claims = c.ToJson();
  o->verdict = O8Verdict(in, c);
  if (c.blocking) o->margin = BlockingSlack(*c.blocking);
  o->details = DerivedDetails(in, c, o->verdict);
}

namespace {

/// Field and its use in double: the equilibrium at the nominal drive and the linearization.
InternalState<double> Field(const O8Inputs& in, const InternalState<double>& x, const std::array<double, 6>& u) {
  return CalcInternalDerivative(ParamsOfDouble(in), in.L, x, {u[0], u[1], u[2], u[3], u[4], u[5]});
}

/// The equilibrium of the internal dynamics at the nominal drive (the drive ranges'
/// midpoints), by RK4 from rest; nullopt when the run does not settle in the envelope.
std::optional<InternalState<double>> Equilibrium(const O8Inputs& in, const std::array<double, 6>& u) {
  InternalState<double> x{0, 0, 0, 0};
  const double dt = 0.01;
  auto add = [](const InternalState<double>& a, const InternalState<double>& b, double h) {
    return InternalState<double>{a[0] + h * b[0], a[1] + h * b[1], a[2] + h * b[2], a[3] + h * b[3]};
  };
  for (int step = 0; step < 100000; ++step) {
    const auto k1 = Field(in, x, u);
    double size = 0.0;
    for (double f : k1) size = std::max(size, std::fabs(f));
    if (size < 1e-12) return x;
    const auto k2 = Field(in, add(x, k1, dt / 2), u);
    const auto k3 = Field(in, add(x, k2, dt / 2), u);
    const auto k4 = Field(in, add(x, k3, dt), u);
    for (std::size_t k = 0; k < 4; ++k) x[k] += dt / 6 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
    if (!(std::fabs(x[0]) < in.theta_max) || !std::isfinite(x[2]) || !std::isfinite(x[3])) return std::nullopt;
  }
  return std::nullopt;
}

/// First-order half-widths h of an invariant box around x*: with J = ∂f/∂x, B = ∂f/∂u at
/// (x*, u_nominal) and δ the drive's half-ranges, the box |x − x*| ≤ h is invariant for the
/// linearization when C h + |B| δ ≤ 0, C_kk = J_kk, C_kj = |J_kj| (possible only when −C is
/// an M-matrix). nullopt when the solution of C h = −|B| δ is not positive.
std::optional<std::array<double, 4>> LinearHalfWidths(const O8Inputs& in, const InternalState<double>& x,
                                                      const std::array<double, 6>& u,
                                                      const std::array<double, 6>& delta) {
  Eigen::Matrix4d C;
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  const double h = 1e-6;
  for (std::size_t j = 0; j < 4; ++j) {
    InternalState<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const auto fp = Field(in, xp, u), fm = Field(in, xm, u);
    for (std::size_t k = 0; k < 4; ++k) {
      const double d = (fp[k] - fm[k]) / (2 * h);
      C(static_cast<int>(k), static_cast<int>(j)) = k == j ? d : std::fabs(d);
    }
  }
  for (std::size_t j = 0; j < 6; ++j) {
    std::array<double, 6> up = u, um = u;
    up[j] += h;
    um[j] -= h;
    const auto fp = Field(in, x, up), fm = Field(in, x, um);
    for (std::size_t k = 0; k < 4; ++k) b[static_cast<int>(k)] += std::fabs((fp[k] - fm[k]) / (2 * h)) * delta[j];
  }
  const Eigen::Vector4d w = C.fullPivLu().solve(-(b.array() + 1e-3).matrix());
  std::array<double, 4> out{};
  for (int k = 0; k < 4; ++k) {
    if (!(w[k] > 0.0) || !std::isfinite(w[k])) return std::nullopt;
    out[static_cast<std::size_t>(k)] = w[k];
  }
  return out;
}

struct Linearization {
  InternalState<double> centre{0, 0, 0, 0};
  std::optional<std::array<double, 4>> half_widths;
  bool settled{false};
};

Linearization Linearize(const O8Inputs& in) {
  const std::array<Interval, 6> ranges = DriveRanges<Interval>(in);
  std::array<double, 6> u{}, delta{};
  for (std::size_t j = 0; j < 6; ++j) {
    u[j] = SplitPoint(ranges[j].lower(), ranges[j].upper());
    delta[j] = std::max(ranges[j].upper() - u[j], u[j] - ranges[j].lower());
  }
  Linearization lin;
  if (const auto x = Equilibrium(in, u)) {
    lin.centre = *x;
    lin.settled = true;
    lin.half_widths = LinearHalfWidths(in, *x, u, delta);
  }
  return lin;
}

/// The scalings of the first-order box tried, in order.
constexpr double kScales[] = {1.25, 1.6, 2.5, 4.0, 8.0};

}  // namespace

std::vector<Box4> O8Candidates(const O8Inputs& in) {
  const Linearization lin = Linearize(in);
  // Without a first-order box: widths 0.05 (rad, m/s) around the centre, scaled the same way.
  const std::array<double, 4> h = lin.half_widths.value_or(std::array<double, 4>{0.05, 0.05, 0.05, 0.05});
  const double t = Lift<Interval>(in.theta_max).lower();
  std::vector<Box4> out;
  for (double s : kScales) {
    Box4 box;
    for (std::size_t k = 0; k < 4; ++k) {
      box[k] = {lin.centre[k] - s * h[k], lin.centre[k] + s * h[k]};
      for (const auto& x : in.initial) {
        const double pad = 1e-9 * (1.0 + std::fabs(x[k]));
        box[k] = {std::min(box[k][0], x[k] - pad), std::max(box[k][1], x[k] + pad)};
      }
    }
    box[0] = {std::max(box[0][0], -t), std::min(box[0][1], t)};
    out.push_back(box);
  }
  return out;
}

Obligation DescribeO8(const VerificationInputs& vin, const VehicleGroup& group, const Obligation& o4) {
  Obligation o;
  o.id = std::string(recipe::kO8InvariantBox) + GroupSuffix(group);
  o.recipe = recipe::kO8InvariantBox;
  o.spec_section = "docs/theory.md §6.10 (O8)";
  o.statement = "the box B of the internal dynamics (theta, beta = psi - chi_d, v, w) is robustly forward "
                "invariant: on each face the field points strictly inward for every e_dot of O4's level box, "
                "the reference's speed, climb and heading rate, |tau_wv| <= d_v and |tau_ww| <= d_w; B holds "
                "the initial internal states and lies in |theta| <= theta_max (A0 of O4)";
  o.method = "interval branch and bound on each of the 8 faces (the face times the 6 drive inputs); "
             "candidate boxes around the equilibrium at the nominal drive, grown by fixed scalings";
  o.hypothesis = "O4's level box |e_k| <= e_bar, |r_k| <= r_bar; with it the pair is jointly invariant "
                 "(first exit time, docs/theory.md §6.10)";
  o.margin_unit = "rad/s or m/s^2 (min over the faces of the inward field component)";
  const auto& p = group.params;
  O8Inputs in;
  in.L = group.gains.L;
  in.m11 = p.m11;
  in.m22 = p.m22;
  in.m33 = p.m33;
  in.d22 = p.d22;
  in.d33 = p.d33;
  in.d22q = p.d22q;
  in.d33q = p.d33q;
  in.d_bar_v = group.disturbance_bound[1];
  in.d_bar_w = group.disturbance_bound[2];
  in.theta_max = vin.theta_max;
  const ReferenceConfig& ref = group.reference;
  using Kind = ReferenceConfig::Kind;
  in.reference = ref.kind == Kind::kHelix ? "helix" : ref.kind == Kind::kLine ? "line" : "waypoints";
  if (ref.kind == Kind::kHelix) in.reference_numbers = {ref.radius, ref.angular_rate, ref.climb_rate};
  if (ref.kind == Kind::kLine) in.reference_numbers = {ref.velocity[0], ref.velocity[1], ref.velocity[2]};
  for (int k = 0; k < 3; ++k) in.lambda[static_cast<std::size_t>(k)] = group.gains.lambda[k];
  if (o4.verdict == Verdict::kProved) {
    const O4Claims c = O4Claims::FromJson(o4.claims);
    if (c.e_bar && c.r_bar) {
      in.e_bar = c.e_bar->hi;
      in.r_bar = c.r_bar->hi;
    }
  }
  in.initial = group.internal.initial;
  in.followers = group.internal.followers;
  in.follower_depth = group.internal.follower_depth;
  in.damping_differs = group.internal.damping_differs;
  o.inputs = in.ToJson();
  return o;
}

namespace {

std::string PointText(const std::vector<double>& x) {
  static const char* const names[10] = {"theta", "beta", "v", "w", "along", "across", "down",
                                        "chi_dot", "tau_wv", "tau_ww"};
  std::string s;
  for (std::size_t k = 0; k < x.size() && k < 10; ++k) s += std::string(k ? ", " : "") + names[k] + " = " + Significant(x[k], 4);
  return s;
}

/// Why a checked box is not PROVED, in words.
std::string NotProvedText(const O8Inputs& in, const O8Claims& c) {
  const std::string ideal = in.e_bar && in.r_bar ? "" : "O4 certifies no level box, so e_dot is not bounded; "
                                                         "with e_dot = 0 (perfect tracking): ";
  if (c.blocking) {
    const O8Blocking& b = *c.blocking;
    return ideal + "blocking face " + b.face + ": field component " + Significant(b.field, 4) +
           (b.confirmed ? " points outward (certified)" : " (undecided there)") + " at " + PointText(b.point);
  }
  if (!ideal.empty()) return ideal + "the box is invariant, but that is not A0";
  if (!c.initial_inside) return "the box does not hold the initial internal states";
  if (!c.theta_inside) return "the box leaves |theta| <= theta_max";
  if (in.followers > 0) {
    return "the box is invariant for the members it covers; " + std::to_string(in.followers) +
           " follower(s) not covered: the target velocity is a leader's in another group, or with a "
           "rotating offset, not bounded here";
  }
  return "";
}

/// O8's details apart from the search's history ("candidates"): the equilibrium, whether the
/// linearization admits a box, and why the verdict is not PROVED — all re-derivable from the
/// inputs and claims, so verify and the checker build them here alike.
json DerivedDetails(const O8Inputs& in, const O8Claims& c, Verdict verdict) {
  json details = json::object();
  if (!c.not_checked.empty()) {
    details["reason"] = c.not_checked;
    return details;
  }
  const Linearization lin = Linearize(in);
  details["equilibrium"] = lin.settled ? Numbers({lin.centre.begin(), lin.centre.end()}) : json("not settled");
  details["first_order_box"] = lin.half_widths ? "found"
                                                : "none: no box around the equilibrium is invariant for the "
                                                  "linearization (its comparison matrix is not an M-matrix)";
  const std::string why = NotProvedText(in, c);
  if (verdict != Verdict::kProved && !why.empty()) details["reason"] = why;
  return details;
}

}  // namespace

std::string O8Reason(const json& inputs, const json& claims) {
  const O8Claims c = O8Claims::FromJson(claims);
  return c.not_checked.empty() ? NotProvedText(O8Inputs::FromJson(inputs), c) : c.not_checked;
}

namespace {

json BoxText(const Box4& box) {
  json b = json::array();
  for (const auto& side : box) b.push_back(Numbers({side[0], side[1]}));
  return b;
}

}  // namespace

Obligation RunO8(const VerificationInputs& vin, const VehicleGroup& group, const Obligation& o4,
                 const BnbOptions& options) {
  Obligation o = DescribeO8(vin, group, o4);
  SearchO8(options, &o);
  return o;
}

void SearchO8(const BnbOptions& options, Obligation* out) {
  const auto start = std::chrono::steady_clock::now();
  Obligation& o = *out;
  const O8Inputs in = O8Inputs::FromJson(o.inputs);
  const std::string reason = O8NotCheckedReason(in);
  if (!reason.empty()) {
    O8Claims c;
    c.not_checked = reason;
    o.claims = c.ToJson();
    o.parts.clear();
    o.verdict = Verdict::kInconclusive;
    o.margin = 0.0;
    o.details = DerivedDetails(in, c, o.verdict);
    return;
  }
  // The box cap, not the clock, ends a face normally, so the verdict does not depend on load.
  BnbOptions opt = options;
  opt.max_boxes = std::min(options.max_boxes, 20'000L);
  opt.stop_on_refutation = true;
  json tried = json::array();
  std::optional<Obligation> best;
  int best_faces = -1;
  for (const Box4& box : O8Candidates(in)) {
    Obligation trial = o;
    CheckO8Box(box, opt, &trial);
    const O8Claims c = O8Claims::FromJson(trial.claims);
    int proved = 0;  // faces proved before the first blocked one
    for (const auto& f : c.faces) {
      if (!f.second) break;
      ++proved;
    }
    tried.push_back({{"box", BoxText(box)}, {"faces_inward", proved},
                     {"blocking", c.blocking ? json(c.blocking->face) : json()}});
    if (proved > best_faces) {
      best_faces = proved;
      best = std::move(trial);
    }
    if (proved == 8) break;
  }
  o = std::move(*best);
  o.details["candidates"] = tried;  // the search's history: informational, not re-derivable
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

namespace {

std::vector<PartSpec> O8Parts(const json& inputs, const json& stored_claims) {
  const O8Inputs in = O8Inputs::FromJson(inputs);
  const O8Claims c = O8Claims::FromJson(stored_claims);
  if (!O8NotCheckedReason(in).empty()) return {};
  std::vector<PartSpec> parts;
  for (int face = 0; face < 8; ++face) {
    parts.push_back({FaceName(face), O8FaceDomain(in, c.box, face), O8FacePredicate(in, c.box, face)});
  }
  return parts;
}

/// Arb's enclosures of the drive ranges must lie in the domain Boost.Interval gave them.
void CheckDriveInArb(const O8Inputs& in, Expectation* e) {
  const std::array<Interval, 6> boost = DriveRanges<Interval>(in);
  const std::array<ArbInterval, 6> arb = DriveRanges<ArbInterval>(in);
  for (std::size_t j = 0; j < 6; ++j) {
    ++e->boost.derived;
    ++e->arb.derived;
    if (!(boost[j].lower() <= arb[j].lower() && arb[j].upper() <= boost[j].upper())) {
      e->problems.push_back("drive input " + std::to_string(j) + ": Arb's range is not inside Boost.Interval's");
    }
  }
}

/// The stored blocking point: the first face not proved, a point of its domain, its field
/// value, and when `confirmed` certainly outward in both arithmetics.
void CheckBlocking(const O8Inputs& in, const O8Claims& c, const std::vector<PartSpec>& specs,
                   const std::vector<ReplayedPart>& parts, Expectation* e) {
  std::size_t first = parts.size();
  for (std::size_t i = 0; i < parts.size() && first == parts.size(); ++i) {
    if (!parts[i].proved) first = i;
  }
  if (first == parts.size()) {
    if (c.blocking) e->problems.push_back("a blocking face is named but every face is proved");
    return;
  }
  if (!c.blocking || c.blocking->face != parts[first].name) {
    e->problems.push_back("the blocking face must be " + parts[first].name + ", the first face not proved");
    return;
  }
  const O8Blocking& b = *c.blocking;
  if (!InBox(specs[first].domain, b.point)) {
    e->problems.push_back("the blocking point lies outside face " + b.face + "'s domain");
    return;
  }
  if (b.field != FieldOfPoint(in, b.point, b.face)) e->problems.push_back("the blocking field value differs");
  if (!b.confirmed) return;
  const WitnessCheck w = CheckWitness(specs[first].predicate, b.point);
  ++e->boost.witnesses;
  ++e->arb.witnesses;
  if (!w.boost || !w.arb_false) {
    e->problems.push_back("the blocking point of face " + b.face + " is not certainly outward in both "
                          "arithmetics (" + (w.boost ? w.arb_reason : std::string("Boost.Interval")) + ")");
  }
}

Expectation ExpectO8(const json& ob, const std::vector<PartSpec>& specs, const std::vector<ReplayedPart>& parts) {
  Expectation e;
  const O8Inputs in = O8Inputs::FromJson(ob.at("inputs"));
  const O8Claims c = O8Claims::FromJson(ob.at("claims"));
  const std::string reason = O8NotCheckedReason(in);
  if (c.not_checked != reason) e.problems.push_back("not_checked differs from \"" + reason + "\"");
  if (!reason.empty()) {  // INCONCLUSIVE, margin 0
    e.claims = c.ToJson();
    e.details = DerivedDetails(in, c, e.verdict);
    return e;
  }
  O8Claims again = c;
  again.initial_inside = InitialInside(in, c.box);
  again.theta_inside = ThetaInside(in, c.box);
  if (again.initial_inside != c.initial_inside) e.problems.push_back("initial_inside differs from the box");
  if (again.theta_inside != c.theta_inside) e.problems.push_back("theta_inside differs from the box");
  again.faces.clear();
  e.margin = kInf;
  for (const auto& p : parts) {
    again.faces.push_back({p.name, p.proved});
    e.margin = std::min(e.margin, p.margin);
  }
  if (again.faces != c.faces) e.problems.push_back("the faces' results differ from the replayed trees");
  CheckBlocking(in, c, specs, parts, &e);
  if (c.blocking) e.margin = BlockingSlack(*c.blocking);
  CheckDriveInArb(in, &e);
  e.verdict = O8Verdict(in, again);
  // The box is the search's choice (checked as a proof, not as the one verify picks); the
  // rest of the claims and every detail but the search's history are re-derived.
  e.claims = again.ToJson();
  e.details = DerivedDetails(in, again, e.verdict);
  e.unvouched_details = {"candidates"};
  return e;
}

}  // namespace

void AddO8Recipes(std::vector<std::pair<std::string, Recipe>>* table) {
  table->push_back({recipe::kO8InvariantBox, {O8Parts, ExpectO8}});
}

}  // namespace verification
}  // namespace auvform
