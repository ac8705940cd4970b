#pragma once
/// @file
/// A checked reader over a yaml-cpp node that knows its key path ("vehicles[1].control.kp")
/// and its position in the file, so every scenario error is one line
///   FILE:LINE:COL: key 'vehicles[1].control.kp': value '-3' — expected a positive number (N)
/// (README.md, "Scenario files"). All typed reads go through here.

#include <yaml-cpp/yaml.h>

#include "scenario/scenario_error.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace auvform {

/// An allowed range for a number, and the unit shown in errors.
struct NumberRule {
  double lo{-std::numeric_limits<double>::infinity()};
  double hi{std::numeric_limits<double>::infinity()};
  bool lo_open{false};
  bool hi_open{false};
  std::string unit;  ///< e.g. "N", "m/s", "-" for dimensionless; empty: not shown

  bool Accepts(double v) const;
  /// "a positive number (N)", "a number >= 0 (s)", "a number in (0, 1.5708) (rad)".
  std::string Expected() const;
};
/// The shortest decimal that parses back to exactly x, written without an exponent for
/// magnitudes in [1e-4, 1e16) ("100", "204.25", "0.95"; "1e-07" below), for messages.
std::string PlainDecimal(double x);

NumberRule AnyNumber(const std::string& unit);
NumberRule Positive(const std::string& unit);
NumberRule NonNegative(const std::string& unit);

/// Parses YAML `text`; a syntax error is a ScenarioError "NAME:LINE:COL: YAML syntax error: …".
YAML::Node LoadYamlText(const std::string& text, const std::string& display_name);

class NodeReader {
 public:
  /// The document root of `file_name` (as it should appear in errors).
  static NodeReader Root(const YAML::Node& root, const std::string& file_name);

  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }
  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }

  /// The value under `key`, if present (this node must be a mapping).
  std::optional<NodeReader> Find(const std::string& key) const;
  /// The value under `key`; missing → ScenarioError "missing required key ... — expected".
  NodeReader Get(const std::string& key, const std::string& expected) const;
  /// Rejects keys not in `allowed` (listing them) and duplicated keys.
  void CheckKeys(const std::vector<std::string>& allowed) const;

  /// Elements of a sequence (this node must be a sequence).
  std::vector<NodeReader> Items(const std::string& expected) const;

  double Number(const NumberRule& rule) const;
  std::uint64_t Unsigned(const std::string& expected = "an integer >= 0") const;
  std::int64_t Integer(std::int64_t lo, std::int64_t hi, const std::string& expected) const;
  bool Bool() const;
  std::string String(const std::string& expected = "a string") const;
  std::string Choice(const std::vector<std::string>& options) const;
  /// A 3-vector, or (when allow_scalar) one number used for all three components.
  Eigen::Vector3d Vector3(const NumberRule& rule, bool allow_scalar) const;
  /// A list of numbers of exactly `size` entries (0: any length ≥ min_size).
  std::vector<double> Numbers(const NumberRule& rule, std::size_t size,
                              std::size_t min_size = 0) const;

  /// True for a plain (unquoted) scalar equal to `word`.
  bool IsWord(const std::string& word) const;
  /// Value error at this node: "key 'P': value 'V' — expected E".
  [[noreturn]] void Fail(const std::string& expected) const;
  /// Error at this node's key: "key 'P': MESSAGE".
  [[noreturn]] void FailKey(const std::string& message) const;

 private:
  NodeReader(YAML::Node node, std::string path, YAML::Mark key_mark,
             std::shared_ptr<const std::string> file);
  NodeReader Child(const YAML::Node& value, const std::string& path, const YAML::Mark& key) const;
  std::string Where(const YAML::Mark& mark) const;
  std::string ValueText() const;
  void RequireScalar(const std::string& expected) const;

  YAML::Node node_;
  std::string path_;
  YAML::Mark key_mark_;
  std::shared_ptr<const std::string> file_;
};

}  // namespace auvform
