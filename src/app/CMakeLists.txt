file(GLOB AF_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(aerofrac ${AF_APP_SOURCES})
target_link_libraries(aerofrac PRIVATE af_tradeoff af_benchmarks af_run af_coupling af_io af_version af_render af_analysis af_figures af_sweep CLI11::CLI11 fmt::fmt
                      tomlplusplus::tomlplusplus)
