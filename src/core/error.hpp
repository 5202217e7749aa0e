#pragma once
// core/: the base of aerofrac's own errors. Each kind says which exit code it means, so that the
// command layer maps every error in one place (app/report_error.*) instead of one catch chain a
// command: 2 for bad input (a scene, sweep or grain file, a run folder or checkpoint that cannot
// be used), 1 for a failure while working (an output that could not be written).
#include <stdexcept>
#include <string>

namespace af {

enum class ExitCode : int { ok = 0, failure = 1, bad_input = 2 };

class Error : public std::runtime_error {
 public:
  Error(const std::string& what, ExitCode code, const char* label = "")
      : std::runtime_error(what), code_(code), label_(label) {}
  ExitCode exit_code() const { return code_; }
  // Said before the message ("output failed: "), or empty.
  const char* label() const { return label_; }

 private:
  ExitCode code_;
  const char* label_;
};

}  // namespace af
