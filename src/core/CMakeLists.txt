add_library(af_core INTERFACE)
target_include_directories(af_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(af_core INTERFACE OpenMP::OpenMP_CXX)
