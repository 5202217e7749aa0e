#include "app/report_error.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>

#include "core/error.hpp"
#include "io/checkpoint.hpp"

namespace af::app {

int report_error(const char* who, const char* on_checkpoint,
                 const std::function<std::string()>& on_memory) {
  try {
    throw;
  } catch (const CheckpointError& e) {
    std::fprintf(stderr, "%s: %s%s\n", who, on_checkpoint, e.what());
    return static_cast<int>(e.exit_code());
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: %s%s\n", who, e.label(), e.what());
    return static_cast<int>(e.exit_code());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: %s\n", who, on_memory ? on_memory().c_str() : "out of memory");
  } catch (const std::exception& e) {  // std::filesystem::filesystem_error among them
    std::fprintf(stderr, "%s: %s\n", who, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: stopped by an unknown error\n", who);
  }
  return static_cast<int>(ExitCode::failure);
}

}  // namespace af::app
