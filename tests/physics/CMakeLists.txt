add_executable(physics_tests test_grains.cpp test_scene.cpp test_gas.cpp test_determinism.cpp
               test_kernel.cpp test_crack.cpp test_exact_paths.cpp)
target_link_libraries(physics_tests PRIVATE af_coupling GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(physics_tests PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" DISCOVERY_TIMEOUT 60)
