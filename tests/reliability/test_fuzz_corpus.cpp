// The fuzzers' corpora (tests/fuzz/corpus*: seeds and every input a fuzzer found interesting or
// crashing) as regression tests: each input goes through its target's own check
// (tests/fuzz/fuzz_checks.hpp), so a corpus input that ever crashed, threw the wrong exception or
// broke a property fails here. ASan/UBSan builds check the memory safety too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../fuzz/fuzz_checks.hpp"

namespace af {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Every regular file of tests/fuzz/NAME.
std::vector<fs::path> corpus(const std::string& name) {
  const fs::path dir = fs::path(AF_SOURCE_DIR) / "tests" / "fuzz" / name;
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  return files;
}

// Expects `check` to find nothing in each of `files`; returns how many of them `loads` takes as a
// valid scene (a corpus of refusals only would test one path).
template <class Check, class Loads>
int replay(const std::vector<fs::path>& files, Check check, Loads loads) {
  int ok = 0;
  for (const auto& f : files) {
    const std::string in = bytes_of(f);
    EXPECT_EQ(check(in), "") << f;
    try {
      loads(in);
      ++ok;
    } catch (const SceneError&) {
    }
  }
  return ok;
}

TEST(FuzzCorpus, EveryInputLoadsOrIsASceneError) {
  const auto files = corpus("corpus");
  const int ok = replay(files, fuzz::check_scene_input,
                        [](const std::string& in) { (void)load_scene_text(in, "x.toml"); });
  EXPECT_GT(files.size(), 100u) << "the corpus is missing";
  EXPECT_GT(ok, 0) << "no corpus input is a valid scene";
}

TEST(FuzzCorpus, EverySetInputLoadsOrIsAShortSceneError) {
  const auto files = corpus("corpus_set");
  const int ok = replay(files, fuzz::check_set_input,
                        [](const std::string& in) { (void)load_scene(std::nullopt, {in}); });
  EXPECT_GE(files.size(), 10u) << "the --set corpus is missing";
  EXPECT_GT(ok, 0) << "no --set corpus input is a valid override";
}

TEST(FuzzCorpus, EveryCheckpointInputIsReadOrRefused) {
  const auto files = corpus("corpus_checkpoint");
  int read = 0;
  for (const auto& f : files) {
    EXPECT_EQ(fuzz::check_checkpoint_input(bytes_of(f)), "") << f;
    // The file itself through read_checkpoint, as `run --resume` opens it.
    try {
      (void)read_checkpoint(f);
      ++read;
    } catch (const CheckpointError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(f.string() + ": ", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": not a CheckpointError: " << e.what();
    }
  }
  EXPECT_GE(files.size(), 5u) << "the checkpoint corpus is missing";
  EXPECT_GT(read, 0) << "no checkpoint corpus input is a valid checkpoint";
}

// The payload decoder and the start-file readers (issue R 4): the decoders a user's file really
// goes through, with the crafted checkpoints of issue R 1 and the LAMMPS file of R 7 as seeds.
TEST(FuzzCorpus, EveryPayloadInputDecodesOrIsACheckpointError) {
  const auto files = corpus("corpus_payload");
  int decoded = 0;
  for (const auto& f : files) {
    const std::string in = bytes_of(f);
    EXPECT_EQ(fuzz::check_payload_input(in), "") << f;
    Simulation::State st;
    run::LoopState loop;
    for (const std::uint32_t version : {kCheckpointVersion, kOldestCheckpointVersion}) {
      try {
        run::decode_run_state(in, "x", st, loop, version);
        ++decoded;
        break;
      } catch (const CheckpointError&) {
      }
    }
  }
  EXPECT_GE(files.size(), 3u) << "the payload corpus is missing";
  EXPECT_GT(decoded, 0) << "no payload corpus input decodes";
}

TEST(FuzzCorpus, EveryStartFileInputIsReadOrIsAShortSceneError) {
  const auto files = corpus("corpus_grains");
  int read = 0;
  for (const auto& f : files) {
    const std::string in = bytes_of(f);
    EXPECT_EQ(fuzz::check_grain_file_input(in), "") << f;
    try {
      const std::string bytes = in.substr(1);
      (void)run::start_grains_of(fuzz::fuzz_cell_scene(), "x", grain_file_kind("x", bytes), bytes);
      ++read;
    } catch (const SceneError&) {
    }
  }
  EXPECT_GE(files.size(), 6u) << "the start-file corpus is missing";
  EXPECT_GT(read, 0) << "no start-file corpus input is read";
}

}  // namespace
}  // namespace af
