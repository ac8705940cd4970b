#include "python/bind.hpp"
namespace auvform::python {
void BindVerify(py::module_& m) {}
void BindAdversary(py::module_& m) {}
void BindTuneCampaign(py::module_& m) {}
}
