# Reliability: checkpoint format, snapshot/restore, resume, signals, failed writes and bad input
# through the binary, the fuzzer corpus.
add_executable(reliability_tests test_checkpoint_format.cpp test_snapshot.cpp
               test_resume_cli.cpp test_bad_input_cli.cpp test_input_refusals_cli.cpp
               test_fuzz_corpus.cpp test_preflight_cli.cpp test_run_folder.cpp
               test_stop_cli.cpp test_folder_commands_cli.cpp test_soak.cpp
               test_hostile_cli.cpp test_key_bounds_cli.cpp)
target_link_libraries(reliability_tests PRIVATE af_run af_coupling af_io GTest::gtest_main)
target_compile_definitions(reliability_tests PRIVATE AEROFRAC_BIN="$<TARGET_FILE:aerofrac>"
                           AF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(reliability_tests aerofrac)
include(GoogleTest)
gtest_discover_tests(reliability_tests TEST_PREFIX reliability.
                     PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;MESA_SHADER_CACHE_DISABLE=true"
                     TIMEOUT 300 DISCOVERY_TIMEOUT 60)
