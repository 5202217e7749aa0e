add_library(af_gas STATIC pressure_field.cpp explicit_solver.cpp implicit_solver.cpp)
target_link_libraries(af_gas PUBLIC af_core Eigen3::Eigen)
