// Independent re-check of certificate.json (verification/certificate.hpp): no search, only
// the stored split trees replayed and every leaf re-evaluated with the interval layer.
#include <cmath>
#include <stdexcept>

#include "verification/certificate.hpp"
#include "verification/recipes.hpp"

namespace auvform {
namespace verification {

using nlohmann::json;

namespace {

/// Numbers that both sides compute the same way must agree (they are deterministic; the
/// tolerance only absorbs a difference in the last bit, never a tampered value).
bool Same(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(b));
}

bool SameBox(const Box& a, const Box& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].lower() != b[i].lower() || a[i].upper() != b[i].upper()) return false;
  }
  return true;
}

/// Re-evaluates the leaves of one stored part; appends problems prefixed with `where`.
ReplayedPart ReplayPart(const json& stored, const PartSpec& spec, const std::string& where,
                        std::vector<std::string>* problems) {
  ReplayedPart out;
  out.name = spec.name;
  if (!SameBox(BoxFrom(stored.at("domain")), spec.domain)) {
    problems->push_back(where + ": domain does not match the one the inputs define");
    return out;
  }
  try {
    out.leaves = ReplayTree(spec.domain, stored.at("tree").get<std::string>());
  } catch (const std::invalid_argument& e) {
    problems->push_back(where + ": " + e.what());
    return out;
  }
  if (stored.contains("boxes")) {
    const json& boxes = stored.at("boxes");
    if (boxes.size() != out.leaves.size()) {
      problems->push_back(where + ": " + std::to_string(boxes.size()) + " boxes listed but the split tree has " +
                          std::to_string(out.leaves.size()) + " leaves (a box was removed or added)");
      return out;
    }
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const std::string kind = boxes[i].at("kind").get<std::string>();
      if (!SameBox(BoxFrom(boxes[i].at("box")), out.leaves[i].box) ||
          kind != std::string(1, static_cast<char>(out.leaves[i].kind))) {
        problems->push_back(where + ": box " + std::to_string(i) + " differs from leaf " + std::to_string(i) +
                            " of the split tree (edited bound or kind)");
        return out;
      }
    }
  }
  bool all = true;
  for (std::size_t i = 0; i < out.leaves.size(); ++i) {
    Leaf& leaf = out.leaves[i];
    BoxVerdict v;
    if (leaf.kind == LeafKind::kTangent) {
      const auto t = spec.predicate.tangent ? spec.predicate.tangent(leaf.box) : std::nullopt;
      if (t) v = *t;
    } else if (leaf.kind != LeafKind::kUndecided) {
      v = spec.predicate.evaluate(leaf.box);
    }
    const Tribool want = leaf.kind == LeafKind::kRefuted ? Tribool::kFalse : Tribool::kTrue;
    if (leaf.kind != LeafKind::kUndecided && v.value != want) {
      problems->push_back(where + ": leaf " + std::to_string(i) + " (" + std::string(1, static_cast<char>(leaf.kind)) +
                          ") does not re-evaluate as claimed" + (v.blocking.empty() ? "" : ": " + v.blocking));
      all = false;
    }
    leaf.slack = v.slack;
    all = all && (leaf.kind == LeafKind::kProved || leaf.kind == LeafKind::kTangent);
  }
  out.proved = all;
  out.margin = MinSlack(out.leaves);
  if (!Same(NumberFrom(stored.at("margin")), out.margin)) {
    problems->push_back(where + ": stored margin differs from the re-evaluated one");
  }
  if (ParseVerdict(stored.at("verdict").get<std::string>()) != (all ? Verdict::kProved : Verdict::kInconclusive) &&
      all) {
    problems->push_back(where + ": stored part verdict differs from its leaves");
  }
  return out;
}

void CheckObligation(const json& ob, CheckReport* report) {
  const std::string id = ob.at("id").get<std::string>();
  std::vector<std::string> problems;
  const Recipe* recipe = FindRecipe(ob.at("recipe").get<std::string>());
  if (recipe == nullptr) {
    report->problems.push_back(id + ": unknown recipe '" + ob.at("recipe").get<std::string>() + "'");
    return;
  }
  std::vector<PartSpec> specs;
  try {
    specs = recipe->parts(ob.at("inputs"), ob.at("claims"));
  } catch (const std::exception& e) {
    report->problems.push_back(id + ": inputs or claims unusable: " + e.what());
    return;
  }
  const json& parts = ob.at("parts");
  std::vector<ReplayedPart> replayed;
  if (parts.size() != specs.size()) {
    problems.push_back("has " + std::to_string(parts.size()) + " parts, its recipe defines " +
                       std::to_string(specs.size()));
  } else {
    long boxes = 0;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      if (parts[i].at("name") != specs[i].name) problems.push_back("part " + std::to_string(i) + " misnamed");
      replayed.push_back(ReplayPart(parts[i], specs[i], "part '" + specs[i].name + "'", &problems));
      boxes += static_cast<long>(replayed.back().leaves.size());
    }
    if (ob.at("counts").at("boxes").get<long>() != boxes) problems.push_back("box count differs from the trees");
  }
  if (problems.empty()) {
    const Expectation e = recipe->expect(ob, specs, replayed);
    problems.insert(problems.end(), e.problems.begin(), e.problems.end());
    const Verdict stored = ParseVerdict(ob.at("verdict").get<std::string>());
    if (stored != e.verdict) {
      problems.push_back(std::string("verdict ") + VerdictName(stored) + " but the re-check gives " +
                         VerdictName(e.verdict));
    }
    if (!Same(NumberFrom(ob.at("margin")), e.margin)) {
      problems.push_back("margin " + ob.at("margin").dump() + " but the re-check gives " + NumberJson(e.margin).dump());
    }
  }
  for (const auto& p : problems) report->problems.push_back(id + ": " + p);
  if (problems.empty()) report->accepted.push_back(id);
}

/// j[key] if j is an object holding a string there, else `fallback`: json::value() throws
/// for another type, which must not escape the checker (issue 8, tests/reliability/corpus/certificate/).
std::string StringOr(const json& j, const char* key, const std::string& fallback) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

}  // namespace

CheckReport CheckCertificate(const json& certificate) {
  CheckReport report;
  if (StringOr(certificate, "format", "") != "auvform-certificate" ||
      !certificate.contains("obligations") || !certificate.at("obligations").is_array()) {
    report.malformed = true;
    report.problems.push_back("not an auvform certificate (format / obligations missing)");
    return report;
  }
  for (const json& ob : certificate.at("obligations")) {
    try {
      CheckObligation(ob, &report);
    } catch (const std::exception& e) {
      report.malformed = true;
      report.problems.push_back(StringOr(ob, "id", "?") + ": malformed entry: " + e.what());
    }
  }
  if (certificate.at("obligations").empty()) report.problems.push_back("no obligations");
  return report;
}

}  // namespace verification
}  // namespace auvform
