# The standard library, POSIX and nlohmann-json only: fields, random numbers, hashes, threads,
# signals, JSON text.
add_library(af_core STATIC process.cpp signal_guard.cpp)
target_include_directories(af_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(af_core PUBLIC OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)

# Provenance: regenerated at every build (cmake/version.cmake), rewritten only when it changed.
string(TOUPPER "${CMAKE_BUILD_TYPE}" af_type)
get_directory_property(af_opts COMPILE_OPTIONS)
string(REPLACE ";" " " af_opts "${af_opts}")
set(af_build "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE}, ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${af_type}} ${af_opts}")
string(STRIP "${af_build}" af_build)
string(REGEX REPLACE " +" " " af_build "${af_build}")
set(af_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(af_version_gen
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in -DOUT=${af_version_cpp}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DAF_VERSION=${PROJECT_VERSION} "-DAF_BUILD=${af_build}"
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${af_version_cpp}
  COMMENT "aerofrac provenance")
add_library(af_version STATIC ${af_version_cpp} provenance.cpp)
add_dependencies(af_version af_version_gen)
target_include_directories(af_version PUBLIC ${PROJECT_SOURCE_DIR}/src)
# The libraries whose versions provenance.cpp records (from their headers; FFTW's is the
# linked library's own string).
target_link_libraries(af_version PUBLIC nlohmann_json::nlohmann_json)
foreach(lib fmt::fmt Eigen3::Eigen tomlplusplus::tomlplusplus PNG::PNG CLI11::CLI11
            Freetype::Freetype PkgConfig::FFTW3 PkgConfig::OSMESA)
  if(TARGET ${lib})
    target_link_libraries(af_version PRIVATE ${lib})
  endif()
endforeach()
