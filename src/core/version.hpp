#pragma once
// What built this binary, for `aerofrac --version` and every run's summary.json: results of
// the implicit gas depend on -march (the vector width changes Eigen's sums), so a result is
// reproducible only with the same commit and flags.

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace af {

const char* version();      // the project's version, "0.1.0"
const char* commit();       // git describe of the source tree ("...-dirty" with local changes)
const char* build_flags();  // compiler, build type, the flags that change results
// The versions of the libraries compiled against (fmt, nlohmann-json, Eigen, toml++, libpng,
// CLI11, FFTW, FreeType, OSMesa where present) and the compiler, as a JSON object.
nlohmann::ordered_json library_versions();
// {"version", "commit", "build", "libraries"}: what summary.json and figures.json record
// (their "aerofrac").
nlohmann::ordered_json provenance_object();

}  // namespace af
