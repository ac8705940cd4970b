#include "scenario/node_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>

#include "common/one_line.hpp"

namespace auvform {
namespace {

std::string Unit(const std::string& unit) { return unit.empty() ? "" : " (" + unit + ")"; }

std::string JoinList(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

/// Parses a finite decimal number, the whole string.
std::optional<double> ParseNumber(const std::string& text) {
  if (text.empty() || text.find_first_of("xXpP") != std::string::npos) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

}  // namespace

std::string FormatNumber(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

bool NumberRule::Accepts(double v) const {
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string NumberRule::Expected() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  std::string text;
  if (!has_lo && !has_hi) {
    text = "a number";
  } else if (has_lo && !has_hi) {
    text = lo == 0.0 && lo_open ? "a positive number"
                                : "a number " + std::string(lo_open ? "> " : ">= ") + FormatNumber(lo);
  } else if (!has_lo) {
    text = "a number " + std::string(hi_open ? "< " : "<= ") + FormatNumber(hi);
  } else {
    text = "a number in " + std::string(lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) +
           (hi_open ? ")" : "]");
  }
  return text + Unit(unit);
}

std::string PlainDecimal(double x) {
  char b[64];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(b, sizeof b, "%.*g", p, x);
    if (std::strtod(b, nullptr) != x) continue;
    const double a = std::fabs(x);
    if (std::strchr(b, 'e') != nullptr && a >= 1e-4 && a < 1e16) {
      // The same p significant digits, positionally.
      const int decimals = std::max(0, p - 1 - static_cast<int>(std::floor(std::log10(a))));
      std::snprintf(b, sizeof b, "%.*f", decimals, x);
    }
    return b;
  }
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

NumberRule AnyNumber(const std::string& unit) {
  NumberRule r;
  r.unit = unit;
  return r;
}
NumberRule Positive(const std::string& unit) {
  NumberRule r;
  r.lo = 0.0;
  r.lo_open = true;
  r.unit = unit;
  return r;
}
NumberRule NonNegative(const std::string& unit) {
  NumberRule r;
  r.lo = 0.0;
  r.unit = unit;
  return r;
}

NodeReader::NodeReader(YAML::Node node, std::string path, YAML::Mark key_mark,
                       std::shared_ptr<const std::string> file)
    : node_(std::move(node)), path_(std::move(path)), key_mark_(key_mark), file_(std::move(file)) {}

NodeReader NodeReader::Root(const YAML::Node& root, const std::string& file_name) {
  return NodeReader(root, "", root.Mark(), std::make_shared<const std::string>(file_name));
}

NodeReader NodeReader::Child(const YAML::Node& value, const std::string& path,
                             const YAML::Mark& key) const {
  return NodeReader(value, path, key, file_);
}

std::string NodeReader::Where(const YAML::Mark& mark) const {
  const YAML::Mark& m = !mark.is_null() ? mark : key_mark_;
  if (m.is_null()) return *file_ + ":1:1";
  return *file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string NodeReader::ValueText() const {
  if (!node_.IsDefined() || node_.IsNull()) return "";
  std::string text = node_.Scalar();
  if (!node_.IsScalar()) {
    YAML::Emitter out;
    out << YAML::Flow << node_;
    text = out.c_str();
  }
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

ScenarioError::ScenarioError(const std::string& message) : std::runtime_error(OneLine(message)) {}

void NodeReader::Fail(const std::string& expected) const {
  throw ScenarioError(Where(node_.Mark()) + ": key '" + path_ + "': value '" + ValueText() +
                      "' — expected " + expected);
}

void NodeReader::FailKey(const std::string& message) const {
  throw ScenarioError(Where(key_mark_) + ": key '" + path_ + "': " + message);
}

std::optional<NodeReader> NodeReader::Find(const std::string& key) const {
  if (!node_.IsMap()) Fail("a mapping with key '" + key + "'");
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      return Child(it->second, path_.empty() ? key : path_ + "." + key, it->first.Mark());
    }
  }
  return std::nullopt;
}

NodeReader NodeReader::Get(const std::string& key, const std::string& expected) const {
  if (auto found = Find(key)) return *found;
  const std::string full = path_.empty() ? key : path_ + "." + key;
  throw ScenarioError(Where(key_mark_) + ": missing required key '" + full + "' — expected " +
                      expected);
}

void NodeReader::CheckKeys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) Fail("a mapping with keys " + JoinList(allowed));
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
    const std::string full = path_.empty() ? key : path_ + "." + key;
    bool known = false;
    for (const auto& a : allowed) known = known || a == key;
    if (!known) {
      throw ScenarioError(Where(it->first.Mark()) + ": unknown key '" + full +
                          "' — expected one of: " + JoinList(allowed));
    }
    if (!seen.insert(key).second) {
      throw ScenarioError(Where(it->first.Mark()) + ": duplicate key '" + full + "'");
    }
  }
}

std::vector<NodeReader> NodeReader::Items(const std::string& expected) const {
  if (!node_.IsSequence()) Fail(expected);
  std::vector<NodeReader> items;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    const YAML::Node item = node_[i];
    items.push_back(Child(item, path_ + "[" + std::to_string(i) + "]", item.Mark()));
  }
  return items;
}

void NodeReader::RequireScalar(const std::string& expected) const {
  if (!node_.IsScalar()) Fail(expected);
}

bool NodeReader::IsWord(const std::string& word) const {
  return node_.IsScalar() && node_.Tag() != "!" && node_.Scalar() == word;
}

double NodeReader::Number(const NumberRule& rule) const {
  RequireScalar(rule.Expected());
  const std::optional<double> v = node_.Tag() == "!" ? std::nullopt : ParseNumber(node_.Scalar());
  if (!v || !rule.Accepts(*v)) Fail(rule.Expected());
  return *v;
}

std::uint64_t NodeReader::Unsigned(const std::string& expected) const {
  RequireScalar(expected);
  const std::string& s = node_.Scalar();
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (node_.Tag() == "!" || s.empty() || ec != std::errc() || end != s.data() + s.size()) {
    Fail(expected);
  }
  return v;
}

std::int64_t NodeReader::Integer(std::int64_t lo, std::int64_t hi,
                                 const std::string& expected) const {
  RequireScalar(expected);
  const std::string& s = node_.Scalar();
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (node_.Tag() == "!" || s.empty() || ec != std::errc() || end != s.data() + s.size() ||
      v < lo || v > hi) {
    Fail(expected);
  }
  return v;
}

bool NodeReader::Bool() const {
  for (const char* t : {"true", "True", "TRUE"}) {
    if (IsWord(t)) return true;
  }
  for (const char* f : {"false", "False", "FALSE"}) {
    if (IsWord(f)) return false;
  }
  Fail("true or false");
}

std::string NodeReader::String(const std::string& expected) const {
  if (!node_.IsScalar() || node_.Scalar().empty()) Fail(expected);
  return node_.Scalar();
}

std::string NodeReader::Choice(const std::vector<std::string>& options) const {
  for (const auto& o : options) {
    if (node_.IsScalar() && node_.Scalar() == o) return o;
  }
  Fail("one of: " + JoinList(options));
}

Eigen::Vector3d NodeReader::Vector3(const NumberRule& rule, bool allow_scalar) const {
  const std::string what = "a list of 3 numbers" + std::string(allow_scalar ? " or one number" : "");
  if (allow_scalar && node_.IsScalar()) {
    if (!ParseNumber(node_.Scalar())) Fail(rule.Expected() + ", or " + what);
    return Eigen::Vector3d::Constant(Number(rule));
  }
  const std::vector<double> v = Numbers(rule, 3);
  return {v[0], v[1], v[2]};
}

std::vector<double> NodeReader::Numbers(const NumberRule& rule, std::size_t size,
                                        std::size_t min_size) const {
  std::string what = "a list of numbers";
  if (size) what = "a list of " + std::to_string(size) + " numbers";
  if (!size && min_size) what = "a list of at least " + std::to_string(min_size) + " numbers";
  const std::vector<NodeReader> items = Items(what + Unit(rule.unit));
  if ((size && items.size() != size) || items.size() < min_size) Fail(what + Unit(rule.unit));
  std::vector<double> out;
  for (const auto& item : items) out.push_back(item.Number(rule));
  return out;
}

YAML::Node LoadYamlText(const std::string& text, const std::string& display_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(display_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

}  // namespace auvform
