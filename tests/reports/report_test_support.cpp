#include "report_test_support.hpp"

#include <algorithm>
#include <cstdlib>

namespace auvform::report_test {
namespace {

std::string DecodeEntities(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const std::size_t end = s.find(';', i);
    if (end == std::string::npos) {
      out += s[i];
      continue;
    }
    const std::string name = s.substr(i + 1, end - i - 1);
    if (name == "amp") out += '&';
    else if (name == "lt") out += '<';
    else if (name == "gt") out += '>';
    else if (name == "quot") out += '"';
    else if (name == "apos") out += '\'';
    else if (!name.empty() && name[0] == '#') {
      const unsigned long code = name[1] == 'x' ? std::stoul(name.substr(2), nullptr, 16) : std::stoul(name.substr(1));
      if (code < 0x80) {
        out += static_cast<char>(code);
      } else if (code < 0x800) {
        out += static_cast<char>(0xC0 | (code >> 6));
        out += static_cast<char>(0x80 | (code & 0x3F));
      } else {
        out += static_cast<char>(0xE0 | (code >> 12));
        out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (code & 0x3F));
      }
    } else {
      out += s.substr(i, end - i + 1);
    }
    i = end;
  }
  return out;
}

std::string Attribute(const std::string& tag_text, const std::string& name) {
  const std::regex re(name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(tag_text, m, re) ? m[1].str() : std::string();
}

std::string ChromiumProgram() {
  const char* env = std::getenv("AUVFORM_CHROMIUM");
  return env != nullptr && *env != '\0' ? env : "chromium";
}

std::string ChromiumCommand(const std::string& profile) {
  return "timeout 180 " + ChromiumProgram() +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking "
         "--disable-component-update --disable-sync --hide-scrollbars --user-data-dir='" + profile + "'";
}

}  // namespace

std::string Collapse(const std::string& text) {
  std::string out;
  bool space = false;
  for (const char c : text) {
    if (c == ' ' || c == '\n' || c == '\t' || c == '\r') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += c;
  }
  return out;
}

std::vector<std::string> SvgTexts(const std::string& svg) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while ((pos = svg.find("<text", pos)) != std::string::npos) {
    const std::size_t end = svg.find("</text>", pos);
    if (end == std::string::npos) break;
    std::string inner = svg.substr(svg.find('>', pos) + 1, end - svg.find('>', pos) - 1);
    inner = std::regex_replace(inner, std::regex("<[^>]*>"), "");
    out.push_back(Collapse(DecodeEntities(inner)));
    pos = end + 7;
  }
  return out;
}

std::vector<std::string> Attributes(const std::string& html, const std::string& tag, const std::string& name) {
  std::vector<std::string> out;
  const std::regex re("<" + tag + "\\b[^>]*>");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator(); ++it) {
    const std::string value = Attribute(it->str(), name);
    if (!value.empty()) out.push_back(value);
  }
  return out;
}

PageLoad LoadPage(const std::string& html, const std::string& screenshot) {
  PageLoad page;
  TempDir profile;
  const std::string url = "file://" + fs::absolute(html).string();
  const CommandResult dump = RunShell(ChromiumCommand(profile.path()) + " --enable-logging=stderr --v=0 "
                                      "--window-size=1280,1000 --dump-dom '" + url + "'");
  page.log = dump.err;
  const std::size_t open = dump.out.find("<html");
  if (dump.exit_code != 0 || open == std::string::npos) return page;
  page.ran = true;
  const std::string root = dump.out.substr(open, dump.out.find('>', open) - open);
  page.load_check_done = Attribute(root, "data-load-check") == "done";
  const std::string images = Attribute(root, "data-images");
  page.images = images.empty() ? -1 : std::stoi(images);
  page.broken_images = Attribute(root, "data-broken-images");
  page.page_errors = DecodeEntities(Attribute(root, "data-errors"));
  const std::string height = Attribute(root, "data-height");
  page.height = height.empty() ? 0 : std::stoi(height);
  std::istringstream log(dump.err);
  for (std::string line; std::getline(log, line);) {
    if (line.find(":CONSOLE") != std::string::npos) page.console.push_back(line);
  }
  if (!screenshot.empty() && page.height > 0) {
    // Chromium's bitmap is limited to about 16k pixels: scale the whole page into it.
    const double scale = std::min(1.0, 15000.0 / page.height);
    TempDir shot_profile;
    const CommandResult shot = RunShell(ChromiumCommand(shot_profile.path()) + " --force-device-scale-factor=" +
                                        std::to_string(scale) + " --window-size=1280," + std::to_string(page.height) +
                                        " --screenshot='" + screenshot + "' '" + url + "'");
    page.log += shot.err;
  }
  return page;
}

}  // namespace auvform::report_test
