#pragma once
/// @file
/// Text helpers shared by the report's page, summary and figures.

#include <limits>
#include <string>

namespace auvform {
namespace report {

/// NaN: a figure that was not computed.
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Units of the torque channels τ_u, τ_q, τ_r.
inline constexpr const char* kChannelUnit[3] = {"N", "N·m", "N·m"};

/// x with `digits` significant digits ("%.4g"); "n/a" for NaN, "∞"/"−∞" for infinities.
std::string Num(double x, int digits = 4);

/// The text with & < > " ' replaced by HTML entities.
std::string HtmlEscape(const std::string& text);

/// A duration [s] as "0.42 s", "12.3 s" or "2 min 05 s".
std::string Duration(double seconds);

/// `text` as one shell word (single-quoted unless it is plain).
std::string ShellWord(const std::string& text);

}  // namespace report
}  // namespace auvform
