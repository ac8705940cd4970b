#pragma once
/// @file
/// gnuplot as a subprocess: every figure of the report is a generated script plus
/// data files, run by the Debian gnuplot (package gnuplot-nox) with the SVG terminal.

#include <stdexcept>
#include <string>

namespace auvform {
namespace report {

/// gnuplot is missing, or a script failed; what() is one line, with gnuplot's message.
class GnuplotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The program run: $AUVFORM_GNUPLOT if set (tests point it at a missing program), else
/// "gnuplot" from PATH.
std::string GnuplotProgram();

/// "gnuplot 5.4 patchlevel 4". Throws GnuplotError (naming the Debian package) when
/// gnuplot cannot be started.
std::string GnuplotVersion();

/// Runs `gnuplot SCRIPT` with `dir` as working directory. Throws GnuplotError when gnuplot
/// is missing, exits non-zero, is killed, or writes anything to stderr (gnuplot reports
/// unreadable or empty data as a warning with exit status 0; a figure drawn past such a
/// warning would mislead, so it is an error here).
void RunGnuplot(const std::string& dir, const std::string& script);

/// `plain` as the body of a gnuplot single-quoted string in enhanced-text mode: the
/// enhanced-text operators _ ^ { } @ & ~ and the backslash are escaped, ' is doubled.
std::string EnhancedLiteral(const std::string& plain);

/// The text a reader sees for an enhanced-text string (what the SVG's <text> elements
/// hold): the unescaped operators _ ^ { } removed, "\x" turned into "x".
std::string PlainText(const std::string& enhanced);

}  // namespace report
}  // namespace auvform
