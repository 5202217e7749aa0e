#include "analysis/gnuplot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <system_error>

namespace af::analysis {

namespace fs = std::filesystem;

std::string find_program(const std::string& name) {
  if (name.empty()) return {};
  if (name.find('/') != std::string::npos)
    return ::access(name.c_str(), X_OK) == 0 ? name : std::string();
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  for (;;) {
    std::size_t colon = p.find(':', start);
    // An empty PATH entry is the working folder.
    const std::string entry = p.substr(start, colon - start);
    const std::string dir = entry.empty() ? std::string(".") : entry;
    const std::string cand = dir + "/" + name;
    std::error_code ec;
    if (fs::is_regular_file(cand, ec) && ::access(cand.c_str(), X_OK) == 0) return cand;
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return {};
}

int run_gnuplot(const std::string& program, const fs::path& dir,
                const std::vector<std::string>& args) {
  // Built before the fork: the child only calls async-signal-safe functions.
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string where = dir.string();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (::chdir(where.c_str()) == 0) ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string format_terminals(const std::string& png_size, int png_font_pt,
                             const std::string& pdf_size, int pdf_font_pt) {
  return "if (!exists(\"format\")) format = \"png\"\n"
         "set encoding utf8\n"
         "if (format eq \"pdf\") {\n"
         "  set terminal pdfcairo size " +
         pdf_size + " enhanced font \"DejaVu Sans," + std::to_string(pdf_font_pt) +
         "\"\n"
         "} else {\n"
         "  set terminal pngcairo size " +
         png_size + " enhanced font \"DejaVu Sans," + std::to_string(png_font_pt) +
         "\"\n"
         "}\n";
}

}  // namespace af::analysis
