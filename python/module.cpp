// The extension module _auvform (README "Python"): the library's commands for Python,
// re-exported with their documentation by python/auvform/__init__.py.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "common/nearest_name.hpp"
#include "common/version.hpp"
#include "python/bind.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_auvform, m) {
  m.doc() = "auvform: simulation and verification of an AUV formation controller (C++ core).";
  m.attr("__version__") = std::string(auvform::AuvformVersion());
  m.def("nearest_name", &auvform::NearestName, py::arg("word"), py::arg("names"),
        "The name of `names` nearest to the misspelt `word`, or None when none is near "
        "(common/nearest_name.hpp, the CLI's 'did you mean').");
  auvform::python::BindScenario(m);
  auvform::python::BindSimulate(m);
  auvform::python::BindVerify(m);
  auvform::python::BindAdversary(m);
  auvform::python::BindTuneCampaign(m);
}
