#pragma once
// JSON string literals for the files aerofrac writes (summary.json, figures.json, sweep plans):
// quotes, backslashes and control characters escaped, everything else as it is (UTF-8 passes).
#include <cstdio>
#include <string>
#include <string_view>

namespace af {

inline std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char u[8];
          std::snprintf(u, sizeof u, "\\u%04x", static_cast<int>(c));
          out += u;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace af
