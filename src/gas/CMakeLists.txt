add_library(af_gas STATIC pressure_field.cpp explicit_solver.cpp implicit_solver.cpp)
target_link_libraries(af_gas PUBLIC af_core Eigen3::Eigen)
# GCC 12 warns inside its own AVX-512 intrinsics as Eigen inlines them (a false positive,
# -Wmaybe-uninitialized on _mm512_extractf64x4_pd) when built with -march=native.
set_source_files_properties(implicit_solver.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
