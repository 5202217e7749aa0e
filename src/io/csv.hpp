#pragma once
// The one reader of the comma-separated files aerofrac reads back (metrics.csv by the analysis,
// the tradeoff, the montage and the bench): fields split at commas, spaces and double quotes
// trimmed at both ends, and numbers read strictly: the whole field must be a number (a leading
// '+', "nan" and "inf" included), so a bad number is an error, never a silent 0.
#include <string>
#include <string_view>
#include <vector>

namespace af {

std::vector<std::string> split_csv_line(std::string_view line);

// The field as a double; false (and *v untouched) unless the whole field is one.
bool parse_csv_number(std::string_view field, double* v);

// The index of `name` in a header row's fields; -1 when absent.
int csv_column(const std::vector<std::string>& header, std::string_view name);

}  // namespace af
