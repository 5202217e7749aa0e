#pragma once
// RUN/log.txt and the run's console (io/run_files.hpp's "log"). Every line the run says goes to
// log.txt; to stdout unless --quiet (a row of the thermo table only with --progress=thermo);
// warnings and stop messages to stderr whatever --quiet says. On a terminal a progress line is
// drawn on stderr and cleared before any other line. A resumed run's log goes on.
#include <filesystem>
#include <string>

#include "run/run_scene.hpp"

namespace af::run {

class RunLog {
 public:
  static constexpr const char* kFiles = "log";  // its entry in io/run_files.hpp
  RunLog(std::filesystem::path file, const RunOptions& opt);

  // A new run's log starts empty.
  void start_new() const;
  // Append failures throw (io/atomic_file.hpp's IoError); nothing reaches the console then.
  void say(const std::string& line, bool on_console = true);
  void warn(const std::string& line);
  // A row of the thermo table, its header before the first row of a session.
  void thermo(const std::string& header, const std::string& row);
  // The progress line (a terminal only, never with --quiet or --progress=off).
  bool draws_progress() const { return tty_ && !quiet_ && progress_ != Progress::off; }
  bool on_terminal() const { return tty_; }
  void progress_line(const std::string& text);
  // Ends the progress line: cleared, or left standing with a newline (a failure below it).
  void end_progress(bool keep = false);
  // Appends to log.txt only, never throwing: a failure message that must not be hidden.
  void append_quietly(const std::string& line) const noexcept;

 private:
  std::filesystem::path file_;
  bool quiet_;
  Progress progress_;
  bool tty_ = false;             // the progress line is drawn on stderr
  bool progress_shown_ = false;  // ... and is there now, to be cleared before a line
  bool thermo_header_said_ = false;
};

}  // namespace af::run
