#pragma once
/// @file
/// Helpers the tuning tests share: one-place text replacement in a scenario text.

#include <catch2/catch.hpp>

#include <string>

namespace auvform {
namespace tuning {
namespace fixtures {

/// `text` with the first `from` replaced by `to`; the test fails when `from` is missing.
inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace fixtures
}  // namespace tuning
}  // namespace auvform
