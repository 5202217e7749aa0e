#pragma once
// app/: the one place an error becomes a message on stderr and an exit code (core/error.hpp:
// aerofrac's errors carry their code; anything else is a failure, 1).
#include <functional>
#include <string>

namespace af::app {

// Call inside a catch block: prints "WHO: LABEL MESSAGE" for the exception being handled and
// returns its exit code. `on_checkpoint`, when given, is the text said before a checkpoint's
// error (a run resuming: "cannot resume: "); `on_memory`, when given, replaces the plain "out of
// memory" (a run says where its last checkpoint is).
int report_error(const char* who = "aerofrac", const char* on_checkpoint = "",
                 const std::function<std::string()>& on_memory = {});

}  // namespace af::app
