#pragma once
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene_def.hpp"

namespace af {

// Bad input: the message names the file, line and key and says what is allowed.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Starts from default_scene_def(), overrides it with the keys of `file` (when given), then with
// each `--set key=value`, then validates the whole scene. Throws SceneError.
SceneDef load_scene(const std::optional<std::filesystem::path>& file,
                    const std::vector<std::string>& overrides);

// Parses TOML text as if it were the file `name` (tests, embedded scenes).
SceneDef load_scene_text(const std::string& text, const std::string& name,
                         const std::vector<std::string>& overrides = {});

// Every key with its value, as TOML; load_scene_text of it gives the same SceneDef.
std::string resolved_scene_toml(const SceneDef& def);

// The keys, their defaults, units and documentation, as a Markdown table.
std::string scene_keys_markdown();

}  // namespace af
