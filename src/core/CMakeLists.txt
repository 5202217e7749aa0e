# The standard library and POSIX only: fields, random numbers, hashes, threads, signals.
add_library(af_core STATIC signal_guard.cpp)
target_include_directories(af_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(af_core PUBLIC OpenMP::OpenMP_CXX)
