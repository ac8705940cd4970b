// auvform.Scenario and auvform.ScenarioError (python/bind.hpp).
#include <cmath>

#include <pybind11/stl.h>

#include "python/bind.hpp"
#include "python/scenario_edit.hpp"
#include "scenario/scenario_error.hpp"

namespace auvform::python {
namespace {

/// A Python value as a YAML node: bool, int, float, str, and lists and dicts of them.
YAML::Node ToYaml(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(value)) return YAML::Node(std::string(py::str(value)));
  if (py::isinstance<py::float_>(value)) {
    const double v = value.cast<double>();
    if (!std::isfinite(v)) throw py::value_error("value " + std::string(py::repr(value)) + ": expected a finite number");
    return YAML::Node(std::string(py::repr(value)));
  }
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& item : value.cast<py::dict>()) map[std::string(py::str(item.first))] = ToYaml(item.second);
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    seq.SetStyle(YAML::EmitterStyle::Flow);
    for (const auto& item : value) seq.push_back(ToYaml(item));
    return seq;
  }
  throw py::type_error("value " + std::string(py::repr(value)) +
                       ": expected a bool, int, float, str, or a list or dict of them");
}

/// A YAML node as a Python value: numbers and the words true/false as such, else strings.
py::object FromYaml(const YAML::Node& node) {
  if (node.IsMap()) {
    py::dict d;
    for (auto it = node.begin(); it != node.end(); ++it) d[py::str(it->first.Scalar())] = FromYaml(it->second);
    return std::move(d);
  }
  if (node.IsSequence()) {
    py::list l;
    for (const auto& item : node) l.append(FromYaml(item));
    return std::move(l);
  }
  if (!node.IsScalar()) return py::none();
  const std::string& s = node.Scalar();
  if (node.Tag() == "?") {  // a plain scalar
    long long i = 0;
    double d = 0.0;
    if (s == "true" || s == "false") return py::bool_(s == "true");
    if (YAML::convert<long long>::decode(node, i)) return py::int_(i);
    if (YAML::convert<double>::decode(node, d)) return py::float_(d);
  }
  return py::str(s);
}

/// `sc` with the items of `values` (key path -> value) set at once.
Scenario Edited(const Scenario& sc, const py::dict& values) {
  std::vector<ScenarioEdit> edits;
  for (const auto& item : values) edits.emplace_back(py::str(item.first), ToYaml(item.second));
  try {
    return EditScenario(sc, edits);
  } catch (const std::out_of_range& e) {
    throw py::key_error(e.what());
  }
}

}  // namespace

void BindScenario(py::module_& m) {
  py::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  py::class_<Scenario> c(m, "Scenario", R"(A loaded and validated scenario (README "Scenario files").

Make one with Scenario.from_file(path), Scenario.from_yaml(text) or Scenario.default();
read and change its values by key path with get() and set(): every change is loaded
again by the scenario loader, so a bad value raises ScenarioError as a bad file does.)");
  c.def_static("from_file", [](const std::string& path, std::optional<std::uint64_t> seed) {
        return LoadScenarioFile(path, seed);
      }, py::arg("path"), py::arg("seed") = py::none(),
      "Reads and validates a scenario file; `seed` overrides its top-level seed (as --seed). Raises "
      "ScenarioError 'FILE:LINE:COL: ...' on any problem.");
  c.def_static("from_yaml", [](const std::string& text, const std::string& name, std::optional<std::uint64_t> seed) {
        return LoadScenarioText(text, name, seed);
      }, py::arg("text"), py::arg("name") = "<string>", py::arg("seed") = py::none(),
      "Validates a scenario given as YAML text; `name` stands for the file in error messages "
      "('NAME:LINE:COL: ...').");
  c.def_static("default", [](std::optional<std::uint64_t> seed) { return LoadBuiltinScenario(seed); },
               py::arg("seed") = py::none(),
               "The built-in default scenario (scenarios/paper_default.yaml, embedded at build time).");
  c.def_readonly("name", &Scenario::name, "The scenario's name: key.");
  c.def_readonly("path", &Scenario::display_path, "The file as error messages show it ('built-in:...' for the default).");
  c.def_readonly("text", &Scenario::text, "The YAML text it was loaded from.");
  c.def_readonly("hash", &Scenario::hash, "SHA-256 of the text (lower-case hex), as summary.json records it.");
  c.def_readonly("seed", &Scenario::seed, "The top-level seed (after any override).");
  c.def_property_readonly("controller", [](const Scenario& s) { return ControllerKindName(s.controller); },
                          "'formation' or 'open_loop'.");
  c.def_property_readonly("vehicle_names", [](const Scenario& s) {
        std::vector<std::string> names;
        for (const auto& v : s.fleet) names.push_back(v.name);
        return names;
      }, "The vehicles' names, in file order.");
  c.def_property_readonly("t_final", [](const Scenario& s) { return s.integrator.t_final; }, "Simulated time [s].");
  c.def_property_readonly("dt", [](const Scenario& s) { return s.integrator.dt; }, "Integrator step [s].");
  c.def("get", [](const Scenario& s, const std::string& key_path) {
        try {
          return FromYaml(FindScenarioNode(s, key_path));
        } catch (const std::out_of_range& e) {
          throw py::key_error(e.what());
        }
      }, py::arg("key_path"),
      "The value at a key path of the YAML, e.g. get('defaults.control.kp') or "
      "get('vehicles[1].initial.psi'); KeyError names a missing key and the nearest present one.");
  c.def("set", [](Scenario& s, const std::string& key_path, const py::object& value) {
        py::dict d;
        d[py::str(key_path)] = value;
        s = Edited(s, d);
      },
        py::arg("key_path"), py::arg("value"),
        "Sets the value at a key path (a bool, int, float, str, or list or dict of them) and loads the edited "
        "text again through the scenario loader: ScenarioError when it refuses the value (the message points "
        "into the edited text, path '... (edited)'), KeyError for a key path that names no key (with the "
        "nearest one). A missing last key of a mapping is added (the loader then checks it).");
  c.def("update", [](Scenario& s, const py::dict& values) { s = Edited(s, values); }, py::arg("values"),
        "set(key_path, value) for every item of the dict `values`, loaded once: values that must agree "
        "(integrator.t_final and adversary.horizon) change together.");
  c.def("with_values", &Edited, py::arg("values"), "A copy with update(values) applied.");
  c.def("copy", [](const Scenario& s) { return s; }, "An independent copy.");
  c.def("__repr__", [](const Scenario& s) {
    return "<auvform.Scenario '" + s.name + "' from " + s.display_path + ", " + std::to_string(s.fleet.size()) +
           " vehicles, t_final " + FormatNumber(s.integrator.t_final) + " s>";
  });
}

}  // namespace auvform::python
