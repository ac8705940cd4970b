// Scenario loader: top-level keys, integrator, vehicles and their initial states.
#include "scenario/scenario.hpp"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "scenario/scenario_adversary.hpp"
#include "scenario/scenario_parts.hpp"
#include "common/sha256.hpp"
#include "controller/reference.hpp"

namespace auvform {

using scenario_detail::Layered;
using scenario_detail::NumberOr;

const char* ControllerKindName(ControllerKind kind) {
  return kind == ControllerKind::kFormation ? "formation" : "open_loop";
}

std::uint64_t DeriveSeed(std::uint64_t base, std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = base + 0x9E3779B97F4A7C15ull * (1 + a * 0x10001ull + b);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

namespace {

bool IsMultiple(double value, double step) {
  const double ratio = value / step;
  return std::fabs(ratio - std::round(ratio)) <= 1e-9 * std::max(1.0, ratio);
}

IntegratorSettings ReadIntegrator(const NodeReader& n, double theta_max) {
  n.CheckKeys({"method", "dt", "t_final", "output_dt", "rtol", "atol"});
  IntegratorSettings s;
  s.theta_max = theta_max;
  if (const auto m = n.Find("method")) {
    s.method = m->Choice({"rk4", "adaptive"}) == "rk4" ? IntegratorSettings::Method::kRk4
                                                      : IntegratorSettings::Method::kAdaptive;
  }
  const bool rk4 = s.method == IntegratorSettings::Method::kRk4;
  const auto dt = n.Get("dt", "a positive number (s)");
  s.dt = dt.Number(Positive("s"));
  const auto t_final = n.Get("t_final", "a positive number (s)");
  s.t_final = t_final.Number(Positive("s"));
  if (rk4 && !IsMultiple(s.t_final, s.dt)) {
    t_final.Fail("a multiple of dt = " + FormatNumber(s.dt) + " s");
  }
  if (s.t_final / s.dt > 1e9) dt.Fail("at most 1e9 steps over t_final (a larger dt)");
  s.output_dt = s.dt * std::max(1.0, std::round(0.1 / s.dt));
  const auto out = n.Find("output_dt");
  if (out) {
    s.output_dt = out->Number(Positive("s"));
    if (rk4 && !IsMultiple(s.output_dt, s.dt)) {
      out->Fail("a positive multiple of dt = " + FormatNumber(s.dt) + " s (rk4 samples on steps)");
    }
    if (rk4 && s.output_dt < s.dt * (1 - 1e-9)) out->Fail("a multiple of dt >= dt (s)");
  }
  if (s.t_final / s.output_dt > 1e7) {
    (out ? *out : n).Fail("an output_dt giving at most 1e7 trajectory rows over t_final (s)");
  }
  s.rtol = NumberOr(n, "rtol", Positive("-"), s.rtol);
  s.atol = NumberOr(n, "atol", Positive("-"), s.atol);
  return s;
}

/// The initial state without the formation slot (resolved later); returns the slot offset.
std::optional<Eigen::Vector3d> ReadInitial(const NodeReader& v, bool formation, double theta_max,
                                           PlantState<double>* x) {
  const auto n = v.Get("initial", "a mapping with position or slot_offset, theta, psi, velocity");
  n.CheckKeys({"position", "slot_offset", "theta", "psi", "velocity"});
  x->setZero();
  const auto position = n.Find("position");
  const auto slot = n.Find("slot_offset");
  if (slot && !formation) slot->FailKey("slot_offset needs controller: formation — use position");
  if (position && slot) slot->FailKey("give exactly one of position and slot_offset");
  if (!position && !slot) n.Get("position", "a list of 3 numbers (m), or slot_offset");
  if (position) x->head<3>() = position->Vector3(AnyNumber("m"), false);
  NumberRule pitch = AnyNumber("rad");
  pitch.lo = -theta_max;
  pitch.hi = theta_max;
  pitch.lo_open = pitch.hi_open = true;
  (*x)[plant::kTheta] = NumberOr(n, "theta", pitch, 0.0);
  (*x)[plant::kPsi] = NumberOr(n, "psi", AnyNumber("rad"), 0.0);
  if (const auto vel = n.Find("velocity")) {
    const auto v5 = vel->Numbers(AnyNumber("m/s, m/s, m/s, rad/s, rad/s"), 5);
    for (int k = 0; k < 5; ++k) (*x)[plant::kU + k] = v5[static_cast<std::size_t>(k)];
  }
  if (slot) return slot->Vector3(AnyNumber("m"), false);
  return std::nullopt;
}

std::string ReadVehicleName(const NodeReader& v, int index, const Fleet& fleet) {
  const auto n = v.Find("name");
  if (!n) return "auv" + std::to_string(index);
  const std::string name = n->String("a name of letters, digits, '_' or '-'");
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') {
      n->Fail("a name of letters, digits, '_' or '-' (it names CSV columns)");
    }
  }
  for (const auto& other : fleet) {
    if (other.name == name) n->Fail("a name not used by another vehicle");
  }
  return name;
}

/// Places each vehicle's centre at slot_i + slot_offset (theory §8), slots chained along
/// the formation graph from ζ_r(0).
void ResolveSlots(const std::vector<std::optional<Eigen::Vector3d>>& slot_offsets,
                  const FormationConfig& formation, Fleet* fleet) {
  const Eigen::Vector3d zeta_r0 = EvalReference(formation.reference, 0.0).position;
  const std::size_t n = fleet->size();
  std::vector<std::optional<Eigen::Vector3d>> slot(n);
  std::function<Eigen::Vector3d(std::size_t)> slot_of = [&](std::size_t i) -> Eigen::Vector3d {
    if (slot[i]) return *slot[i];
    const auto& c = formation.vehicles[i];
    Eigen::Vector3d offset = c.offset;
    Eigen::Vector3d base = zeta_r0;
    if (c.leader >= 0) {
      const auto j = static_cast<std::size_t>(c.leader);
      base = slot_of(j);
      if (c.rotating_offset) {
        const double psi = (*fleet)[j].initial[plant::kPsi];
        offset = Eigen::Vector3d(std::cos(psi) * c.offset.x() - std::sin(psi) * c.offset.y(),
                                 std::sin(psi) * c.offset.x() + std::cos(psi) * c.offset.y(),
                                 c.offset.z());
      }
    }
    slot[i] = base + offset;
    return *slot[i];
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (slot_offsets[i]) (*fleet)[i].initial.head<3>() = slot_of(i) + *slot_offsets[i];
  }
}

struct VehicleParse {
  std::vector<std::optional<Eigen::Vector3d>> slot_offsets;
  std::vector<NodeReader> leader_nodes;
};

void ReadVehicle(const NodeReader& v, int index, int count,
                 const std::optional<NodeReader>& defaults, Scenario* sc, VehicleParse* parse) {
  const bool formation = sc->controller == ControllerKind::kFormation;
  if (!v.IsMap()) v.Fail("a mapping with the vehicle's name, params, limits, initial, ...");
  if (const auto c = v.Find("control"); c && !formation) {
    c->FailKey("control needs controller: formation (this scenario is open_loop)");
  }
  if (const auto o = v.Find("open_loop"); o && formation) {
    o->FailKey("open_loop needs controller: open_loop (this scenario is formation)");
  }
  v.CheckKeys({"name", "params", "uncertainty", "plant", "limits", "initial", "disturbance",
               formation ? "control" : "open_loop"});
  VehicleConfig veh;
  veh.name = ReadVehicleName(v, index, sc->fleet);
  // params: the controller's nominal model; plant: the simulated one, inside the class.
  const AuvParams<double> nominal = scenario_detail::ReadParams(Layered::Of(v, defaults, "params"));
  veh.uncertainty = scenario_detail::ReadUncertainty(Layered::Of(v, defaults, "uncertainty"));
  const Layered plant = Layered::Of(v, defaults, "plant");
  veh.params = scenario_detail::ReadPlant(plant, nominal, veh.uncertainty);
  if (veh.uncertainty.Declared() || !plant.Empty()) veh.nominal = nominal;
  veh.limits = scenario_detail::ReadLimits(Layered::Of(v, defaults, "limits"));
  parse->slot_offsets.push_back(
      ReadInitial(v, formation, sc->integrator.theta_max, &veh.initial));
  veh.disturbance = scenario_detail::ReadDisturbance(Layered::Of(v, defaults, "disturbance"),
                                                     sc->integrator.t_final, sc->seed, index);
  if (formation) {
    std::optional<NodeReader> leader_node;
    sc->formation.vehicles.push_back(scenario_detail::ReadControl(
        Layered::Of(v, defaults, "control"), index, count, sc->seed, &leader_node));
    parse->leader_nodes.push_back(leader_node ? *leader_node : v);
  } else {
    sc->open_loop.vehicles.push_back(
        scenario_detail::ReadOpenLoop(Layered::Of(v, defaults, "open_loop")));
  }
  sc->fleet.push_back(std::move(veh));
}

std::optional<NodeReader> ReadDefaults(const NodeReader& root, bool formation) {
  const auto defaults = root.Find("defaults");
  if (!defaults) return defaults;
  if (const auto c = defaults->Find("control"); c && !formation) {
    c->FailKey("control needs controller: formation (this scenario is open_loop)");
  }
  if (const auto o = defaults->Find("open_loop"); o && formation) {
    o->FailKey("open_loop needs controller: open_loop (this scenario is formation)");
  }
  defaults->CheckKeys({"params", "uncertainty", "plant", "limits", "disturbance",
                       formation ? "control" : "open_loop"});
  return defaults;
}

void Parse(const NodeReader& root, std::optional<std::uint64_t> seed_override, Scenario* sc) {
  root.CheckKeys({"name", "description", "seed", "controller", "theta_max", "integrator",
                  "reference", "defaults", "vehicles", "adversary", "tune"});
  sc->name = root.Get("name", "a string").String();
  if (const auto d = root.Find("description")) d->String();
  const auto seed = root.Find("seed");
  sc->seed = seed ? seed->Unsigned() : 1;
  if (seed_override) sc->seed = *seed_override;
  sc->controller = root.Get("controller", "one of: open_loop, formation")
                               .Choice({"open_loop", "formation"}) == "formation"
                       ? ControllerKind::kFormation
                       : ControllerKind::kOpenLoop;
  const bool formation = sc->controller == ControllerKind::kFormation;
  NumberRule theta_rule = Positive("rad");
  theta_rule.hi = M_PI / 2;
  theta_rule.hi_open = true;
  const double theta_max = NumberOr(root, "theta_max", theta_rule, 1.4);
  sc->integrator = ReadIntegrator(
      root.Get("integrator", "a mapping with method, dt, t_final, output_dt"), theta_max);
  const auto reference = root.Find("reference");
  if (formation) {
    sc->formation.reference = scenario_detail::ReadReference(
        root.Get("reference", "a mapping with type helix, line or waypoints"));
  } else if (reference) {
    reference->FailKey("reference needs controller: formation (this scenario is open_loop)");
  }
  const auto defaults = ReadDefaults(root, formation);
  const auto list = root.Get("vehicles", "a list of at least one vehicle");
  const auto items = list.Items("a list of at least one vehicle");
  if (items.empty()) list.Fail("a list of at least one vehicle");
  VehicleParse parse;
  const int count = static_cast<int>(items.size());
  for (int i = 0; i < count; ++i) {
    ReadVehicle(items[static_cast<std::size_t>(i)], i, count, defaults, sc, &parse);
  }
  if (formation) {
    scenario_detail::CheckFormationGraph(sc->formation.vehicles, parse.leader_nodes, sc->fleet);
    ResolveSlots(parse.slot_offsets, sc->formation, &sc->fleet);
  }
  if (const auto adversary = root.Find("adversary")) {  // theory §7, after the fleet
    sc->adversary = scenario_detail::ReadAdversary(*adversary, *sc);
    sc->has_adversary_section = true;
  }
  if (const auto tune = root.Find("tune")) {
    if (!formation) tune->FailKey("tune needs controller: formation");
    sc->tune = scenario_detail::ReadTune(*tune);
  }
}

}  // namespace

Scenario LoadScenarioText(const std::string& text, const std::string& display_name,
                          std::optional<std::uint64_t> seed_override) {
  Scenario sc;
  sc.display_path = display_name;
  sc.text = text;
  sc.hash = Sha256Hex(text);
  const YAML::Node root = LoadYamlText(text, display_name);
  if (!root.IsMap()) {
    throw ScenarioError(display_name +
                        ":1:1: a scenario is a YAML mapping with at least the keys name, "
                        "controller, integrator and vehicles");
  }
  try {
    Parse(NodeReader::Root(root, display_name), seed_override, &sc);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(display_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  return sc;
}

Scenario LoadScenarioFile(const std::string& path, std::optional<std::uint64_t> seed_override) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path + ":1:1: cannot read the scenario file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ":1:1: cannot open the scenario file: " + std::strerror(errno));
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw ScenarioError(path + ":1:1: cannot read the scenario file");
  return LoadScenarioText(bytes.str(), path, seed_override);
}

}  // namespace auvform
