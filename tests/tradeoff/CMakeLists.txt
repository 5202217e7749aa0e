add_executable(tradeoff_tests test_tradeoff.cpp)
target_link_libraries(tradeoff_tests PRIVATE af_tradeoff GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(tradeoff_tests TEST_PREFIX "tradeoff." DISCOVERY_TIMEOUT 60)
