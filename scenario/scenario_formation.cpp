// Formation sections of a scenario: the reference, per-vehicle control settings and the
// formation graph (theory §§3–4, §8).
#include <stdexcept>

#include "scenario/scenario_parts.hpp"
#include "controller/gains.hpp"
#include "controller/reference.hpp"

namespace auvform::scenario_detail {

ReferenceConfig ReadReference(const NodeReader& n) {
  ReferenceConfig r;
  const std::string type =
      n.Get("type", "one of: helix, line, waypoints").Choice({"helix", "line", "waypoints"});
  if (type == "helix") {
    n.CheckKeys({"type", "center", "radius", "angular_rate", "phase", "climb_rate"});
    r.kind = ReferenceConfig::Kind::kHelix;
    if (const auto c = n.Find("center")) r.center = c->Vector3(AnyNumber("m"), false);
    r.radius = NumberOr(n, "radius", NonNegative("m"), r.radius);
    r.angular_rate = NumberOr(n, "angular_rate", AnyNumber("rad/s"), r.angular_rate);
    r.phase = NumberOr(n, "phase", AnyNumber("rad"), r.phase);
    r.climb_rate = NumberOr(n, "climb_rate", AnyNumber("m/s"), r.climb_rate);
  } else if (type == "line") {
    n.CheckKeys({"type", "start", "velocity"});
    r.kind = ReferenceConfig::Kind::kLine;
    r.start = n.Get("start", "a list of 3 numbers (m)").Vector3(AnyNumber("m"), false);
    r.velocity = n.Get("velocity", "a list of 3 numbers (m/s)").Vector3(AnyNumber("m/s"), false);
  } else {
    n.CheckKeys({"type", "points", "speed", "blend_time"});
    r.kind = ReferenceConfig::Kind::kWaypoints;
    const auto points = n.Get("points", "a list of at least 2 points [x, y, z] (m)");
    const auto items = points.Items("a list of at least 2 points [x, y, z] (m)");
    if (items.size() < 2) points.Fail("a list of at least 2 points [x, y, z] (m)");
    for (const auto& p : items) r.waypoints.push_back(p.Vector3(AnyNumber("m"), false));
    r.speed = n.Get("speed", "a positive number (m/s)").Number(Positive("m/s"));
    r.blend_time = NumberOr(n, "blend_time", NonNegative("s"), r.blend_time);
  }
  try {
    ValidateReference(r);
  } catch (const std::invalid_argument& e) {
    n.FailKey(std::string("invalid reference — ") + e.what());
  }
  return r;
}

namespace {

int ReadLeader(const NodeReader& n, int index, int vehicle_count) {
  const std::string expected = "'reference' or the index of another vehicle (0.." +
                               std::to_string(vehicle_count - 1) + ")";
  if (n.IsWord("reference")) return -1;
  const auto leader = n.Integer(0, vehicle_count - 1, expected);
  if (leader == index) n.Fail(expected + "; vehicle " + std::to_string(index) +
                              " cannot follow itself");
  return static_cast<int>(leader);
}

/// The keys of a `control:` block, in the order its messages list them: the graph, the
/// gains of kGains with N_h after the last per-axis one, the seed and the switches.
std::vector<std::string> ControlKeys() {
  std::vector<std::string> keys = {"leader", "offset", "rotating_offset"};
  std::size_t hidden_at = keys.size();
  for (const GainSpec& g : kGains) {
    keys.push_back(g.key);
    if (g.PerAxis()) hidden_at = keys.size();
  }
  keys.insert(keys.begin() + static_cast<long>(hidden_at), "hidden");
  for (const char* k : {"seed", "nn", "robust", "compensation"}) keys.push_back(k);
  return keys;
}

}  // namespace

VehicleControlConfig ReadControl(const Layered& s, int index, int vehicle_count,
                                 std::uint64_t seed, std::optional<NodeReader>* leader_node) {
  VehicleControlConfig c;
  c.leader = index == 0 ? -1 : 0;
  c.seed = seed + static_cast<std::uint64_t>(index);
  if (s.Empty()) return c;
  s.CheckKeys(ControlKeys());
  *leader_node = s.Find("leader");
  if (*leader_node) c.leader = ReadLeader(**leader_node, index, vehicle_count);
  if (const auto n = s.Find("offset")) c.offset = n->Vector3(AnyNumber("m"), false);
  if (const auto n = s.Find("rotating_offset")) c.rotating_offset = n->Bool();
  for (const GainSpec& g : kGains) {
    const NumberRule rule = g.sign == GainSign::kPositive ? Positive(g.unit) : NonNegative(g.unit);
    if (!g.PerAxis()) {
      c.*g.scalar = NumberOr(s, g.key, rule, c.*g.scalar);
    } else if (const auto n = s.Find(g.key)) {
      c.*g.axes = n->Vector3(rule, true);
    }
  }
  if (const auto n = s.Find("seed")) c.seed = n->Unsigned();
  if (const auto n = s.Find("nn")) c.nn_enabled = n->Bool();
  if (const auto n = s.Find("robust")) c.robust_enabled = n->Bool();
  if (const auto n = s.Find("compensation")) c.compensation = n->Choice({"none", "nominal"}) == "nominal";
  if (const auto n = s.Find("hidden")) {
    c.hidden = static_cast<int>(n->Integer(c.nn_enabled ? 1 : 0, 64,
                                           c.nn_enabled ? "an integer in 1..64 (0 only with nn: false)"
                                                        : "an integer in 0..64"));
  }
  return c;
}

void CheckFormationGraph(const std::vector<VehicleControlConfig>& control,
                         const std::vector<NodeReader>& leader_nodes, const Fleet& fleet) {
  const int n = static_cast<int>(control.size());
  for (int start = 0; start < n; ++start) {
    std::vector<int> chain{start};
    int j = control[static_cast<std::size_t>(start)].leader;
    while (j >= 0 && static_cast<int>(chain.size()) <= n) {
      chain.push_back(j);
      if (j == start) break;
      j = control[static_cast<std::size_t>(j)].leader;
    }
    if (j != start) continue;
    std::string cycle;
    for (int v : chain) cycle += (cycle.empty() ? "" : " -> ") + fleet[static_cast<std::size_t>(v)].name;
    leader_nodes[static_cast<std::size_t>(start)].Fail(
        "a formation graph without cycles (every chain of leaders must end at 'reference'); "
        "found the cycle " + cycle);
  }
  for (int i = 0; i < n; ++i) {
    const auto& c = control[static_cast<std::size_t>(i)];
    if (c.rotating_offset && c.leader < 0) {
      leader_nodes[static_cast<std::size_t>(i)].Fail(
          "a vehicle leader: rotating_offset rotates the offset by the leader's heading, and "
          "the reference has none");
    }
  }
}

}  // namespace auvform::scenario_detail
