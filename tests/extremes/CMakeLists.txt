# Stability at the extremes (issue E item 4): small scenes, short runs, each corner of
# P_I x viscosity x rho_s0 x stiffness x diameter either runs healthy or refuses at the start.
add_executable(extremes_tests test_extremes.cpp test_watchdog.cpp)
target_link_libraries(extremes_tests PRIVATE af_coupling GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(extremes_tests TEST_PREFIX extremes.
                     PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 120 DISCOVERY_TIMEOUT 60)
