// The helpers every binding file shares (python/bind.hpp): arguments, names, JSON, and the
// GIL-free, Ctrl-C-aware scope of a long call.
#include <signal.h>

#include <cstring>
#include <mutex>

#include <pybind11/stl.h>

#include "common/atomic_file.hpp"
#include "common/interrupt.hpp"
#include "common/nearest_name.hpp"
#include "python/bind.hpp"

namespace auvform::python {
namespace {

std::mutex g_scope_mutex;
int g_scope_depth = 0;
struct sigaction g_python_action;

extern "C" void OnInterruptSignal(int signal_number) {
  RequestInterrupt(signal_number);  // two relaxed atomics: async-signal-safe
}

}  // namespace

std::shared_ptr<const Scenario> ScenarioArgument(const py::object& scenario) {
  if (scenario.is_none()) return std::make_shared<const Scenario>(LoadBuiltinScenario());
  if (py::isinstance<Scenario>(scenario)) return std::make_shared<const Scenario>(scenario.cast<Scenario>());
  if (py::isinstance<py::str>(scenario) || py::hasattr(scenario, "__fspath__")) {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(scenario));
    return std::make_shared<const Scenario>(LoadScenarioFile(path));
  }
  throw py::type_error("scenario: expected an auvform.Scenario, a path of a scenario file or None (the built-in "
                       "default), got " + std::string(py::str(py::type::of(scenario).attr("__name__"))));
}

std::string CheckName(const std::string& what, const std::string& value,
                             const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    if (n == value) return n;
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::optional<std::string> near = NearestName(value, names);
  throw py::value_error(what + " '" + value + "' is unknown" + (near ? "; did you mean '" + *near + "'?" : "") +
                        " (expected one of: " + list + ")");
}

std::string OutputDirectory(const py::object& out_dir) {
  const std::string dir = py::str(py::module_::import("os").attr("fspath")(out_dir));
  EnsureWritableDirectory(dir);
  return dir;
}

py::object JsonToPython(const std::string& json_text) {
  return py::module_::import("json").attr("loads")(json_text);
}

LongCall::LongCall() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // a Ctrl-C before the call
  std::lock_guard<std::mutex> lock(g_scope_mutex);
  if (g_scope_depth++ == 0) {
    ResetInterrupt();
    struct sigaction action;
    std::memset(&action, 0, sizeof action);
    action.sa_handler = OnInterruptSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, &g_python_action);
  }
}

LongCall::~LongCall() {
  std::lock_guard<std::mutex> lock(g_scope_mutex);
  if (--g_scope_depth == 0) {
    sigaction(SIGINT, &g_python_action, nullptr);
    ResetInterrupt();
  }
}

bool LongCall::Interrupted() const { return InterruptRequested(); }

void RaiseKeyboardInterrupt(const std::string& message) {
  PyErr_SetString(PyExc_KeyboardInterrupt, message.c_str());
  throw py::error_already_set();
}

}  // namespace auvform::python
