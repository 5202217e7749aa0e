#pragma once
// The JSON files aerofrac writes (summary.json, figures.json, sweep plans, bench lines) are
// built as nlohmann::ordered_json objects (keys in the order they are set) and written by
// nlohmann-json: quotes, backslashes and control characters escaped, UTF-8 kept as it is,
// invalid UTF-8 replaced (U+FFFD) instead of written out, and a number that is not finite
// (NaN, an infinity: JSON has neither) written as null.
#include <nlohmann/json.hpp>
#include <string>

namespace af {

// A file's text: indented by 2, "\n"-terminated.
inline std::string json_file_text(const nlohmann::ordered_json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// One line (JSON Lines, a bench result), without the "\n".
inline std::string json_line(const nlohmann::ordered_json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace af
