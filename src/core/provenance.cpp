// What built this binary, as a JSON object: the project's version, commit and build flags
// (version.cpp, generated) and the versions of the libraries it was compiled against, from their
// headers.
#include <nlohmann/json.hpp>
#include <string>

#include "core/version.hpp"

#if __has_include(<fmt/core.h>)
#include <fmt/core.h>
#endif
#if __has_include(<Eigen/Core>)
#include <Eigen/Core>
#endif
#if __has_include(<toml++/toml.h>)
#include <toml++/toml.h>
#endif
#if __has_include(<png.h>)
#include <png.h>
#endif
#if __has_include(<CLI/Version.hpp>)
#include <CLI/Version.hpp>
#endif
#if __has_include(<fftw3.h>)
#include <fftw3.h>
#endif
#if __has_include(<ft2build.h>)
#include <ft2build.h>
#include FT_FREETYPE_H
#endif
#if __has_include(<GL/osmesa.h>)
#include <GL/osmesa.h>
#endif

namespace af {
namespace {

std::string dotted(long a, long b, long c) {
  return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
}

}  // namespace

nlohmann::ordered_json library_versions() {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
#ifdef FMT_VERSION
  j["fmt"] = dotted(FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100);
#endif
  j["nlohmann_json"] =
      dotted(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH);
#ifdef EIGEN_WORLD_VERSION
  j["eigen"] = dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
#endif
#ifdef TOML_LIB_MAJOR
  j["tomlplusplus"] = dotted(TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH);
#endif
#ifdef PNG_LIBPNG_VER_STRING
  j["libpng"] = PNG_LIBPNG_VER_STRING;
#endif
#ifdef CLI11_VERSION
  j["cli11"] = CLI11_VERSION;
#endif
#ifdef FFTW_EXTERN
  // "fftw-3.3.10-sse2-avx": the library linked, not only the header.
  j["fftw"] = std::string(reinterpret_cast<const char*>(fftw_version));
#endif
#ifdef FREETYPE_MAJOR
  j["freetype"] = dotted(FREETYPE_MAJOR, FREETYPE_MINOR, FREETYPE_PATCH);
#endif
#ifdef OSMESA_MAJOR_VERSION
  j["osmesa"] = dotted(OSMESA_MAJOR_VERSION, OSMESA_MINOR_VERSION, OSMESA_PATCH_VERSION);
#endif
  j["compiler"] = __VERSION__;
  return j;
}

nlohmann::ordered_json provenance_object() {
  return {{"version", version()},
          {"commit", commit()},
          {"build", build_flags()},
          {"libraries", library_versions()}};
}

}  // namespace af
