#pragma once
// JSON string literals for the files aerofrac writes (summary.json, figures.json, sweep plans),
// escaped by nlohmann-json: quotes, backslashes and control characters escaped, UTF-8 kept
// as it is, invalid UTF-8 replaced (U+FFFD) instead of written out.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace af {

inline std::string json_string(std::string_view s) {
  return nlohmann::json(std::string(s))
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace af
