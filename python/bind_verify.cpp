// auvform.verify / Certificate and auvform.check_certificate / CheckReport (python/bind.hpp).
#include <pybind11/stl.h>

#include "common/atomic_file.hpp"
#include "python/bind.hpp"
#include "run/certificate_run.hpp"
#include "verification/certificate_input.hpp"
#include "verification/inputs.hpp"

namespace auvform::python {
namespace {

/// A hypothesis an obligation's verdict rests on (certificate.json "hypotheses").
struct Hypothesis {
  std::string name, statement, status, evidence;
};

/// One obligation of a certificate: its verdict, margin and hypotheses.
struct Obligation {
  std::string id, recipe, statement, spec_section, verdict, verdict_text, margin_unit;
  double margin{0.0}, seconds{0.0};
  std::vector<Hypothesis> hypotheses;
};

/// certificate.json with its obligations typed.
struct Certificate {
  nlohmann::json json;
  std::vector<Obligation> obligations;
};

std::string Text(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j.at(key).is_string() ? j.at(key).get<std::string>() : "";
}
double Number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : std::nan("");
}

Certificate Typed(nlohmann::json json) {
  Certificate c;
  for (const nlohmann::json& o : json.value("obligations", nlohmann::json::array())) {
    Obligation ob{Text(o, "id"), Text(o, "recipe"), Text(o, "statement"), Text(o, "spec_section"),
                  Text(o, "verdict"), Text(o, "verdict_text"), Text(o, "margin_unit"), Number(o, "margin"),
                  Number(o, "seconds"), {}};
    for (const nlohmann::json& h : o.value("hypotheses", nlohmann::json::array())) {
      ob.hypotheses.push_back({Text(h, "name"), Text(h, "statement"), Text(h, "status"), Text(h, "evidence")});
    }
    c.obligations.push_back(std::move(ob));
  }
  c.json = std::move(json);
  return c;
}

Certificate Verify(const py::object& scenario, const py::object& out_dir, double budget, int threads) {
  const std::shared_ptr<const Scenario> sc = ScenarioArgument(scenario);
  if (sc->controller != ControllerKind::kFormation) {
    throw py::value_error("verify needs a formation scenario; " + sc->display_path + " uses controller open_loop");
  }
  if (!(budget > 0)) throw py::value_error("budget: " + std::to_string(budget) + " — expected a positive number [s]");
  if (threads < 1 || threads > 64) throw py::value_error("threads: " + std::to_string(threads) + " — expected 1..64");
  const std::string dir = out_dir.is_none() ? "" : OutputDirectory(out_dir);
  verification::VerifyOptions options;
  options.budget_seconds = budget;
  options.threads = threads;
  LongCall call;
  Certificate c = call.Run([&] {
    const auto inputs = ScenarioVerificationInputs(*sc);
    nlohmann::json json = ScenarioCertificate(*sc, verification::RunAllObligations(inputs, options));
    if (!dir.empty()) WriteFileAtomic(dir + "/certificate.json", json.dump(1) + "\n");
    return Typed(std::move(json));
  });
  if (c.json.value("interrupted", false)) {
    RaiseKeyboardInterrupt("verify interrupted" + (dir.empty() ? std::string() : ": partial certificate written to " +
                                                                    dir + "/certificate.json (\"partial\": true)"));
  }
  return c;
}

const Obligation& Find(const Certificate& c, const std::string& id) {
  std::vector<std::string> ids;
  for (const Obligation& o : c.obligations) ids.push_back(o.id);
  const std::string known = CheckName("obligation", id, ids);
  for (const Obligation& o : c.obligations) {
    if (o.id == known) return o;
  }
  throw py::key_error(id);
}

void BindCertificate(py::module_& m) {
  py::class_<Hypothesis>(m, "Hypothesis", "A hypothesis a verdict rests on (docs/theory.md §6.9).")
      .def_readonly("name", &Hypothesis::name, "'H_sat', 'A_rho', 'A_NN', 'A0' or a lemma's obligation id.")
      .def_readonly("statement", &Hypothesis::statement, "What it says.")
      .def_readonly("status", &Hypothesis::status, "'PROVED', 'REFUTED', 'INCONCLUSIVE' (decided neither way) or 'ASSUMED' (not a question the tool decides).")
      .def_readonly("evidence", &Hypothesis::evidence, "PROVED: by which obligation; REFUTED, INCONCLUSIVE: the numbers; ASSUMED: why.")
      .def("__repr__", [](const Hypothesis& h) { return "<Hypothesis " + h.name + " " + h.status + ">"; });
  py::class_<Obligation>(m, "Obligation", "One proof obligation of a certificate (docs/theory.md §6).")
      .def_readonly("id", &Obligation::id, "e.g. 'O1.lncosh', 'O3.box_u', 'O4.ultimate_bound'.")
      .def_readonly("recipe", &Obligation::recipe, "The checker's key to rebuild its predicates.")
      .def_readonly("statement", &Obligation::statement, "The claim in words.")
      .def_readonly("spec_section", &Obligation::spec_section, "Where docs/theory.md states it.")
      .def_readonly("verdict", &Obligation::verdict, "'PROVED', 'REFUTED' or 'INCONCLUSIVE'.")
      .def_readonly("verdict_text", &Obligation::verdict_text, "The verdict in words, as verify prints it (with what it rests on).")
      .def_readonly("margin", &Obligation::margin, "Certified slack of the claim, in margin_unit (negative: by how much it fails).")
      .def_readonly("margin_unit", &Obligation::margin_unit, "Unit of margin, e.g. 'N', 'N*m'.")
      .def_readonly("seconds", &Obligation::seconds, "Wall time spent on it [s].")
      .def_readonly("hypotheses", &Obligation::hypotheses, "The Hypothesis list its verdict rests on.")
      .def("__repr__", [](const Obligation& o) { return "<Obligation " + o.id + " " + o.verdict_text + ">"; });
  py::class_<Certificate>(m, "Certificate", "certificate.json of a verify run, with its obligations typed.")
      .def_readonly("obligations", &Certificate::obligations, "The Obligation list, in the order verify ran them.")
      .def_property_readonly("verdicts", [](const Certificate& c) {
        py::dict d;
        for (const Obligation& o : c.obligations) d[py::str(o.id)] = o.verdict;
        return d;
      }, "obligation id -> verdict.")
      .def_property_readonly("partial", [](const Certificate& c) { return c.json.value("partial", false); },
                             "True when verify was interrupted (the certificate vouches only for what it holds).")
      .def_property_readonly("summary", [](const Certificate& c) { return JsonToPython(c.json.value("summary", nlohmann::json()).dump()); },
                             "Counts of the verdicts.")
      .def("__getitem__", &Find, py::arg("id"), py::return_value_policy::reference_internal,
           "The obligation with this id (ValueError names the nearest id).")
      .def("to_json", [](const Certificate& c) { return JsonToPython(c.json.dump()); }, "certificate.json as a dict.")
      .def("write", [](const Certificate& c, const std::string& path) { WriteFileAtomic(path, c.json.dump(1) + "\n"); },
           py::arg("path"), "Writes the certificate to `path` (atomically), in the CLI's format.")
      .def_static("from_file", [](const std::string& path) { return Typed(ReadCertificateFile(path)); }, py::arg("path"),
                  "Reads a certificate.json strictly (CertificateError when it is not one).");
}

void BindCheck(py::module_& m) {
  py::class_<verification::CheckReport>(m, "CheckReport", "What check_certificate found (`auvform check-certificate`).")
      .def_property_readonly("accepted", &verification::CheckReport::Accepted, "Every obligation re-checked without a problem.")
      .def_readonly("problems", &verification::CheckReport::problems, "Reasons for rejection, 'id: reason'.")
      .def_readonly("accepted_ids", &verification::CheckReport::accepted, "Obligations re-checked without problems.")
      .def_readonly("partial", &verification::CheckReport::partial, "The certificate says verify was cut short.")
      .def_readonly("boost_leaves", &verification::CheckReport::boost_leaves, "Leaf boxes re-evaluated in Boost.Interval.")
      .def_readonly("arb_leaves", &verification::CheckReport::arb_leaves, "Leaf boxes re-evaluated in Arb too.")
      .def_readonly("groups_not_rechecked", &verification::CheckReport::groups_not_rechecked,
                    "Vehicle groups a partial certificate does not hold.");
  m.def("check_certificate", [](const std::string& path, const std::string& scenario) {
    LongCall call;
    verification::CheckReport report = call.Run([&] { return CheckScenarioCertificate(ReadCertificateFile(path), scenario); });
    if (report.malformed) {
      std::string why;
      for (const std::string& p : report.problems) why += (why.empty() ? "" : "; ") + p;
      throw verification::CertificateInputError(path + " is malformed: " + why);
    }
    return report;
  }, py::arg("path"), py::arg("scenario") = "",
  "Re-checks a certificate.json box by box without searching, bound to its scenario (`scenario`: the file "
  "it was made from; default: the text it embeds, or the built-in default by its hash), as `auvform "
  "check-certificate`. Returns a CheckReport; raises CertificateError for a file that is not a certificate.");
}

}  // namespace

void BindVerify(py::module_& m) {
  py::register_exception<verification::CertificateInputError>(m, "CertificateError", PyExc_ValueError);
  BindCertificate(m);
  BindCheck(m);
  m.def("verify", &Verify, py::arg("scenario") = py::none(), py::arg("out_dir") = py::none(), py::arg("budget") = 60.0,
        py::arg("threads") = 2,
        "Checks the proof obligations O1-O4, O7, O8 (docs/theory.md §6) in rigorous interval arithmetic, as `auvform "
        "verify`; with out_dir writes certificate.json. budget: wall-time budget of the searches [s]; threads: of "
        "each branch-and-bound search. Returns a Certificate. Ctrl-C: the partial certificate is written and "
        "KeyboardInterrupt raised.");
}

}  // namespace auvform::python
