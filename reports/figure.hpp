#pragma once
/// @file
/// One figure of the report: a gnuplot script and its data files, drawn to an
/// SVG beside them, so `cd figures && gnuplot ID.gp` redraws it from the kept data.

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace auvform {
namespace report {

struct Figure {
  std::string id;       ///< file stem: ID.svg, ID.gp, ID-*.dat
  std::string title;    ///< enhanced-text title drawn on the figure (and the SVG <title>)
  /// Enhanced-text axis labels as drawn, each with its unit in brackets ("t [s]").
  std::vector<std::string> axis_labels;
  std::string caption;  ///< HTML: what a reader sees and how to read it
  std::string source;   ///< HTML: the data it is drawn from
  int width{900};       ///< [px]
  int height{560};      ///< [px]
  std::string script;   ///< gnuplot commands after the terminal preamble
  std::vector<std::pair<std::string, std::string>> data_files;  ///< name, content
};

/// Writes the data files and ID.gp into `dir`, runs gnuplot there (reports/gnuplot.hpp),
/// and replaces gnuplot's generic SVG <title> with the figure's. Throws GnuplotError or
/// std::runtime_error (I/O).
void RenderFigure(const Figure& figure, const std::string& dir);

/// The manifest entry of a figure: id, file, title, axis labels (both as plain text).
nlohmann::json FigureManifestEntry(const Figure& figure);

/// `'text'` for a gnuplot script, with the text escaped for enhanced mode.
std::string Quoted(const std::string& plain);
/// `'text'` for text already in enhanced-text markup (τ_{c,u}); only ' is doubled. Plain
/// parts inside it (vehicle names) must have gone through EnhancedLiteral.
std::string Enh(const std::string& enhanced);
/// A double-quoted gnuplot string of several lines of enhanced-text markup, joined by
/// newlines.
std::string QuotedLines(const std::vector<std::string>& lines);

/// Numbers in the shortest round-trip form, one row per line, columns separated by a
/// space; `header` becomes a leading "# ..." comment line.
class DataWriter {
 public:
  explicit DataWriter(const std::string& header);
  DataWriter& Row(std::initializer_list<double> values);
  DataWriter& Row(const std::vector<double>& values);
  /// An empty line (gnuplot: a break in a line, a new scan line for pm3d).
  DataWriter& Break();
  /// Two empty lines (gnuplot: a new data block, addressed with `index`).
  DataWriter& Block();
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

}  // namespace report
}  // namespace auvform
