#include "analysis/run_summary.hpp"

#include <cctype>
#include <charconv>
#include <fstream>
#include <iterator>

namespace af::analysis {

namespace {

// A small reader of the JSON the run loop writes: objects, arrays, strings, numbers, literals.
class Scanner {
 public:
  explicit Scanner(std::string_view s) : s_(s) {}
  // top: record this object's numbers and strings, nested objects' under "outer.inner" keys.
  bool object(RunSummary* top, const std::string& prefix = "");

 private:
  void space() {
    while (at_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[at_]))) ++at_;
  }
  bool eat(char c) {
    space();
    if (at_ < s_.size() && s_[at_] == c) return ++at_, true;
    return false;
  }
  bool string(std::string* out);
  bool value(double* number, bool* is_number, RunSummary* top = nullptr,
             const std::string& key = "");
  bool array();

  std::string_view s_;
  std::size_t at_ = 0;
};

bool Scanner::string(std::string* out) {
  if (!eat('"')) return false;
  for (; at_ < s_.size(); ++at_) {
    const char c = s_[at_];
    if (c == '"') return ++at_, true;
    if (c == '\\') ++at_;  // the escaped character is kept as it is: keys here have none
    if (out && at_ < s_.size()) out->push_back(s_[at_]);
  }
  return false;
}

bool Scanner::array() {
  if (eat(']')) return true;
  do {
    double v;
    bool n;
    if (!value(&v, &n)) return false;
  } while (eat(','));
  return eat(']');
}

bool Scanner::value(double* number, bool* is_number, RunSummary* top, const std::string& key) {
  *is_number = false;
  space();
  if (at_ >= s_.size()) return false;
  const char c = s_[at_];
  if (c == '{') return ++at_, object(top, key);
  if (c == '[') return ++at_, array();
  if (c == '"') {
    std::string text;
    if (!string(&text)) return false;
    if (top) top->texts[key] = std::move(text);
    return true;
  }
  for (std::string_view lit : {"true", "false", "null"})
    if (s_.substr(at_, lit.size()) == lit) return at_ += lit.size(), true;
  const char* b = s_.data() + at_;
  auto [p, ec] = std::from_chars(b, s_.data() + s_.size(), *number);
  if (ec != std::errc()) return false;
  at_ += static_cast<std::size_t>(p - b);
  *is_number = true;
  return true;
}

bool Scanner::object(RunSummary* top, const std::string& prefix) {
  if (eat('}')) return true;
  do {
    std::string key;
    if (!string(&key) || !eat(':')) return false;
    const std::string full = prefix.empty() ? key : prefix + "." + key;
    double v;
    bool is_number;
    if (!value(&v, &is_number, top, full)) return false;
    if (top && is_number) top->numbers[full] = v;
  } while (eat(','));
  return eat('}');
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
  RunSummary s;
  const std::size_t b = json.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos || json[b] != '{' || !Scanner(json.substr(b + 1)).object(&s)) {
    if (error) *error = name + ": not a JSON object (malformed or cut short)";
    return std::nullopt;
  }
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
