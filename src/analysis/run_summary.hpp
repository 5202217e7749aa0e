#pragma once
// analysis/ may include core/, io/ and its own headers only.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace af::analysis {

// The numbers and strings of a run's summary.json: top-level keys as they are ("steps",
// "wall_s", "state_hash", ...), those of nested objects under dotted keys ("stop.reason",
// "stop.time_s", "grid.nx", "aerofrac.commit"), so that a nested "time_s" never shadows a
// top-level key. Arrays are skipped.
struct RunSummary {
  std::map<std::string, double, std::less<>> numbers;
  std::map<std::string, std::string, std::less<>> texts;
  std::optional<double> number(std::string_view key) const;
  std::optional<std::string> text(std::string_view key) const;
};

// Parses summary.json's text; nullopt and *error (naming `name`) when it is not a JSON object.
std::optional<RunSummary> parse_summary(std::string_view json, const std::string& name,
                                        std::string* error);

// Reads RUN/summary.json; nullopt and *error naming the file when missing or malformed.
std::optional<RunSummary> read_summary(const std::filesystem::path& run_dir, std::string* error);

}  // namespace af::analysis
