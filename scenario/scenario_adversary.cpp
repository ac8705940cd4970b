// The `adversary:` section of a scenario (theory §7).
#include "scenario/scenario_adversary.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "scenario/scenario.hpp"
#include "scenario/scenario_parts.hpp"

namespace auvform {
namespace scenario_detail {
namespace {

std::vector<int> ReadVehicles(const NodeReader& n, const Fleet& fleet) {
  if (n.IsWord("all")) return {};
  const std::string expected = "'all' or a list of vehicle names or indices (0.." +
                               std::to_string(fleet.size() - 1) + ")";
  std::vector<int> out;
  for (const NodeReader& item : n.Items(expected)) {
    int index = -1;
    for (std::size_t i = 0; i < fleet.size(); ++i) {
      if (item.node().IsScalar() && item.node().Scalar() == fleet[i].name) index = static_cast<int>(i);
    }
    if (index < 0) index = static_cast<int>(item.Integer(0, static_cast<std::int64_t>(fleet.size()) - 1, expected));
    for (int v : out) {
      if (v == index) item.Fail("a vehicle not listed before");
    }
    out.push_back(index);
  }
  if (out.empty()) n.Fail(expected);
  return out;
}

std::vector<int> ReadChannels(const NodeReader& n) {
  if (n.IsWord("all")) return {0, 1, 2, 3, 4};
  const std::string expected = "'all' or a list of channels among u, v, w, q, r";
  std::vector<int> out;
  for (const NodeReader& item : n.Items(expected)) {
    const int k = adversary::ChannelIndex(item.Choice({"u", "v", "w", "q", "r"}));
    for (int c : out) {
      if (c == k) item.Fail("a channel not listed before");
    }
    out.push_back(k);
  }
  if (out.empty()) n.Fail(expected);
  return out;
}

int IntegerOr(const NodeReader& n, const std::string& key, int lo, int hi, int fallback) {
  const auto v = n.Find(key);
  if (!v) return fallback;
  return static_cast<int>(v->Integer(lo, hi, "an integer in " + std::to_string(lo) + ".." +
                                                 std::to_string(hi)));
}

}  // namespace

adversary::AdversaryConfig ReadAdversary(const NodeReader& n, const Scenario& sc) {
  if (sc.controller != ControllerKind::kFormation) {
    n.FailKey("adversary needs controller: formation (the search perturbs formation errors)");
  }
  if (!n.IsMap()) n.Fail("a mapping with start, horizon, knot_dt, window, vehicles, ...");
  n.CheckKeys({"start", "horizon", "knot_dt", "window", "vehicles", "channels", "objective",
               "peak_exponent", "starts", "budget", "max_iter", "seed", "initial_offset",
               "parameter_perturbation", "gradient_check", "rate_limit", "gradient_method",
               "checkpoint_steps"});
  adversary::AdversaryConfig c;
  c.seed = sc.seed;
  c.start = NumberOr(n, "start", NonNegative("s"), c.start);
  c.horizon = NumberOr(n, "horizon", Positive("s"), c.horizon);
  c.knot_dt = NumberOr(n, "knot_dt", Positive("s"), c.knot_dt);
  c.window = NumberOr(n, "window", Positive("s"), c.window);
  if (const auto v = n.Find("vehicles")) c.vehicles = ReadVehicles(*v, sc.fleet);
  if (const auto v = n.Find("channels")) c.channels = ReadChannels(*v);
  if (const auto v = n.Find("objective")) {
    c.objective = *adversary::ParseObjective(v->Choice({"mean", "terminal", "peak", "late"}));
  }
  c.peak_exponent = IntegerOr(n, "peak_exponent", 1, 64, c.peak_exponent);
  c.starts = IntegerOr(n, "starts", 1, 1000, c.starts);
  c.budget = NumberOr(n, "budget", Positive("s"), c.budget);
  c.max_iter = IntegerOr(n, "max_iter", 1, 100000, c.max_iter);
  if (const auto v = n.Find("seed")) c.seed = v->Unsigned();
  c.initial_offset = NumberOr(n, "initial_offset", NonNegative("m"), c.initial_offset);
  NumberRule fraction = NonNegative("-");
  fraction.hi = 1.0;
  fraction.hi_open = true;
  c.parameter_perturbation =
      NumberOr(n, "parameter_perturbation", fraction, c.parameter_perturbation);
  if (const auto v = n.Find("gradient_check")) c.gradient_check = v->Bool();
  if (const auto v = n.Find("gradient_method")) {
    const std::string m = v->Choice({"auto", "adjoint", "reverse", "forward"});
    c.gradient_method = m == "auto"      ? adversary::GradientMethod::kAuto
                        : m == "adjoint" ? adversary::GradientMethod::kAdjoint
                        : m == "reverse" ? adversary::GradientMethod::kReverse
                                         : adversary::GradientMethod::kForward;
  }
  c.checkpoint_steps = IntegerOr(n, "checkpoint_steps", 0, 1000000, static_cast<int>(c.checkpoint_steps));
  if (const auto v = n.Find("rate_limit")) c.rate_limit = v->Numbers(Positive("N/s, N/s, N/s, N·m/s, N·m/s"), 5);
  if (const auto problem = adversary::CheckConfig(c, sc.fleet, sc.integrator)) {
    const std::string key = problem->key.substr(problem->key.find('.') + 1);
    if (problem->key.rfind("adversary.", 0) == 0) {
      if (const auto at = n.Find(key)) at->FailKey(problem->message);
    }
    n.FailKey(problem->message);
  }
  return c;
}

}  // namespace scenario_detail

adversary::AdversaryConfig AdversaryConfigOf(const Scenario& sc) {
  if (sc.controller != ControllerKind::kFormation) {
    throw ScenarioError(sc.display_path + ":1:1: the adversary needs a formation scenario "
                        "(controller: formation); this one is open_loop");
  }
  if (sc.has_adversary_section) return sc.adversary;
  adversary::AdversaryConfig c;
  c.seed = sc.seed;
  if (const auto problem = adversary::CheckConfig(c, sc.fleet, sc.integrator)) {
    throw ScenarioError(sc.display_path + ":1:1: no 'adversary:' section, and the default "
                        "search does not fit this scenario: " + problem->key + ": " +
                        problem->message + " — add an adversary section (README.md)");
  }
  return c;
}

std::string AdversaryDefaultsNote(const Scenario& sc) {
  if (sc.has_adversary_section) return "";
  const adversary::AdversaryConfig c = AdversaryConfigOf(sc);
  std::string channels;
  for (int k : c.channels) channels += std::string(channels.empty() ? "" : ",") + kDisturbanceNames[k];
  char line[400];
  std::snprintf(line, sizeof line, "%s has no 'adversary:' section: the search uses the defaults (channels %s of "
                "every vehicle on [%g, %g] s, knots every %g s, J = %s over the last %g s, seed %llu; README.md, "
                "'adversary' keys)",
                sc.display_path.c_str(), channels.c_str(), c.start, c.horizon, c.knot_dt,
                adversary::ObjectiveName(c.objective), c.window, static_cast<unsigned long long>(c.seed));
  return line;
}

}  // namespace auvform
