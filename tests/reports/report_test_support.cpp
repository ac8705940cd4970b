#include "report_test_support.hpp"

#include <linux/capability.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>

namespace auvform::report_test {
namespace {

// ---- the capabilities that override file permissions -----------------------------------

constexpr int kFileOverrides[] = {CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER};
using CapData = __user_cap_data_struct[_LINUX_CAPABILITY_U32S_3];

bool GetCaps(CapData& d) {
  __user_cap_header_struct h{_LINUX_CAPABILITY_VERSION_3, 0};
  return ::syscall(SYS_capget, &h, d) == 0;
}

bool SetCaps(CapData& d) {
  __user_cap_header_struct h{_LINUX_CAPABILITY_VERSION_3, 0};
  return ::syscall(SYS_capset, &h, d) == 0;
}

void ClearOverrides(__u32 __user_cap_data_struct::*set, CapData& d) {
  for (const int cap : kFileOverrides) d[cap / 32].*set &= ~(1u << (cap % 32));
}

bool HoldsOverride(__u32 __user_cap_data_struct::*set, const CapData& d) {
  for (const int cap : kFileOverrides) {
    if ((d[cap / 32].*set >> (cap % 32)) & 1u) return true;
  }
  return false;
}

/// In the child of RunShellWithoutFileOverride: drops the overrides from every set.
bool DropOverridesForGood() {
  for (const int cap : kFileOverrides) {
    if (::prctl(PR_CAPBSET_READ, cap) == 1 && ::prctl(PR_CAPBSET_DROP, cap) != 0) {
      if (::geteuid() == 0) return false;  // root would regain them at exec
    }
  }
  CapData d{};
  if (!GetCaps(d)) return false;
  ClearOverrides(&__user_cap_data_struct::effective, d);
  ClearOverrides(&__user_cap_data_struct::permitted, d);
  ClearOverrides(&__user_cap_data_struct::inheritable, d);
  return SetCaps(d) && GetCaps(d) && !HoldsOverride(&__user_cap_data_struct::permitted, d);
}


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

WithoutFileOverride::WithoutFileOverride() {
  CapData d{};
  if (!GetCaps(d)) throw std::runtime_error("capget failed");
  for (int i = 0; i < _LINUX_CAPABILITY_U32S_3; ++i) saved_effective_[i] = d[i].effective;
  ClearOverrides(&__user_cap_data_struct::effective, d);
  if (!SetCaps(d) || !GetCaps(d) || HoldsOverride(&__user_cap_data_struct::effective, d)) {
    throw std::runtime_error("cannot lower CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER");
  }
}

WithoutFileOverride::~WithoutFileOverride() {
  CapData d{};
  if (!GetCaps(d)) return;
  for (int i = 0; i < _LINUX_CAPABILITY_U32S_3; ++i) d[i].effective = saved_effective_[i];
  SetCaps(d);
}

CommandResult RunShellWithoutFileOverride(const std::string& command) {
  constexpr int kCannotDrop = 125;
  TempDir scratch;
  const std::string out = scratch / "stdout", err = scratch / "stderr";
  const std::string line = command + " >'" + out + "' 2>'" + err + "'";
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (!DropOverridesForGood()) ::_exit(kCannotDrop);
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("waitpid failed");
  }
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (r.exit_code == kCannotDrop) {
    throw std::runtime_error("cannot drop CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER");
  }
  r.out = ReadText(out);
  r.err = ReadText(err);
  return r;
}

}  // namespace auvform::report_test
