#include "io/csv.hpp"

#include <charconv>
#include <system_error>

namespace af {
namespace {

bool trimmed(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '"';
}

}  // namespace

std::vector<std::string> split_csv_line(std::string_view line) {
  std::vector<std::string> out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    std::string_view f =
        line.substr(start, comma == std::string_view::npos ? comma : comma - start);
    while (!f.empty() && trimmed(f.front())) f.remove_prefix(1);
    while (!f.empty() && trimmed(f.back())) f.remove_suffix(1);
    out.emplace_back(f);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

bool parse_csv_number(std::string_view field, double* v) {
  const char* b = field.data();
  const char* e = b + field.size();
  if (b != e && *b == '+') ++b;  // from_chars refuses a leading '+'
  double x = 0.0;
  auto [p, ec] = std::from_chars(b, e, x);
  if (ec != std::errc() || p != e || b == e) return false;
  *v = x;
  return true;
}

int csv_column(const std::vector<std::string>& header, std::string_view name) {
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return static_cast<int>(c);
  return -1;
}

}  // namespace af
