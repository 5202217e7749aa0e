# The figures command's source is compiled in too, so its CLI is tested without main.cpp.
add_executable(analysis_tests
  finger_analysis_test.cpp
  power_law_fit_test.cpp
  figures_test.cpp
  ${PROJECT_SOURCE_DIR}/src/app/cmd_figures.cpp)
# cmd_figures.cpp draws figs. 2 and 3 with the renderer's montage.
target_link_libraries(analysis_tests PRIVATE af_analysis af_render CLI11::CLI11 fmt::fmt GTest::gtest_main)
include(GoogleTest)
# The "analysis." prefix lets `ctest -R analysis` pick these out. The montage test renders with
# OSMesa: no shader cache, so a test run never writes to ~/.cache or reads a stale one.
gtest_discover_tests(analysis_tests
  TEST_PREFIX "analysis."
  PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true"
  DISCOVERY_TIMEOUT 60)
