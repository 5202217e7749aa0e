#include "analysis/run_summary.hpp"

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

namespace af::analysis {

namespace {

// Numbers and strings of an object, nested objects' under "outer.inner"; arrays, booleans and
// nulls are not kept.
void flatten(const nlohmann::json& object, const std::string& prefix, RunSummary& s) {
  for (const auto& [key, v] : object.items()) {
    const std::string full = prefix.empty() ? key : prefix + "." + key;
    if (v.is_object())
      flatten(v, full, s);
    else if (v.is_number())
      s.numbers[full] = v.get<double>();
    else if (v.is_string())
      s.texts[full] = v.get<std::string>();
  }
}

}  // namespace

std::optional<double> RunSummary::number(std::string_view key) const {
  auto it = numbers.find(key);
  if (it == numbers.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> RunSummary::text(std::string_view key) const {
  auto it = texts.find(key);
  if (it == texts.end()) return std::nullopt;
  return it->second;
}

std::optional<RunSummary> parse_summary(std::string_view json, const std::string& name,
                                        std::string* error) {
  // nlohmann-json reads it (no exceptions: a bad text comes back discarded).
  const nlohmann::json j = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    if (error) *error = name + ": not a JSON object (malformed or cut short)";
    return std::nullopt;
  }
  RunSummary s;
  flatten(j, "", s);
  return s;
}

std::optional<RunSummary> read_summary(const std::filesystem::path& run_dir, std::string* error) {
  const std::filesystem::path p = run_dir / "summary.json";
  std::ifstream f(p, std::ios::binary);
  if (!f) {
    if (error) *error = p.string() + ": cannot open";
    return std::nullopt;
  }
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return parse_summary(text, p.string(), error);
}

}  // namespace af::analysis
