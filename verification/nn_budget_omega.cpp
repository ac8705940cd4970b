// Omega of O4.nn_budget in numbers and F_free on it (verification/nn_budget_omega.hpp).
#include "verification/nn_budget_omega.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/arb_interval.hpp"
#include "common/math.hpp"
#include "common/verdict.hpp"
#include "lyapunov/second_order.hpp"
#include "model/auv_dynamics.hpp"
#include "verification/inputs.hpp"
#include "verification/internal_dynamics.hpp"
#include "verification/obligation.hpp"
#include "verification/recipes.hpp"

namespace auvform {
namespace verification {

using nlohmann::json;

namespace {

/// The parameters F_free reads, in the order of the certificate.
struct ParamField {
  const char* name;
  double AuvParams<double>::*field;
};
constexpr ParamField kParamFields[] = {
    {"m11", &AuvParams<double>::m11},   {"m22", &AuvParams<double>::m22},   {"m33", &AuvParams<double>::m33},
    {"m55", &AuvParams<double>::m55},   {"m66", &AuvParams<double>::m66},   {"d11", &AuvParams<double>::d11},
    {"d22", &AuvParams<double>::d22},   {"d33", &AuvParams<double>::d33},   {"d55", &AuvParams<double>::d55},
    {"d66", &AuvParams<double>::d66},   {"d11q", &AuvParams<double>::d11q}, {"d22q", &AuvParams<double>::d22q},
    {"d33q", &AuvParams<double>::d33q}, {"d55q", &AuvParams<double>::d55q}, {"d66q", &AuvParams<double>::d66q},
    {"rho_g_nabla_gml", &AuvParams<double>::rho_g_nabla_gml}};

json NumberList(const std::vector<double>& xs) {
  json out = json::array();
  for (double x : xs) out.push_back(NumberJson(x));
  return out;
}

/// The reference's heading, speed, climb and heading rate as [lo, hi], outward (decimal and
/// binary enclosures of its parameters, as O8 lifts them).
std::array<std::array<double, 2>, 4> ReferenceRanges(const std::string& kind, const std::array<double, 3>& n) {
  const double pi_up = std::nextafter(3.141592653589793, 4.0);
  auto lift = [](double x) { return Interval::DecimalAndBinary(x); };
  auto pair = [](const Interval& x) { return std::array<double, 2>{x.lower(), x.upper()}; };
  if (kind == "helix") {
    return {{{-pi_up, pi_up}, pair(abs(lift(n[0]) * lift(n[1]))), pair(lift(n[2])), pair(lift(n[1]))}};
  }
  // A line: one heading, atan2 in double (correct to an ulp) widened by 1e-9 rad; none when
  // it has no horizontal speed (then zeta_dot_d's horizontal part is 0 whatever chi_d).
  const Interval speed = sqrt(square(lift(n[0])) + square(lift(n[1])));
  const double chi = speed.upper() > 0.0 ? std::atan2(n[1], n[0]) : 0.0;
  const std::array<double, 2> heading = speed.upper() > 0.0 ? std::array<double, 2>{chi - 1e-9, chi + 1e-9}
                                                             : std::array<double, 2>{0.0, 0.0};
  return {{heading, pair(speed), pair(lift(n[2])), {0.0, 0.0}}};
}

}  // namespace

Box OmegaBox::AsBox() const {
  Box b;
  for (const OmegaCoordinate& c : coordinates) b.emplace_back(c.lo, c.hi);
  return b;
}

json OmegaBox::ToJson() const {
  if (!unavailable.empty()) return {{"available", false}, {"reason", unavailable}};
  json list = json::array();
  for (const OmegaCoordinate& c : coordinates) {
    list.push_back({{"name", c.name}, {"unit", c.unit}, {"lo", NumberJson(c.lo)}, {"hi", NumberJson(c.hi)},
                    {"source", c.source}});
  }
  return {{"available", true}, {"coordinates", list}};
}

json OmegaInputsJson(const VehicleGroup& group, const Obligation& o8) {
  json params = json::object();
  for (const ParamField& f : kParamFields) params[f.name] = group.params.*(f.field);
  const json& in8 = o8.inputs;
  json box = nullptr;
  if (o8.claims.is_object() && o8.claims.value("not_checked", std::string("?")).empty()) {
    box = o8.claims.at("box");
  }
  return {{"params", params},
          {"L", group.gains.L},
          {"lambda", NumberList({group.gains.lambda[0], group.gains.lambda[1], group.gains.lambda[2]})},
          {"followers", group.followers},
          {"e_bar", in8.value("e_bar", json())},
          {"r_bar", in8.value("r_bar", json())},
          {"o8_id", o8.id},
          {"o8_verdict", VerdictName(o8.verdict)},
          {"o8_box", box},
          {"reference", in8.value("reference", std::string("waypoints"))},
          {"reference_numbers", in8.value("reference_numbers", json::array({0.0, 0.0, 0.0}))}};
}

namespace {

/// The splittable dimension of b with the largest positive, finite `change(d)`; where none
/// has one, the widest relative to `domain`; -1 when none can be split.
int ArgmaxSplit(const Box& b, const Box& domain, const std::function<double(std::size_t)>& change) {
  int best = -1;
  double most = -1.0;
  for (int d = 0; d < static_cast<int>(b.size()); ++d) {
    if (!CanSplit(b, d)) continue;
    const auto du = static_cast<std::size_t>(d);
    const double c = change(du);
    const double relative = b[du].width() / std::max(domain[du].width(), 1e-300);
    const double score = std::isfinite(c) && c > 0.0 ? c : 1e-300 * relative;
    if (score > most) {
      most = score;
      best = d;
    }
  }
  return best;
}

}  // namespace

int SplitWhereChangesMost(const Box& b, const Box& domain, const std::function<double(const Point&)>& f) {
  const Point mid = Midpoint(b);
  return ArgmaxSplit(b, domain, [&](std::size_t d) {
    Point lo = mid, hi = mid;
    lo[d] = b[d].lower();
    hi[d] = b[d].upper();
    return std::fabs(f(hi) - f(lo));
  });
}

int SplitBySmear(const Box& b, const Box& domain,
                 const std::function<std::vector<OmegaJet<Interval>>(const std::vector<OmegaJet<Interval>>&)>& f,
                 const std::function<double(const Point&)>& fallback) {
  if (b.size() != static_cast<std::size_t>(kOmegaDims)) throw std::invalid_argument("Omega: expected 14 coordinates");
  std::vector<OmegaJet<Interval>> jets;
  for (int k = 0; k < kOmegaDims; ++k) jets.push_back(OmegaJet<Interval>::Variable(b[static_cast<std::size_t>(k)], k));
  std::vector<OmegaJet<Interval>> out;
  try {
    out = f(jets);
  } catch (const UndecidedJet&) {
    return SplitWhereChangesMost(b, domain, fallback);
  }
  return ArgmaxSplit(b, domain, [&](std::size_t d) {
    double smear = 0.0;
    for (const OmegaJet<Interval>& y : out) {
      const Interval& g = y.gradient()[d];
      smear += std::max(std::fabs(g.lower()), std::fabs(g.upper())) * b[d].width();
    }
    return smear;
  });
}

const std::vector<Leaf>* RunOmegaSearch(const std::vector<PartSpec>& specs, const BnbOptions& options,
                                        long max_boxes, Obligation* o, bool* proved) {
  o->parts.clear();
  *proved = false;
  if (specs.empty()) return nullptr;
  BnbOptions opt = options;
  opt.max_boxes = std::min(options.max_boxes, max_boxes);
  opt.stop_on_refutation = false;  // the bound covers the whole of Omega
  opt.label = o->id + "/omega";
  o->parts.push_back({specs[0].name, RunBranchAndBound(specs[0].domain, specs[0].predicate, opt)});
  *proved = o->parts[0].result.verdict == Verdict::kProved;
  return &o->parts[0].result.leaves;
}

void SearchAndDecideOnOmega(
    const BnbOptions& options, long max_boxes, const std::function<std::vector<PartSpec>(const json&)>& parts,
    const std::function<OmegaDecision(const json&, const std::vector<Leaf>*, bool)>& decide, Obligation* o) {
  const auto start = std::chrono::steady_clock::now();
  o->witness = nullptr;
  bool proved = false;
  const std::vector<Leaf>* leaves = RunOmegaSearch(parts(o->inputs), options, max_boxes, o, &proved);
  const OmegaDecision r = decide(o->inputs, leaves, proved);
  o->claims = r.claims;
  o->verdict = r.verdict;
  o->margin = r.margin;
  o->details = {{"reason", r.reason}};
  o->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void ExpectDecision(const json& ob, const OmegaDecision& r, Expectation* e) {
  e->verdict = r.verdict;
  e->margin = r.margin;
  if (ob.at("claims") != r.claims) {
    e->problems.push_back("claims " + ob.at("claims").dump() + " do not match their recomputation " + r.claims.dump());
  }
  e->claims = r.claims;
  e->details = {{"reason", r.reason}};
}

json WithParams(json omega_inputs, const AuvParams<double>& params) {
  json p = json::object();
  for (const ParamField& f : kParamFields) p[f.name] = params.*(f.field);
  omega_inputs["params"] = p;
  return omega_inputs;
}

namespace {

/// Every reason that applies, joined by "; " ("" when Omega is stated).
std::string OmegaUnavailable(const json& in) {
  std::vector<std::string> why;
  if (in.at("followers").get<int>() > 0) {
    why.push_back("the group has followers: their F carries their leader's applied force, not a function of "
                  "their own state");
  }
  if (in.at("reference").get<std::string>() == "waypoints") {
    why.push_back("waypoint reference: its speed changes at the corners, so its acceleration is not bounded here");
  }
  if (in.at("e_bar").is_null() || in.at("r_bar").is_null()) {
    why.push_back("O4 certifies no level box {V <= V_bar}, so e and r are not bounded");
  }
  const std::string v8 = in.at("o8_verdict").get<std::string>();
  if (v8 != "PROVED" || in.at("o8_box").is_null()) {
    why.push_back(in.at("o8_id").get<std::string>() + " is " + v8 +
                  ": no certified box of the internal states (theta, beta, v, w) holds the trajectory");
  }
  std::string out;
  for (const std::string& w : why) out += (out.empty() ? "" : "; ") + w;
  return out;
}

}  // namespace

OmegaBox MakeOmega(const json& in) {
  OmegaBox omega;
  omega.unavailable = OmegaUnavailable(in);
  if (!omega.unavailable.empty()) return omega;
  const double e_bar = NumberFrom(in.at("e_bar")), r_bar = NumberFrom(in.at("r_bar"));
  for (const char* axis : {"x", "y", "z"}) {
    omega.coordinates.push_back({std::string("e_") + axis, "m", -e_bar, e_bar, "O4 level box (e_bar)"});
  }
  for (const char* axis : {"x", "y", "z"}) {
    omega.coordinates.push_back({std::string("r_") + axis, "m/s", -r_bar, r_bar, "O4 level box (r_bar)"});
  }
  const json& box = in.at("o8_box");
  const char* const units[4] = {"rad", "rad", "m/s", "m/s"};
  for (std::size_t k = 0; k < 4; ++k) {
    omega.coordinates.push_back({internal::kNames[k], units[k], NumberFrom(box.at(k).at(0)),
                                 NumberFrom(box.at(k).at(1)), in.at("o8_id").get<std::string>() + " box"});
  }
  std::array<double, 3> n{};
  for (std::size_t k = 0; k < 3; ++k) n[k] = in.at("reference_numbers").at(k).get<double>();
  const auto ranges = ReferenceRanges(in.at("reference").get<std::string>(), n);
  const char* const names[4] = {"chi_d", "V_h", "v_z", "chi_dot"};
  const char* const ref_units[4] = {"rad", "m/s", "m/s", "rad/s"};
  const char* const sources[4] = {"reference heading", "reference speed", "reference climb",
                                  "reference heading rate"};
  for (std::size_t k = 0; k < 4; ++k) {
    omega.coordinates.push_back({names[k], ref_units[k], ranges[k][0], ranges[k][1], sources[k]});
  }
  return omega;
}

OmegaModel OmegaModel::FromJson(const json& in) {
  OmegaModel m;
  const json& p = in.at("params");
  for (const ParamField& f : kParamFields) m.params.*(f.field) = p.at(f.name).get<double>();
  m.gains.L = in.at("L").get<double>();
  for (int k = 0; k < 3; ++k) m.gains.lambda[k] = NumberFrom(in.at("lambda").at(static_cast<std::size_t>(k)));
  if (!(m.gains.L > 0.0)) throw std::invalid_argument("Omega: L must be > 0, got " + in.at("L").dump());
  return m;
}

template <class T>
std::array<T, 3> FreeForceOnOmega(const OmegaModel& model, const std::vector<T>& x) {
  if (x.size() != static_cast<std::size_t>(kOmegaDims)) throw std::invalid_argument("Omega: expected 14 coordinates");
  const T &theta = x[6], &beta = x[7], &chi = x[10], &speed = x[11], &climb = x[12], &rate = x[13];
  VehicleSignals<T> s;
  const T c_chi = math::cos(chi), s_chi = math::sin(chi);
  s.target.velocity = Vec3<T>(speed * c_chi, speed * s_chi, climb);
  for (int k = 0; k < 3; ++k) {
    s.tanh_e[k] = math::tanh(x[static_cast<std::size_t>(k)]);
    s.e_dot[k] = x[static_cast<std::size_t>(3 + k)] - T(model.gains.lambda[k]) * s.tanh_e[k];
  }
  s.zeta_dot = s.target.velocity + s.e_dot;
  const T psi = beta + chi;
  s.T1 = CalcRotationT1(theta, psi);
  // The plant state whose output point moves with zeta_dot (psi in the heading slot).
  const InternalState<T> internal_state{theta, psi, x[8], x[9]};
  const T zero(0.0);
  const InternalDrive<T> drive{s.zeta_dot[0], s.zeta_dot[1], s.zeta_dot[2], zero, zero, zero};
  const PlantState<T> state = PlantStateOfInternal(internal_state, drive, T(model.gains.L));
  const T centripetal = speed * rate;
  const Vec3<T> acc(-centripetal * s_chi, centripetal * c_chi, zero);
  // F with tau_w = 0 and v_dot, w_dot at no torque (they do not depend on it): the one formula.
  const Vec3<T> F = CalcNominalForce(model.params, model.gains, s, state, acc);
  return {F[0], F[1], F[2]};
}

template <class T>
T FreeForceNormOnOmega(const OmegaModel& model, const std::vector<T>& x) {
  std::array<T, 3> F;
  if constexpr (math::IsInterval<T>::value) {
    F = MeanValue<kOmegaDims>(x, [&model](const auto& y) { return FreeForceOnOmega(model, y); });
  } else {
    F = FreeForceOnOmega(model, x);
  }
  return math::sqrt(math::Square(F[0]) + math::Square(F[1]) + math::Square(F[2]));
}

template std::array<double, 3> FreeForceOnOmega<double>(const OmegaModel&, const std::vector<double>&);
template std::array<Interval, 3> FreeForceOnOmega<Interval>(const OmegaModel&, const std::vector<Interval>&);
template std::array<ArbInterval, 3> FreeForceOnOmega<ArbInterval>(const OmegaModel&, const std::vector<ArbInterval>&);
template std::array<OmegaJet<Interval>, 3> FreeForceOnOmega<OmegaJet<Interval>>(
    const OmegaModel&, const std::vector<OmegaJet<Interval>>&);
template std::array<OmegaJet<ArbInterval>, 3> FreeForceOnOmega<OmegaJet<ArbInterval>>(
    const OmegaModel&, const std::vector<OmegaJet<ArbInterval>>&);
template double FreeForceNormOnOmega<double>(const OmegaModel&, const std::vector<double>&);
template Interval FreeForceNormOnOmega<Interval>(const OmegaModel&, const std::vector<Interval>&);
template ArbInterval FreeForceNormOnOmega<ArbInterval>(const OmegaModel&, const std::vector<ArbInterval>&);

}  // namespace verification
}  // namespace auvform
