// Witness files of the search (theory §7): write, read back and validate.
#include "adversary/witness.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace auvform {
namespace adversary {
namespace {

constexpr const char* kFormat = "auvform-adversary-witness/1";

std::string Full(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Short(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

[[noreturn]] void Fail(const std::string& file, long line, long col, const std::string& what) {
  throw WitnessError(file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what);
}

/// j[key] if it is a string, "" if absent; json::value() would throw a type_error for a
/// key of another type, which is no one-line WitnessError (tests/reliability/corpus/witness/).
std::string StringOr(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

bool Close(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b)); }

/// The fields of one CSV line and the 1-based character column where each starts.
void SplitLine(const std::string& line, std::vector<std::string>* fields, std::vector<long>* cols) {
  fields->clear();
  cols->clear();
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    fields->push_back(line.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    cols->push_back(static_cast<long>(begin) + 1);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
}

double ParseNumber(const std::string& text, const std::string& file, long line, long col,
                   const std::string& column) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || errno == ERANGE || !std::isfinite(v)) {
    Fail(file, line, col, "column '" + column + "': '" + text + "' is not a finite number");
  }
  return v;
}

nlohmann::json Require(const nlohmann::json& j, const std::string& key, bool number,
                       const std::string& file) {
  if (!j.contains(key) || (number ? !j[key].is_number() : !j[key].is_string())) {
    Fail(file, 1, 1, "key '" + key + "' missing or not a " + (number ? "number" : "string") +
                         " (a sidecar written by 'auvform adversary' has it)");
  }
  return j[key];
}

void CheckGrid(const AdversaryProblem& problem, const Sidecar& s, const std::string& file) {
  const AdversaryConfig& c = problem.config();
  const std::pair<const char*, double> grid[] = {{"start", c.start},
                                                 {"horizon", c.horizon},
                                                 {"knot_dt", c.knot_dt},
                                                 {"window", c.window},
                                                 {"dt", problem.integrator().dt}};
  for (const auto& [key, expected] : grid) {
    const double v = Require(s.json, key, true, file).get<double>();
    if (!Close(v, expected)) {
      Fail(file, 1, 1, std::string(key) + " = " + Short(v) + " s, but the scenario's adversary "
                       "grid has " + key + " = " + Short(expected) + " s");
    }
  }
}

/// Sets the initial-offset and parameter variables of p from the sidecar.
void ReadExtras(const AdversaryProblem& problem, const Sidecar& s, const std::string& file,
                Eigen::VectorXd* p) {
  const nlohmann::json extras = s.json.value("extra_variables", nlohmann::json::object());
  if (!extras.is_object()) Fail(file, 1, 1, "extra_variables must be an object");
  int expected = 0;
  for (int j = 0; j < problem.size(); ++j) {
    const Variable& v = problem.variables()[static_cast<std::size_t>(j)];
    if (v.kind == Variable::Kind::kKnot) continue;
    expected++;
    if (!extras.contains(v.name) || !extras[v.name].is_number()) {
      Fail(file, 1, 1, "extra_variables lacks '" + v.name + "' (" + v.unit +
                           "), which the scenario's adversary section searches");
    }
    const double x = extras[v.name].get<double>();
    if (!(x >= v.lower && x <= v.upper)) {
      Fail(file, 1, 1, "extra_variables." + v.name + " = " + Short(x) + " " + v.unit +
                           " is outside [" + Short(v.lower) + ", " + Short(v.upper) + "]");
    }
    (*p)[j] = x;
  }
  if (static_cast<int>(extras.size()) != expected) {
    Fail(file, 1, 1, "extra_variables has " + std::to_string(extras.size()) +
                         " entries, the scenario's adversary section searches " +
                         std::to_string(expected));
  }
}

}  // namespace

std::string SidecarPath(const std::string& csv_path) {
  const std::size_t dot = csv_path.rfind('.');
  const std::size_t slash = csv_path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return csv_path + ".json";
  }
  return csv_path.substr(0, dot) + ".json";
}

std::vector<std::string> WitnessColumns(const AdversaryProblem& problem) {
  std::vector<std::string> columns{"t[s]"};
  for (const SelectedChannel& c : problem.channels()) {
    columns.push_back(problem.fleet()[static_cast<std::size_t>(c.vehicle)].name + "." +
                      kDisturbanceNames[c.channel] + "[" + kDisturbanceUnits[c.channel] + "]");
  }
  return columns;
}

std::string WitnessCsv(const AdversaryProblem& problem, const Eigen::VectorXd& p) {
  std::ostringstream s;
  const std::vector<std::string> columns = WitnessColumns(problem);
  for (std::size_t k = 0; k < columns.size(); ++k) s << (k ? "," : "") << columns[k];
  s << "\n";
  const AdversaryConfig& c = problem.config();
  for (int j = 0; j < c.KnotCount(); ++j) {
    s << Full(c.start + j * c.knot_dt);
    for (const SelectedChannel& ch : problem.channels()) s << "," << Full(p[ch.offset + j]);
    s << "\n";
  }
  return s.str();
}

nlohmann::ordered_json WitnessSidecar(const AdversaryProblem& problem, const Eigen::VectorXd& p,
                                      const WitnessInfo& info) {
  const AdversaryConfig& c = problem.config();
  nlohmann::ordered_json bounds = nlohmann::ordered_json::object();
  const std::vector<std::string> columns = WitnessColumns(problem);
  for (std::size_t k = 0; k < problem.channels().size(); ++k) {
    bounds[columns[k + 1]] = problem.channels()[k].bound;
  }
  nlohmann::ordered_json extras = nlohmann::ordered_json::object();
  for (int j = 0; j < problem.size(); ++j) {
    const Variable& v = problem.variables()[static_cast<std::size_t>(j)];
    if (v.kind != Variable::Kind::kKnot) extras[v.name] = p[j];
  }
  return {{"format", kFormat},
          {"scenario", info.scenario},
          {"scenario_hash", info.scenario_hash},
          {"objective", ObjectiveName(c.objective)},
          {"peak_exponent", c.peak_exponent},
          {"start", c.start},
          {"horizon", c.horizon},
          {"knot_dt", c.knot_dt},
          {"window", c.window},
          {"dt", problem.integrator().dt},
          {"columns", columns},
          {"bounds", bounds},
          {"interpolation", "piecewise linear between knots; the scenario's own disturbance "
                            "before start and on every other channel"},
          {"extra_variables", extras},
          {"J", info.J},
          {"J_units", "m^2"},
          {"optimizer", info.optimizer}};
}

Sidecar ReadSidecar(const std::string& path, const std::string& scenario_hash) {
  std::ifstream in(path);
  if (!in) Fail(path, 1, 1, std::string("cannot open the witness sidecar: ") + std::strerror(errno));
  Sidecar s;
  try {
    s.json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    Fail(path, 1, static_cast<long>(e.byte), std::string("not valid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    // e.g. out_of_range 406, a number beyond double (found by fuzz_witness:
    // tests/reliability/corpus/witness/sidecar-number-overflow)
    Fail(path, 1, 1, std::string("not valid JSON: ") + e.what());
  }
  if (!s.json.is_object() || StringOr(s.json, "format") != kFormat) {
    Fail(path, 1, 1, std::string("not a witness sidecar (expected \"format\": \"") + kFormat + "\")");
  }
  s.info.scenario_hash = Require(s.json, "scenario_hash", false, path).get<std::string>();
  if (s.info.scenario_hash != scenario_hash) {
    Fail(path, 1, 1, "scenario_hash " + s.info.scenario_hash.substr(0, 12) +
                         "... does not match the scenario given (" + scenario_hash.substr(0, 12) +
                         "...): this witness was found for another scenario file");
  }
  s.info.scenario = StringOr(s.json, "scenario");
  s.info.optimizer = StringOr(s.json, "optimizer");
  s.info.J = Require(s.json, "J", true, path).get<double>();
  const std::string objective = Require(s.json, "objective", false, path).get<std::string>();
  const auto kind = ParseObjective(objective);
  if (!kind) Fail(path, 1, 1, "objective '" + objective + "' — expected mean, terminal or peak");
  s.objective = *kind;
  const nlohmann::json exponent = Require(s.json, "peak_exponent", true, path);
  if (!exponent.is_number_integer() || exponent.get<int>() < 1 || exponent.get<int>() > 64) {
    Fail(path, 1, 1, "peak_exponent must be an integer in 1..64");
  }
  s.peak_exponent = exponent.get<int>();
  return s;
}

Eigen::VectorXd ReadWitness(const AdversaryProblem& problem, const std::string& csv_path,
                            const Sidecar& sidecar) {
  const std::string side = SidecarPath(csv_path);
  CheckGrid(problem, sidecar, side);
  std::ifstream in(csv_path);
  if (!in) Fail(csv_path, 1, 1, std::string("cannot open the witness: ") + std::strerror(errno));
  const std::vector<std::string> columns = WitnessColumns(problem);
  std::vector<std::string> fields;
  std::vector<long> cols;
  std::string line;
  if (!std::getline(in, line)) Fail(csv_path, 1, 1, "empty file; expected the header line");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  SplitLine(line, &fields, &cols);
  for (std::size_t k = 0; k < std::max(fields.size(), columns.size()); ++k) {
    const long col = k < cols.size() ? cols[k] : static_cast<long>(line.size()) + 1;
    if (k >= fields.size()) Fail(csv_path, 1, col, "missing column '" + columns[k] + "'");
    if (k >= columns.size()) Fail(csv_path, 1, col, "unexpected column '" + fields[k] + "'");
    if (fields[k] != columns[k]) {
      Fail(csv_path, 1, col, "column " + std::to_string(k + 1) + " is '" + fields[k] +
                                 "', expected '" + columns[k] + "' (the scenario's selection)");
    }
  }
  const AdversaryConfig& c = problem.config();
  const int knots = c.KnotCount();
  Eigen::VectorXd p = Eigen::VectorXd::Zero(problem.size());
  long line_no = 1;
  for (int j = 0; std::getline(in, line); ++j) {
    line_no++;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) Fail(csv_path, line_no, 1, "empty line");
    if (j >= knots) {
      Fail(csv_path, line_no, 1, "more rows than the " + std::to_string(knots) + " knots of [" +
                                     Short(c.start) + ", " + Short(c.horizon) + "] s every " +
                                     Short(c.knot_dt) + " s: the witness has another horizon");
    }
    SplitLine(line, &fields, &cols);
    if (fields.size() != columns.size()) {
      Fail(csv_path, line_no, 1, std::to_string(fields.size()) + " fields, expected " +
                                     std::to_string(columns.size()));
    }
    const double t = ParseNumber(fields[0], csv_path, line_no, cols[0], columns[0]);
    if (!Close(t, c.start + j * c.knot_dt)) {
      Fail(csv_path, line_no, cols[0], "t = " + Short(t) + " s, expected knot " +
                                           std::to_string(j) + " at " +
                                           Short(c.start + j * c.knot_dt) + " s");
    }
    for (std::size_t k = 0; k < problem.channels().size(); ++k) {
      const SelectedChannel& ch = problem.channels()[k];
      const double v = ParseNumber(fields[k + 1], csv_path, line_no, cols[k + 1], columns[k + 1]);
      if (std::fabs(v) > ch.bound) {
        Fail(csv_path, line_no, cols[k + 1], columns[k + 1] + " = " + Short(v) +
                                                 " exceeds its bound d_bar = " + Short(ch.bound) +
                                                 " " + kDisturbanceUnits[ch.channel]);
      }
      p[ch.offset + j] = v;
      // The scenario's rate limit (adversary.rate_limit): the step from the previous knot.
      const double step = c.KnotStepLimit(ch.channel);
      if (j > 0 && !(std::fabs(v - p[ch.offset + j - 1]) <= step * (1.0 + 1e-12))) {
        Fail(csv_path, line_no, cols[k + 1], columns[k + 1] + " changes by " + Short(v - p[ch.offset + j - 1]) +
                                                 " since the previous knot, more than the rate limit allows (" +
                                                 Short(c.rate_limit[static_cast<std::size_t>(ch.channel)]) + " " +
                                                 kDisturbanceUnits[ch.channel] + "/s x " + Short(c.knot_dt) + " s = " +
                                                 Short(step) + " " + kDisturbanceUnits[ch.channel] + ")");
      }
    }
  }
  if (line_no - 1 < knots) {
    Fail(csv_path, line_no + 1, 1, "the file ends after " + std::to_string(line_no - 1) +
                                       " knots; expected " + std::to_string(knots) + " (t = " +
                                       Short(c.start) + " .. " + Short(c.horizon) + " s every " +
                                       Short(c.knot_dt) + " s): the witness has another horizon");
  }
  ReadExtras(problem, sidecar, side, &p);
  return p;
}

}  // namespace adversary
}  // namespace auvform
