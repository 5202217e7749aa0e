#pragma once
// analysis/ may include core/, io/ and its own headers only.
#include <filesystem>
#include <string>
#include <vector>

namespace af::analysis {

// Absolute path of an executable: `name` itself when it holds a '/', else the first match in
// PATH. Empty when not found.
std::string find_program(const std::string& name);

// Runs `program` (a path, as find_program gives) with `args` in the folder `dir`, with no shell
// between: every argument reaches gnuplot as it is, whatever quotes or spaces a user's folder
// name holds. Waits for it. Returns its exit status; 127 when it could not be executed, -1 when
// it could not be started or was killed by a signal.
int run_gnuplot(const std::string& program, const std::filesystem::path& dir,
                const std::vector<std::string>& args);

}  // namespace af::analysis
