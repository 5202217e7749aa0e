#pragma once
#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>
#include "core/error.hpp"

#include "scene/scene_def.hpp"

namespace af {

// Bad input: the message names the file, line and key and says what is allowed.
class SceneError : public Error {
 public:
  explicit SceneError(const std::string& what) : Error(what, ExitCode::bad_input) {}
};

// Starts from default_scene_def(), overrides it with the keys of `file` (when given), then with
// each `--set key=value`, then validates the whole scene. Throws SceneError.
SceneDef load_scene(const std::optional<std::filesystem::path>& file,
                    const std::vector<std::string>& overrides);

// The text of a scene file. Refuses (SceneError naming the path) what is not a readable regular
// file: a directory, a device such as /dev/zero, a FIFO (opened without blocking), a missing or
// unreadable file, and files over kMaxSceneFileBytes. `kind` names the file in the messages
// ("scene", "sweep"): the sweep file is read by the same rules.
inline constexpr std::size_t kMaxSceneFileBytes = 1 << 20;
std::string read_scene_file(const std::filesystem::path& file, std::string_view kind = "scene");

// A user's text as an error message quotes it: control characters and other bytes outside
// printable ASCII as \xNN, cut to `max` characters with "..." (a 5 MB --set value must not come
// back whole).
std::string clip_for_message(std::string_view s, std::size_t max = 80);

// A number with or without its unit, as --set and `montage --times` take it: "0.005", "0.005s",
// "5ms" and "5000us" for a key in s; "2e-4m", "0.2mm", "200um" in m; "2e5Pa", "200kPa",
// "0.2MPa" in Pa. The prefix moves the decimal exponent of the text, so "5ms" is the same double
// as "5e-3". nullopt when the text is not a finite number with one of those units.
std::optional<double> number_with_unit(std::string_view text, std::string_view si_unit);

// The shortest text that reads back as the same double ("1e+308", not 309 digits).
std::string number_for_message(double v);

// Parses TOML text as if it were the file `name` (tests, embedded scenes).
SceneDef load_scene_text(const std::string& text, const std::string& name,
                         const std::vector<std::string>& overrides = {});

// What a valid scene does that a user should know before trusting its results (a stiffness
// below the automatic rule): one sentence each, naming the key; empty for most scenes.
std::vector<std::string> scene_warnings(const SceneDef& def);

// Every key with its value, as TOML; load_scene_text of it gives the same SceneDef (either
// style). canonical: every double as %.17g; checkpoints hash this text to recognise their scene,
// so it must never change (a change would refuse every older run's resume). readable: what a
// run writes as RUN/scene.toml for people: the shortest text of each double (6e-3, not
// 0.0060000000000000001), and a key left at 0 = auto says the value the run used.
enum class SceneText { canonical, readable };
std::string resolved_scene_toml(const SceneDef& def, SceneText style = SceneText::canonical);

// The first key (in `aerofrac keys` order) whose resolved value differs between two scenes,
// with both values as the scene file writes them; an empty key when they are the same scene.
// For messages: "the folder's run has run.end_time = 0.003, this one 0.005".
struct SceneDifference {
  std::string key, a, b;  // a missing key's value is "(not set)"
};
SceneDifference first_scene_difference(const SceneDef& a, const SceneDef& b);

// The keys, their defaults, units and documentation, as a Markdown table.
std::string scene_keys_markdown();

}  // namespace af
