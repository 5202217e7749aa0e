# The sweep library (src/sweep/): its file format's errors, the plan, each state of the run
# folder state machine.
add_executable(sweep_tests sweep_file_test.cpp run_state_test.cpp)
target_link_libraries(sweep_tests PRIVATE af_sweep GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(sweep_tests TEST_PREFIX "sweep." DISCOVERY_TIMEOUT 60)
# The sweep command end to end (tests/sweep/sweep_test.sh): a shell test of the built binary.
add_test(NAME sweep.end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(sweep.end_to_end PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" TIMEOUT 300 COST 20)
# configs/sweeps/grid-example.toml end to end: its sweep.csv and one curve per grid point.
add_test(NAME sweep.grid_example COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/grid_example_test.sh $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.grid_example PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 60)
