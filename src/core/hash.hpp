#pragma once
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>

namespace af {

// FNV-1a over raw bytes: the state hash compares runs bit for bit, so it hashes the exact
// IEEE-754 representation of every value, in a fixed order.
class Hasher {
 public:
  void add_bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ULL;
    }
  }
  void add(std::span<const double> v) { add_bytes(v.data(), v.size_bytes()); }
  void add(double v) { add_bytes(&v, sizeof v); }
  void add(std::uint64_t v) { add_bytes(&v, sizeof v); }
  std::uint64_t value() const { return h_; }
  std::string hex() const { return to_hex(h_); }
  static std::string to_hex(std::uint64_t v) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
    return buf;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace af
