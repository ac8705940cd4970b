#pragma once
/// @file
/// Text helpers shared by the report's page, summary and figures.

#include <string>

namespace auvform {
namespace report {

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
