// The scene-parser fuzzer's corpus (tests/fuzz/corpus: seeds and every input the fuzzer found
// interesting or crashing) as regression tests: each loads or is refused with a SceneError,
// never a crash or another exception. ASan/UBSan builds check the memory safety too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scene/scene_parser.hpp"

namespace af {
namespace {

// As the fuzz target reads its input: lines starting with "!" are --set overrides.
void split(const std::string& in, std::string& text, std::vector<std::string>& sets) {
  std::size_t at = 0;
  while (at <= in.size()) {
    std::size_t end = in.find('\n', at);
    if (end == std::string::npos) end = in.size();
    const std::string line = in.substr(at, end - at);
    if (!line.empty() && line[0] == '!')
      sets.push_back(line.substr(1));
    else
      text += line + (end < in.size() ? "\n" : "");
    at = end + 1;
  }
}

TEST(FuzzCorpus, EveryInputLoadsOrIsASceneError) {
  const std::filesystem::path dir =
      std::filesystem::path(AF_SOURCE_DIR) / "tests" / "fuzz" / "corpus";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  int n = 0, ok = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    ++n;
    std::string text;
    std::vector<std::string> sets;
    split(ss.str(), text, sets);
    try {
      const SceneDef d = load_scene_text(text, e.path().filename().string(), sets);
      // A scene that loads also survives its own round trip.
      const std::string resolved = resolved_scene_toml(d);
      EXPECT_EQ(resolved_scene_toml(load_scene_text(resolved, "resolved.toml")), resolved)
          << e.path();
      ++ok;
    } catch (const SceneError& err) {
      EXPECT_GT(std::string(err.what()).size(), 0u);
    } catch (const std::exception& err) {
      ADD_FAILURE() << e.path() << ": not a SceneError: " << err.what();
    }
  }
  EXPECT_GT(n, 100) << "the corpus is missing";
  EXPECT_GT(ok, 0) << "no corpus input is a valid scene";
}

}  // namespace
}  // namespace af
