#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/hash.hpp"
#include "io/atomic_file.hpp"

namespace af {
namespace {

constexpr std::uint32_t kEndianMarker = 0x01020304u;
constexpr std::size_t kHeaderHashedBytes = 80;

template <class T>
void put_at(std::string& s, std::size_t at, T v) {
  std::memcpy(s.data() + at, &v, sizeof v);
}
template <class T>
T get_at(std::string_view s, std::size_t at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof v);
  return v;
}

std::uint64_t fnv(std::string_view s) {
  Hasher h;
  h.add_bytes(s.data(), s.size());
  return h.value();
}

std::string hex(std::uint64_t v) {
  return Hasher::to_hex(v);
}

}  // namespace

std::string checkpoint_bytes(CheckpointHeader h, std::string_view payload) {
  std::string out(kCheckpointHeaderSize, '\0');
  std::memcpy(out.data(), kCheckpointMagic, 8);
  put_at<std::uint32_t>(out, 8, h.version);
  put_at<std::uint32_t>(out, 12, kEndianMarker);
  put_at<std::uint64_t>(out, 16, kCheckpointHeaderSize);
  put_at<std::uint64_t>(out, 24, payload.size());
  put_at<std::uint64_t>(out, 32, fnv(payload));
  put_at<std::uint64_t>(out, 40, h.scene_hash);
  put_at<std::int64_t>(out, 48, h.step);
  put_at<double>(out, 56, h.time);
  put_at<std::uint64_t>(out, 64, h.state_hash);
  put_at<std::uint32_t>(out, 72, h.finished ? 1u : 0u);
  put_at<std::uint32_t>(out, 76, 0u);
  put_at<std::uint64_t>(out, 80, fnv(std::string_view(out).substr(0, kHeaderHashedBytes)));
  out.append(payload);
  return out;
}

void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                      std::string_view payload) {
  write_file_atomic(path, checkpoint_bytes(header, payload), /*sync=*/true);
}

CheckpointHeader parse_checkpoint(std::string_view b, const std::string& name) {
  auto bad = [&](const std::string& why) -> CheckpointError {
    return CheckpointError(name + ": " + why);
  };
  if (b.size() < 8 || std::memcmp(b.data(), kCheckpointMagic, 8) != 0)
    throw bad("not an aerofrac checkpoint (no checkpoint magic at the start of the file)");
  if (b.size() < kCheckpointHeaderSize)
    throw bad("truncated: " + std::to_string(b.size()) + " bytes, shorter than the " +
              std::to_string(kCheckpointHeaderSize) + "-byte header");
  CheckpointHeader h;
  h.version = get_at<std::uint32_t>(b, 8);
  if (h.version < kOldestCheckpointVersion || h.version > kCheckpointVersion)
    throw bad("checkpoint format version " + std::to_string(h.version) +
              ", this aerofrac reads versions " + std::to_string(kOldestCheckpointVersion) +
              " to " + std::to_string(kCheckpointVersion) + " only (" +
              (h.version < kCheckpointVersion ? "written by an older" : "written by a newer") +
              " aerofrac: resume it with that version)");
  if (get_at<std::uint32_t>(b, 12) != kEndianMarker)
    throw bad("written on a machine of another byte order");
  if (get_at<std::uint64_t>(b, 80) != fnv(b.substr(0, kHeaderHashedBytes)))
    throw bad("corrupt: the header checksum does not match");
  if (get_at<std::uint64_t>(b, 16) != kCheckpointHeaderSize)
    throw bad("corrupt: unexpected header size");
  h.payload_size = get_at<std::uint64_t>(b, 24);
  h.payload_hash = get_at<std::uint64_t>(b, 32);
  h.scene_hash = get_at<std::uint64_t>(b, 40);
  h.step = get_at<std::int64_t>(b, 48);
  h.time = get_at<double>(b, 56);
  h.state_hash = get_at<std::uint64_t>(b, 64);
  h.finished = (get_at<std::uint32_t>(b, 72) & 1u) != 0;
  const std::uint64_t have = b.size() - kCheckpointHeaderSize;
  if (have < h.payload_size)
    throw bad("truncated: the payload has " + std::to_string(have) + " of its " +
              std::to_string(h.payload_size) + " bytes");
  if (have > h.payload_size)
    throw bad("corrupt: " + std::to_string(have - h.payload_size) +
              " bytes after the end of the payload");
  const std::uint64_t sum = fnv(b.substr(kCheckpointHeaderSize));
  if (sum != h.payload_hash)
    throw bad("corrupt: payload checksum " + hex(sum) + ", the header says " + hex(h.payload_hash));
  return h;
}

LoadedCheckpoint read_checkpoint(const std::filesystem::path& path) {
  LoadedCheckpoint out;
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused below); O_NOFOLLOW: a
  // checkpoint is a regular file aerofrac wrote, never a link (a resume could not replace it).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ELOOP)
      throw CheckpointError(path.string() +
                            ": is a symbolic link, not a regular file; aerofrac reads only the "
                            "checkpoint file it wrote");
    throw CheckpointError(path.string() + ": cannot open the checkpoint: " + std::strerror(err));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw CheckpointError(path.string() + ": cannot inspect the checkpoint: " + std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw CheckpointError(path.string() + ": is " + file_kind_of(st.st_mode) +
                          ", not a regular file; aerofrac reads only the checkpoint file it wrote");
  }
  out.bytes.resize(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  while (done < out.bytes.size()) {
    const ssize_t r = ::read(fd, out.bytes.data() + done, out.bytes.size() - done);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      const int err = errno;
      ::close(fd);
      throw CheckpointError(path.string() + ": read failed: " + std::strerror(err));
    }
    if (r == 0) break;
    done += static_cast<std::size_t>(r);
  }
  ::close(fd);
  out.bytes.resize(done);
  out.header = parse_checkpoint(out.bytes, path.string());
  return out;
}

}  // namespace af
