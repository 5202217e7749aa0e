#pragma once
// io/ may include core/ only. The files of a run folder, each kind once: which part of the run
// writes it, its path relative to the folder (a pattern), and what it holds. The run's writers
// name their files through run_file::, the folder rules (is_run_file, clearing a folder for a
// rerun, the stale temporaries) read the set, and docs/guide/run-folder.md is held to it by a
// test: a new output is one entry here and its writer.
#include <regex>
#include <string>
#include <string_view>
#include <vector>

namespace af {

struct RunFileKind {
  std::string writer;   // the part of the run that writes it: "metrics", "frames", ...
  std::string pattern;  // ECMAScript regex of the '/'-separated relative path
  std::string what;     // for the guide and messages
  std::string when;     // its trigger, in the run's schedule
};

// A set of run-file kinds; a file is the set's when its path, or its temporary (NAME.tmp,
// NAME.tmp.<pid>, ffmpeg's NAME.progress), matches a pattern.
class RunFileSet {
 public:
  explicit RunFileSet(std::vector<RunFileKind> kinds);
  bool contains(const std::string& rel) const;
  bool is_temporary(const std::string& rel) const;
  // The subfolders the patterns name ("frames" of "frames/density_[0-9]+\\.png"), in order.
  const std::vector<std::string>& folders() const { return folders_; }
  const std::vector<RunFileKind>& kinds() const { return kinds_; }
  // The same set and one kind more (a new output: the toy writer of the tests).
  RunFileSet with(RunFileKind kind) const;

 private:
  std::vector<RunFileKind> kinds_;
  std::vector<std::string> folders_;
  std::regex any_, temporary_;
};

// Everything `aerofrac run` writes into its folder.
const RunFileSet& run_files();

// The names the writers and readers use.
namespace run_file {
inline constexpr const char* kScene = "scene.toml";
inline constexpr const char* kMetrics = "metrics.csv";
inline constexpr const char* kSummary = "summary.json";
inline constexpr const char* kCheckpoint = "checkpoint.bin";
inline constexpr const char* kLog = "log.txt";
inline constexpr const char* kFrames = "frames";
inline constexpr const char* kFields = "fields";
inline constexpr const char* kGrains = "grains";
inline constexpr const char* kFigures = "figures";
// "00012": the output index as every numbered file carries it.
std::string index_text(int index);
// fields/NAME_NNNNN.npy (pressure, solid_fraction), fields/fields_NNNNN.json,
// grains/grains_NNNNN.afg. (The frames and movies are named by render/: frame_path, movie.cpp.)
std::string field(std::string_view name, int index);
std::string field_side(int index);
std::string grain_dump(int index);
}  // namespace run_file

}  // namespace af
