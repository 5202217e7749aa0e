#include "run/run_log.hpp"

#include <unistd.h>

#include <cstdio>

#include "io/atomic_file.hpp"

namespace af::run {

RunLog::RunLog(std::filesystem::path file, const RunOptions& opt)
    : file_(std::move(file)), quiet_(opt.quiet), progress_(opt.progress) {
  tty_ = opt.progress != Progress::off && !opt.quiet && ::isatty(2);
}

void RunLog::start_new() const {
  write_file_atomic(file_, "");
}

void RunLog::say(const std::string& line, bool on_console) {
  append_file(file_, line + "\n");
  if (!on_console || quiet_) return;
  end_progress();
  std::fputs((line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

void RunLog::warn(const std::string& line) {
  append_file(file_, line + "\n");
  end_progress();
  std::fprintf(stderr, "%s\n", line.c_str());
}

void RunLog::thermo(const std::string& header, const std::string& row) {
  const bool console = progress_ == Progress::thermo;
  if (!thermo_header_said_) say(header, console), thermo_header_said_ = true;
  say(row, console);
}

void RunLog::progress_line(const std::string& text) {
  std::fputs(("\r" + text).c_str(), stderr);
  progress_shown_ = true;
}

void RunLog::end_progress(bool keep) {
  if (!tty_ || !progress_shown_) return;
  std::fputs(keep ? "\n" : "\r\033[K", stderr);
  progress_shown_ = false;
}

void RunLog::append_quietly(const std::string& line) const noexcept {
  try {
    append_file(file_, line + "\n");
  } catch (...) {
  }
}

}  // namespace af::run
