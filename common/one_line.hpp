#pragma once
/// @file
/// Error messages that stay one line whatever the input they quote contains (a
/// scenario or witness value may hold a newline or other control characters).

#include <cstdio>
#include <string>

namespace auvform {

/// `text` with every control character escaped: \n, \r, else \xHH.
inline std::string OneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (byte < 0x20 || byte == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", byte);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace auvform
