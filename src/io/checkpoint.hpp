#pragma once
// io/ may include core/ only. The checkpoint container: a fixed header (magic, format version,
// sizes, checksums, what the checkpoint is of) and an opaque payload that the run loop fills
// with the simulation and run-loop state through ByteWriter and reads back through ByteReader.
//
// File layout (little-endian as written by this machine; the endian marker refuses others):
//   offset  size  field
//        0     8  magic "\x89" "AFCKPT\n"
//        8     4  format version (kCheckpointVersion)
//       12     4  endian marker 0x01020304
//       16     8  header size in bytes (kCheckpointHeaderSize)
//       24     8  payload size in bytes
//       32     8  FNV-1a 64 of the payload
//       40     8  scene hash (the resolved scene without the keys a resume may change)
//       48     8  step (int64)
//       56     8  simulated time (float64, s)
//       64     8  state_hash of the grains at that step
//       72     4  flags (bit 0: the run had reached run.end_time)
//       76     4  reserved, 0
//       80     8  FNV-1a 64 of bytes 0..79 (the header itself)
//       88     .  payload
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>
#include "core/error.hpp"

namespace af {

// A checkpoint that cannot be used: missing, truncated, corrupt, foreign or of another format
// version. The message names the file and what is wrong with it.
class CheckpointError : public Error {
 public:
  explicit CheckpointError(const std::string& what) : Error(what, ExitCode::bad_input) {}
};

// 2: the run loop's state also records --dump-fields (a resume keeps writing the fields) and the
//    simulation the step its gas window ends at.
// 3: the run loop's state also records run.stop_after_tip_stall's reference (Y_t at its last
//    growth, and when).
// 4: the payload also records the run's start (its packing report and the rho_s statistics of
//    its first deposit, section STRT), so that a resume restores without building the packing.
//    Version 3 is still read: its resume builds the packing as before.
inline constexpr std::uint32_t kCheckpointVersion = 4;
inline constexpr std::uint32_t kOldestCheckpointVersion = 3;
inline constexpr std::size_t kCheckpointHeaderSize = 88;
inline constexpr char kCheckpointMagic[9] =
    "\x89"
    "AFCKPT\n";

struct CheckpointHeader {
  std::uint32_t version = kCheckpointVersion;
  std::uint64_t payload_size = 0;
  std::uint64_t payload_hash = 0;
  std::uint64_t scene_hash = 0;
  std::int64_t step = 0;
  double time = 0.0;
  std::uint64_t state_hash = 0;
  bool finished = false;
};

// Appends raw values and length-prefixed arrays.
class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s.data(), s.size());
  }
  // A four-letter section tag: a payload read out of step fails at the next tag.
  void tag(const char (&t)[5]) { bytes_.append(t, 4); }
  const std::string& bytes() const { return bytes_; }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what ByteWriter wrote; every read is bounds-checked and throws CheckpointError with
// `what` (the file name) in the message.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string what) : b_(bytes), what_(std::move(what)) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    need(sizeof v);
    std::memcpy(&v, b_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  template <class T>
  std::vector<T> get_vector(std::uint64_t max_count = UINT64_MAX) {
    const auto n = get<std::uint64_t>();
    if (n > max_count || n > (b_.size() - at_) / sizeof(T))
      fail("array of " + std::to_string(n) + " elements does not fit");
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), b_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > b_.size() - at_) fail("string of " + std::to_string(n) + " bytes does not fit");
    std::string s(b_.substr(at_, n));
    at_ += n;
    return s;
  }
  void expect_tag(const char (&t)[5]) {
    need(4);
    if (std::memcmp(b_.data() + at_, t, 4) != 0)
      fail(std::string("section '") + t + "' expected at byte " + std::to_string(at_));
    at_ += 4;
  }
  bool at_end() const { return at_ == b_.size(); }
  [[noreturn]] void fail(const std::string& why) const {
    throw CheckpointError(what_ + ": inconsistent checkpoint payload: " + why);
  }

 private:
  void need(std::size_t n) const {
    if (b_.size() - at_ < n) fail("ends early (truncated payload)");
  }
  std::string_view b_;
  std::string what_;
  std::size_t at_ = 0;
};

// Header + payload as one byte string.
std::string checkpoint_bytes(CheckpointHeader header, std::string_view payload);

// Writes the checkpoint durably: RUN/checkpoint.bin.tmp, fsync, rename, fsync of the folder. A
// failure leaves the previous checkpoint as it was and throws IoError.
void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                      std::string_view payload);

// Parses and verifies a checkpoint's bytes (magic, version, endianness, sizes, both checksums);
// throws CheckpointError naming `name`. The payload is bytes.substr(kCheckpointHeaderSize).
CheckpointHeader parse_checkpoint(std::string_view bytes, const std::string& name);

// Reads the file and parses it; throws CheckpointError (also for a missing or unreadable file).
struct LoadedCheckpoint {
  CheckpointHeader header;
  std::string bytes;  // the whole file
  std::string_view payload() const { return std::string_view(bytes).substr(kCheckpointHeaderSize); }
};
LoadedCheckpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace af
