#pragma once
/// @file
/// The error of a bad scenario file, without the YAML reader behind it (so that code that
/// only catches or reports it does not parse yaml-cpp).

#include <stdexcept>
#include <string>

namespace auvform {

/// A bad scenario: what() is one line starting with "FILE:LINE:COL: ". Control characters
/// of echoed keys and values are escaped ("\n", "\x01"), so a multi-line YAML value cannot
/// break the line (tests/reliability/corpus/scenario/multiline-value.yaml).
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(const std::string& message);
};

/// A number as shown in messages (6 significant digits).
std::string FormatNumber(double v);

}  // namespace auvform
