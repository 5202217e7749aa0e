// The checkpoint container: every corrupt, truncated, foreign or version-mismatched file is
// refused with its own message; writes are atomic and a failed one leaves the old file.
#include <gtest/gtest.h>

#include <cmath>

#include "cli_util.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "scene/scene_parser.hpp"

namespace af::test {
namespace {

CheckpointHeader sample_header() {
  CheckpointHeader h;
  h.scene_hash = 0x1234567890abcdefULL;
  h.step = 4242;
  h.time = 2.5e-4;
  h.state_hash = 0xfeedfacecafebeefULL;
  h.finished = true;
  return h;
}

std::string sample_payload() {
  ByteWriter w;
  w.tag("TEST");
  w.put<std::int64_t>(-7);
  w.put_vector(std::vector<double>{1.0, -0.0, 3.5e-300});
  w.put_string("metrics\n");
  w.tag("END.");
  return w.bytes();
}

std::string error_of(const std::string& bytes) {
  try {
    parse_checkpoint(bytes, "ck.bin");
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckpointFormat, RoundTrip) {
  const std::string bytes = checkpoint_bytes(sample_header(), sample_payload());
  EXPECT_EQ(bytes.size(), kCheckpointHeaderSize + sample_payload().size());
  EXPECT_EQ(bytes.substr(0, 8), std::string(kCheckpointMagic, 8));
  const CheckpointHeader h = parse_checkpoint(bytes, "ck.bin");
  EXPECT_EQ(h.version, kCheckpointVersion);
  EXPECT_EQ(h.scene_hash, sample_header().scene_hash);
  EXPECT_EQ(h.step, 4242);
  EXPECT_EQ(h.time, 2.5e-4);
  EXPECT_EQ(h.state_hash, sample_header().state_hash);
  EXPECT_TRUE(h.finished);
  EXPECT_EQ(h.payload_size, sample_payload().size());
  ByteReader r(std::string_view(bytes).substr(kCheckpointHeaderSize), "ck.bin");
  r.expect_tag("TEST");
  EXPECT_EQ(r.get<std::int64_t>(), -7);
  const auto v = r.get_vector<double>();
  ASSERT_EQ(v.size(), 3u);
  EXPECT_TRUE(std::signbit(v[1]));
  EXPECT_EQ(v[2], 3.5e-300);
  EXPECT_EQ(r.get_string(), "metrics\n");
  r.expect_tag("END.");
  EXPECT_TRUE(r.at_end());
}

TEST(CheckpointFormat, EveryFlippedByteIsRefused) {
  const std::string good = checkpoint_bytes(sample_header(), sample_payload());
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (unsigned char bit : {0x01, 0x80}) {
      std::string bad = good;
      bad[i] = static_cast<char>(bad[i] ^ bit);
      const std::string e = error_of(bad);
      ASSERT_FALSE(e.empty()) << "byte " << i << " flipped was accepted";
      if (i < 8)
        EXPECT_NE(e.find("not an aerofrac checkpoint"), std::string::npos) << e;
      else if (i < 12)
        EXPECT_NE(e.find("checkpoint format version"), std::string::npos) << e;
      else if (i < 16)
        EXPECT_NE(e.find("byte order"), std::string::npos) << e;
      else if (i < kCheckpointHeaderSize)
        EXPECT_NE(e.find("header checksum"), std::string::npos) << e;
      else
        EXPECT_NE(e.find("corrupt: payload checksum"), std::string::npos) << e;
    }
  }
}

TEST(CheckpointFormat, EveryTruncationIsRefused) {
  const std::string good = checkpoint_bytes(sample_header(), sample_payload());
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::string e = error_of(good.substr(0, n));
    ASSERT_FALSE(e.empty()) << n;
    if (n < 8)
      EXPECT_NE(e.find("not an aerofrac checkpoint"), std::string::npos) << e;
    else
      EXPECT_NE(e.find("truncated"), std::string::npos) << n << ": " << e;
  }
  EXPECT_NE(error_of(good + "x").find("bytes after the end of the payload"), std::string::npos);
}

TEST(CheckpointFormat, ForeignFilesAreRefused) {
  for (const std::string& foreign :
       {std::string(), std::string("[cell]\nwidth = 0.02\n"),
        std::string("\x89PNG\r\n\x1a\n....", 12), std::string(200, '\0')})
    EXPECT_NE(error_of(foreign).find("ck.bin: not an aerofrac checkpoint"), std::string::npos);
}

TEST(CheckpointFormat, AnotherFormatVersionIsRefused) {
  CheckpointHeader h = sample_header();
  h.version = kCheckpointVersion + 1;
  const std::string e = error_of(checkpoint_bytes(h, sample_payload()));
  EXPECT_NE(e.find("checkpoint format version " + std::to_string(kCheckpointVersion + 1) +
                   ", this aerofrac reads versions 3 to " + std::to_string(kCheckpointVersion)),
            std::string::npos)
      << e;
}

TEST(CheckpointFormat, ReaderChecksEveryBound) {
  ByteWriter w;
  w.put<std::uint64_t>(1000);  // an array length far beyond the data
  ByteReader r(w.bytes(), "ck.bin");
  try {
    r.get_vector<double>();
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit"), std::string::npos) << e.what();
  }
  ByteReader t("GRNS", "ck.bin");
  EXPECT_THROW(t.expect_tag("GAS_"), CheckpointError);
  ByteReader u("", "ck.bin");
  EXPECT_THROW(u.get<double>(), CheckpointError);
}

TEST(CheckpointFile, WriteReadAndMissing) {
  TempDir tmp;
  write_checkpoint(tmp / "checkpoint.bin", sample_header(), sample_payload());
  const LoadedCheckpoint c = read_checkpoint(tmp / "checkpoint.bin");
  EXPECT_EQ(c.header.step, 4242);
  EXPECT_EQ(c.payload(), sample_payload());
  EXPECT_FALSE(fs::exists(tmp / "checkpoint.bin.tmp"));
  try {
    read_checkpoint(tmp / "none.bin");
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("none.bin: cannot open the checkpoint"),
              std::string::npos);
  }
  EXPECT_THROW(read_checkpoint(tmp.path), CheckpointError);  // a folder
}

TEST(CheckpointFile, AFailedWriteLeavesThePreviousCheckpoint) {
  TempDir tmp;
  const fs::path p = tmp / "checkpoint.bin";
  write_checkpoint(p, sample_header(), sample_payload());
  const std::string before = read_file(p);
  CheckpointHeader h = sample_header();
  h.step = 9999;
  try {
    DiskFull full("checkpoint.bin");
    write_checkpoint(p, h, std::string(1 << 20, 'x'));
    FAIL() << "a write to a full disk must throw";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(temp_path(p).string() +
                                         ": write failed: No space left on device"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(read_file(p), before);
  EXPECT_FALSE(fs::exists(fs::symlink_status(temp_path(p))));
  EXPECT_THROW(write_file_atomic(tmp / "no" / "such" / "folder.bin", "x"), IoError);
}

// Checkpoints recognise their scene by a hash of the canonical scene text: if that text changed,
// every run made before could no longer be resumed. Pinned: the default scene's canonical text.
// A change of this value means the canonical format changed (don't) or a key was added or a
// default changed (then older checkpoints of the default scene are refused, which must be said
// in the release notes).
TEST(SceneText, CanonicalTextOfTheDefaultSceneIsPinned) {
  const std::string text = resolved_scene_toml(default_scene_def());
  Hasher h;
  h.add_bytes(text.data(), text.size());
  EXPECT_EQ(h.hex(), "28c6f5253f5eaeb8") << text;
}

TEST(SceneText, ReadableTextReadsBackToTheSameScene) {
  const SceneDef d = load_scene_text(
      "[cell]\nwidth = 0.006\nlength = 0.0070000000000000001\n[run]\nend_time = 1e-4\n"
      "output_interval = 3.3333333333333335e-05\n",
      "t.toml");
  const std::string readable = resolved_scene_toml(d, SceneText::readable);
  EXPECT_NE(readable.find("width = 0.006  #"), std::string::npos) << readable;
  EXPECT_NE(readable.find("length = 0.007  #"), std::string::npos) << readable;
  EXPECT_NE(readable.find("output_interval = 3.3333333333333335e-05"), std::string::npos);
  // The auto keys say what was used: k = 300 h max(P_I, 1e5 Pa) at the default 2e5 Pa.
  EXPECT_NE(readable.find("stiffness = 0.0  #"), std::string::npos) << readable;
  EXPECT_NE(readable.find("this run used 60000.0"), std::string::npos) << readable;
  const SceneDef back = load_scene_text(readable, "scene.toml");
  EXPECT_EQ(resolved_scene_toml(back), resolved_scene_toml(d));
  EXPECT_EQ(resolved_scene_toml(d).find("; this run used"), std::string::npos);
}

}  // namespace
}  // namespace af::test
