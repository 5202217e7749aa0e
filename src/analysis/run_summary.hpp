#pragma once
// analysis/ may include core/, io/ and its own headers only.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace af::analysis {

// The top-level numbers of a run's summary.json ("steps", "wall_s", "grain_steps_per_s",
// "grains", ...): the keys whose value is a number, outside the nested objects ("stop", "grid",
// "timers_s", ... are left out, so their "time_s" or "nx" never shadow a top-level key).
struct RunSummary {
  std::map<std::string, double, std::less<>> numbers;
  std::optional<double> number(std::string_view key) const;
};

// Parses summary.json's text; nullopt and *error (naming `name`) when it is not a JSON object.
std::optional<RunSummary> parse_summary(std::string_view json, const std::string& name,
                                        std::string* error);

// Reads RUN/summary.json; nullopt and *error naming the file when missing or malformed.
std::optional<RunSummary> read_summary(const std::filesystem::path& run_dir, std::string* error);

}  // namespace af::analysis
