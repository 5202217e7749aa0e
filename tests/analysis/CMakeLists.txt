# The figures command's source is compiled in too, so its CLI is tested without main.cpp.
add_executable(analysis_tests
  finger_analysis_test.cpp
  power_law_fit_test.cpp
  figures_test.cpp
  ${PROJECT_SOURCE_DIR}/src/app/cmd_figures.cpp)
target_link_libraries(analysis_tests PRIVATE af_analysis CLI11::CLI11 GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(analysis_tests DISCOVERY_TIMEOUT 60)
