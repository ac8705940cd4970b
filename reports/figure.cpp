#include "reports/figure.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "reports/gnuplot.hpp"

namespace auvform {
namespace report {
namespace {

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("gnuplot did not write '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Preamble(const Figure& f) {
  return "# " + PlainText(f.title) + "\n# Redraw: gnuplot " + f.id + ".gp (in this folder)\n" +
         "set terminal svg enhanced size " + std::to_string(f.width) + "," +
         std::to_string(f.height) +
         " font 'DejaVu Sans,12' background rgb 'white'\n"
         "set encoding utf8\n"
         "set output '" + f.id + ".svg'\n"
         "set datafile commentschars '#'\n";
}

void AppendNumber(double v, std::string* out) {
  if (!std::isfinite(v)) {
    *out += "NaN";  // gnuplot skips the point
    return;
  }
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, res.ptr);
}

}  // namespace

void RenderFigure(const Figure& f, const std::string& dir) {
  for (const auto& [name, content] : f.data_files) WriteFileAtomic(dir + "/" + name, content);
  WriteFileAtomic(dir + "/" + f.id + ".gp", Preamble(f) + f.script + "\nunset output\n");
  RunGnuplot(dir, f.id + ".gp");
  const std::string svg_path = dir + "/" + f.id + ".svg";
  std::string svg = ReadFile(svg_path);
  const std::string generic = "<title>Gnuplot</title>";
  const auto pos = svg.find(generic);
  if (pos == std::string::npos) {
    throw std::runtime_error("'" + svg_path + "' is not an SVG written by gnuplot");
  }
  svg.replace(pos, generic.size(), "<title>" + XmlEscape(PlainText(f.title)) + "</title>");
  WriteFileAtomic(svg_path, svg);
}

nlohmann::json FigureManifestEntry(const Figure& f) {
  nlohmann::json axes = nlohmann::json::array();
  for (const auto& a : f.axis_labels) axes.push_back(PlainText(a));
  nlohmann::json data = nlohmann::json::array();
  for (const auto& d : f.data_files) data.push_back(d.first);
  return {{"id", f.id}, {"file", f.id + ".svg"}, {"script", f.id + ".gp"}, {"data", data},
          {"title", PlainText(f.title)}, {"axes", axes}};
}

std::string Quoted(const std::string& plain) { return "'" + EnhancedLiteral(plain) + "'"; }

std::string Enh(const std::string& enhanced) {
  std::string out = "'";
  for (const char c : enhanced) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string QuotedLines(const std::vector<std::string>& lines) {
  std::string out = "\"";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i > 0) out += "\\n";
    for (const char c : lines[i]) {
      if (c == '\\' || c == '"') out += '\\';
      out += c;
    }
  }
  return out + "\"";
}

DataWriter::DataWriter(const std::string& header) { text_ = "# " + header + "\n"; }

DataWriter& DataWriter::Row(std::initializer_list<double> values) {
  return Row(std::vector<double>(values));
}

DataWriter& DataWriter::Row(const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text_ += ' ';
    AppendNumber(values[i], &text_);
  }
  text_ += '\n';
  return *this;
}

DataWriter& DataWriter::Break() {
  text_ += '\n';
  return *this;
}

DataWriter& DataWriter::Block() {
  text_ += "\n\n";
  return *this;
}

}  // namespace report
}  // namespace auvform
