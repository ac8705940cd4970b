// Strict reading of certificate.json (verification/certificate_input.hpp).
#include "verification/certificate_input.hpp"

#include <initializer_list>
#include <set>
#include <unordered_set>
#include <vector>

#include "common/one_line.hpp"
#include "verification/run.hpp"

namespace auvform {
namespace verification {

using nlohmann::json;

namespace {

/// One open array or object while parsing: its current key or element index, and the
/// keys seen so far (objects).
struct Frame {
  bool object{false};
  std::string key;
  long index{-1};
  std::unordered_set<std::string> keys;
};

/// The path of the innermost open container ("obligations[3].parts[0]"; "the top level").
std::string PathOf(const std::vector<Frame>& frames) {
  std::string out;
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    out += frames[i].object ? (out.empty() ? "" : ".") + frames[i].key : "[" + std::to_string(frames[i].index) + "]";
  }
  return out.empty() ? "the top level" : out;
}

/// The path of the value being read in the innermost container.
std::string PathOfValue(const std::vector<Frame>& frames) {
  if (frames.empty()) return "the top level";
  const std::string in = PathOf(frames);
  const std::string base = in == "the top level" ? "" : in;
  const Frame& top = frames.back();
  return top.object ? (base.empty() ? "" : base + ".") + top.key : base + "[" + std::to_string(top.index) + "]";
}

/// Throws the one-line refusal (a key or path quoted may hold a newline).
[[noreturn]] void Refuse(const std::string& why) { throw CertificateInputError(OneLine(why)); }

/// "3000 bytes", "256.0 MiB (268435456 bytes)".
std::string Mib(std::uintmax_t bytes) {
  if (bytes < (1u << 20)) return std::to_string(bytes) + " bytes";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f MiB (%ju bytes)", static_cast<double>(bytes) / (1024.0 * 1024.0), bytes);
  return buf;
}

/// The parser callback: counts the depth before a container is built, remembers the keys
/// of every open object, measures strings.
class StrictReader {
 public:
  explicit StrictReader(const CertificateInputLimits& limits) : limits_(limits) {}

  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
        if (static_cast<int>(frames_.size()) >= limits_.max_depth) {
          Refuse("nesting deeper than " + std::to_string(limits_.max_depth) + " levels at " + PathOfValue(frames_) +
                 " (verify writes at most " + std::to_string(kCertificateFormatDepth) + ")");
        }
        frames_.push_back({event == json::parse_event_t::object_start, "", -1, {}});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        break;
      case json::parse_event_t::key: {
        const std::string& key = parsed.get_ref<const std::string&>();
        Frame& top = frames_.back();
        if (key.size() > limits_.max_string) TooLong(key.size(), "a key in " + PathOf(frames_));
        if (!top.keys.insert(key).second) {
          Refuse("the key \"" + key + "\" appears twice in " + PathOf(frames_) +
                 " (a reader keeping the first and one keeping the last would read different certificates)");
        }
        top.key = key;
        break;
      }
      case json::parse_event_t::value:
        if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
        if (parsed.is_string() && parsed.get_ref<const std::string&>().size() > limits_.max_string) {
          TooLong(parsed.get_ref<const std::string&>().size(), PathOfValue(frames_));
        }
        break;
    }
    return true;
  }

 private:
  [[noreturn]] void TooLong(std::size_t bytes, const std::string& where) const {
    Refuse("a string of " + Mib(bytes) + " at " + where + ", longer than the limit of " + Mib(limits_.max_string));
  }

  const CertificateInputLimits& limits_;
  std::vector<Frame> frames_;
};

using Keys = std::initializer_list<const char*>;

/// The first key of object `j` not in `allowed`, as the line to print.
std::optional<std::string> Extra(const json& j, Keys allowed, const std::string& where) {
  if (!j.is_object()) return std::nullopt;  // a wrong type is the checker's to report
  for (const auto& item : j.items()) {
    bool known = false;
    for (const char* k : allowed) known = known || item.key() == k;
    if (!known) return "unknown key \"" + item.key() + "\" in " + where + ": verify does not write it there";
  }
  return std::nullopt;
}

constexpr Keys kTopKeys = {"format", "format_version", "auvform_version", "created", "scenario", "note",
                           "arithmetic", "libraries", "total_seconds", "summary", "obligations", "partial",
                           "interrupted", "groups_not_evaluated", "groups_not_evaluated_reason"};
constexpr Keys kObligationKeys = {"id", "recipe", "verdict", "statement", "spec_section", "method", "arithmetic",
                                  "hypothesis", "hypotheses", "verdict_text", "margin", "margin_unit", "seconds",
                                  "counts", "inputs", "claims", "witness", "details", "parts"};
constexpr Keys kPartKeys = {"name", "domain", "tree", "verdict", "margin", "counts", "undecided_volume",
                            "seconds", "blocking", "boxes", "boxes_omitted"};

/// The unknown key of one part of obligation `where`.
std::optional<std::string> ExtraInPart(const json& part, const std::string& where) {
  if (auto e = Extra(part, kPartKeys, where)) return e;
  if (!part.is_object()) return std::nullopt;
  if (auto e = Extra(part.value("counts", json()),
                     {"proved", "tangent", "refuted", "undecided", "max_depth", "evaluations"}, where + " counts")) {
    return e;
  }
  if (auto e = Extra(part.value("blocking", json()), {"term", "box"}, where + " blocking")) return e;
  const auto boxes = part.find("boxes");
  if (boxes == part.end() || !boxes->is_array()) return std::nullopt;
  for (std::size_t i = 0; i < boxes->size(); ++i) {
    if (auto e = Extra((*boxes)[i], {"box", "kind", "slack"}, where + " boxes[" + std::to_string(i) + "]")) return e;
  }
  return std::nullopt;
}

/// The unknown key of obligation entry `ob`, the i-th.
std::optional<std::string> ExtraInObligation(const json& ob, std::size_t i) {
  if (!ob.is_object()) return std::nullopt;
  const auto id = ob.find("id");
  const std::string where = "obligations[" + std::to_string(i) + "]" +
                            (id != ob.end() && id->is_string() ? " '" + id->get<std::string>() + "'" : "");
  if (auto e = Extra(ob, kObligationKeys, where)) return e;
  if (auto e = Extra(ob.value("counts", json()), {"boxes", "depth"}, where + " counts")) return e;
  for (const char* list : {"hypotheses", "parts"}) {
    const auto it = ob.find(list);
    if (it == ob.end() || !it->is_array()) continue;
    for (std::size_t k = 0; k < it->size(); ++k) {
      const std::string at = where + " " + list + "[" + std::to_string(k) + "]";
      auto e = std::string(list) == "parts" ? ExtraInPart((*it)[k], at)
                                            : Extra((*it)[k], {"name", "statement", "status", "evidence"}, at);
      if (e) return e;
    }
  }
  return std::nullopt;
}

}  // namespace

std::string OversizedCertificate(std::uintmax_t bytes, const CertificateInputLimits& limits) {
  if (bytes <= limits.max_bytes) return "";
  return "the file has " + Mib(bytes) + ", more than the limit of " + Mib(limits.max_bytes) +
         " (verify writes far less for every shipped scenario)";
}

json ParseCertificateText(std::string_view text, const CertificateInputLimits& limits) {
  const std::string oversized = OversizedCertificate(text.size(), limits);
  if (!oversized.empty()) Refuse(oversized);
  StrictReader reader(limits);
  try {
    return json::parse(text.begin(), text.end(), std::ref(reader));
  } catch (const json::exception& e) {  // parse_error, or out_of_range 406 (a number beyond double)
    Refuse(std::string("not valid JSON: ") + e.what());
  }
}

std::optional<std::string> TooDeepCertificate(const json& certificate, const CertificateInputLimits& limits) {
  std::vector<std::pair<const json*, int>> open = {{&certificate, 1}};
  while (!open.empty()) {
    const auto [j, depth] = open.back();
    open.pop_back();
    if (!j->is_structured()) continue;
    if (depth > limits.max_depth) {
      return "nesting deeper than " + std::to_string(limits.max_depth) + " levels (verify writes at most " +
             std::to_string(kCertificateFormatDepth) + ")";
    }
    for (const json& child : *j) open.push_back({&child, depth + 1});
  }
  return std::nullopt;
}

std::optional<std::string> UnknownCertificateKey(const json& certificate) {
  if (auto e = Extra(certificate, kTopKeys, "the top level")) return e;
  if (!certificate.is_object()) return std::nullopt;
  if (auto e = Extra(certificate.value("scenario", json()), {"name", "sha256", "text"}, "scenario")) return e;
  if (auto e = Extra(certificate.value("arithmetic", json()),
                     {"rounding_mode_outside_interval_ops", "interval_policy", "transcendental_widening_ulps",
                      "transcendental_method", "decimal_inputs"},
                     "arithmetic")) {
    return e;
  }
  if (auto e = Extra(certificate.value("libraries", json()), {"boost", "eigen", "nlohmann_json", "compiler"},
                     "libraries")) {
    return e;
  }
  if (auto e = Extra(certificate.value("summary", json()), {"PROVED", "REFUTED", "INCONCLUSIVE"}, "summary")) {
    return e;
  }
  const auto obligations = certificate.find("obligations");
  if (obligations == certificate.end() || !obligations->is_array()) return std::nullopt;
  for (std::size_t i = 0; i < obligations->size(); ++i) {
    if (auto e = ExtraInObligation((*obligations)[i], i)) return e;
  }
  return std::nullopt;
}

namespace {

/// certificate[key] as a flag; a problem and nullopt when it is missing or not a boolean.
std::optional<bool> Flag(const json& certificate, const char* key, CheckReport* report) {
  const auto it = certificate.find(key);
  if (it == certificate.end()) {
    report->problems.push_back(std::string("\"") + key + "\" is missing (verify writes true or false)");
    return std::nullopt;
  }
  if (!it->is_boolean()) {
    report->problems.push_back(std::string("\"") + key + "\" is " + it->dump() + ", not true or false");
    return std::nullopt;
  }
  return it->get<bool>();
}

/// The groups "groups_not_evaluated" names, each checked; problems for the list's faults.
std::vector<std::string> GroupsNotEvaluated(const json& certificate, const VerificationInputs* scenario,
                                            CheckReport* report) {
  std::vector<std::string> groups;
  const auto list = certificate.find("groups_not_evaluated");
  const bool has_reason = certificate.contains("groups_not_evaluated_reason");
  if (list == certificate.end()) {
    if (has_reason) report->problems.push_back("groups_not_evaluated_reason without groups_not_evaluated");
    return groups;
  }
  if (!list->is_array() || list->empty()) {
    report->problems.push_back("groups_not_evaluated is " + list->dump(-1).substr(0, 80) +
                               ", not a list of vehicle groups (verify writes it only when it left some out)");
    return groups;
  }
  std::set<std::string> known, seen;
  if (scenario != nullptr) {
    for (const VehicleGroup& g : scenario->groups) known.insert(GroupName(g));
  }
  for (const json& g : *list) {
    if (!g.is_string()) {
      report->problems.push_back("groups_not_evaluated holds " + g.dump(-1).substr(0, 80) + ", not a group name");
    } else if (!seen.insert(g.get<std::string>()).second) {
      report->problems.push_back("groups_not_evaluated names '" + g.get<std::string>() + "' twice");
    } else if (scenario != nullptr && known.count(g.get<std::string>()) == 0) {
      report->problems.push_back("groups_not_evaluated names '" + g.get<std::string>() +
                                 "', not a vehicle group of this scenario");
    } else {
      groups.push_back(g.get<std::string>());
    }
  }
  if (certificate.value("groups_not_evaluated_reason", json()) != kGroupsNotEvaluatedReason) {
    report->problems.push_back(std::string("groups_not_evaluated_reason is not \"") + kGroupsNotEvaluatedReason +
                               "\"");
  }
  return groups;
}

}  // namespace

void CheckPartialClaims(const json& certificate, const VerificationInputs* scenario, CheckReport* report) {
  if (!certificate.is_object()) return;
  const std::optional<bool> partial = Flag(certificate, "partial", report);
  const std::optional<bool> interrupted = Flag(certificate, "interrupted", report);
  if (partial && interrupted && *partial != *interrupted) {
    report->problems.push_back(std::string("\"partial\" is ") + (*partial ? "true" : "false") +
                               " but \"interrupted\" is " + (*interrupted ? "true" : "false") +
                               " (verify writes both true when Ctrl-C cut it short, both false otherwise)");
  }
  const std::vector<std::string> groups = GroupsNotEvaluated(certificate, scenario, report);
  if (!groups.empty() && partial == false) {
    report->problems.push_back("\"partial\" is false but groups_not_evaluated names " +
                               std::to_string(groups.size()) +
                               " vehicle groups whose obligations the file does not hold: without them the "
                               "certificate is partial, not whole");
  }
  report->partial = partial.value_or(false) || !groups.empty();
  report->groups_not_rechecked = groups;
}

}  // namespace verification
}  // namespace auvform
