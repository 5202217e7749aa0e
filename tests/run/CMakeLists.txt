# The run layer (src/run/) and the signal guard of core/: schedule triggers, metrics table,
# checkpoint state codec, summary, the on_step hook through a tiny run.
add_executable(run_tests test_schedule.cpp test_metrics_row.cpp test_checkpoint_state.cpp
               test_summary.cpp test_signal_guard.cpp test_run_scene.cpp
               test_start_grains.cpp test_tip_growth.cpp)
target_link_libraries(run_tests PRIVATE af_run GTest::gtest_main)
target_compile_definitions(run_tests PRIVATE AF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(run_tests TEST_PREFIX run.
                     PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;MESA_SHADER_CACHE_DISABLE=true"
                     DISCOVERY_TIMEOUT 60)
