// Scenario.get / Scenario.set (python/scenario_edit.hpp).
#include "python/scenario_edit.hpp"

#include <cctype>
#include <stdexcept>
#include <vector>

#include "common/nearest_name.hpp"

namespace auvform::python {
namespace {

/// "vehicles[1].initial.psi" → vehicles, 1, initial, psi ("vehicles.1.initial.psi" too).
std::vector<std::string> SplitKeyPath(const std::string& key_path) {
  std::vector<std::string> parts;
  std::string current;
  for (char c : key_path) {
    if (c == '.' || c == '[' || c == ']') {
      if (!current.empty()) parts.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) parts.push_back(current);
  if (parts.empty()) throw std::out_of_range("key path '" + key_path + "' is empty");
  return parts;
}

bool IsIndex(const std::string& part) {
  for (char c : part) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return !part.empty();
}

std::string Joined(const std::vector<std::string>& parts, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) out += IsIndex(parts[i]) ? "[" + parts[i] + "]" : (i ? "." : "") + parts[i];
  return out;
}

/// The child `part` of `node` (mapping key or sequence index); `create_last` adds a missing
/// key of a mapping. Throws std::out_of_range naming what is missing.
YAML::Node Child(const YAML::Node& node, const std::vector<std::string>& parts, std::size_t i, bool create_last) {
  const std::string& part = parts[i];
  const std::string where = i == 0 ? "the scenario" : "'" + Joined(parts, i) + "'";
  if (node.IsSequence()) {
    if (!IsIndex(part) || std::stoul(part) >= node.size()) {
      throw std::out_of_range("key path '" + Joined(parts, parts.size()) + "': " + where + " is a list of " +
                              std::to_string(node.size()) + " items; '" + part + "' is not an index of it");
    }
    return node[std::stoul(part)];
  }
  if (!node.IsMap()) {
    throw std::out_of_range("key path '" + Joined(parts, parts.size()) + "': " + where + " is a value, not a mapping");
  }
  std::vector<std::string> keys;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    keys.push_back(it->first.Scalar());
    if (keys.back() == part) return it->second;
  }
  const std::optional<std::string> near = NearestName(part, keys);
  if (create_last && i + 1 == parts.size() && !near) {
    YAML::Node added = node;
    added[part] = YAML::Node();
    return added[part];
  }
  std::string list;
  for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
  throw std::out_of_range("key path '" + Joined(parts, parts.size()) + "': " + where + " has no key '" + part + "'" +
                          (near ? "; did you mean '" + *near + "'?" : "") + " (its keys: " + list + ")");
}

YAML::Node Navigate(const YAML::Node& root, const std::string& key_path, bool create_last) {
  const std::vector<std::string> parts = SplitKeyPath(key_path);
  YAML::Node node = root;
  for (std::size_t i = 0; i < parts.size(); ++i) node.reset(Child(node, parts, i, create_last));
  return node;
}

}  // namespace

YAML::Node FindScenarioNode(const Scenario& scenario, const std::string& key_path) {
  return Navigate(YAML::Load(scenario.text), key_path, false);
}

Scenario EditScenario(const Scenario& scenario, const std::vector<ScenarioEdit>& edits) {
  YAML::Node root = YAML::Load(scenario.text);
  for (const auto& [key_path, value] : edits) {
    YAML::Node target = Navigate(root, key_path, true);
    target = value;
  }
  YAML::Emitter out;
  out << root;
  const std::string suffix = " (edited)";
  const std::string& path = scenario.display_path;
  const bool edited = path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  return LoadScenarioText(std::string(out.c_str()) + "\n", edited ? path : path + suffix);
}

}  // namespace auvform::python
