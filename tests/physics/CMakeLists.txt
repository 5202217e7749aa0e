add_executable(physics_tests test_grains.cpp test_scene.cpp test_gas.cpp test_determinism.cpp
               test_kernel.cpp test_crack.cpp test_exact_paths.cpp
               test_contact_laws.cpp test_setup.cpp test_domain.cpp test_radial_gas.cpp)
target_link_libraries(physics_tests PRIVATE af_coupling GTest::gtest_main)
# The verification scenes are read from configs/verify/ of the source tree.
target_compile_definitions(physics_tests PRIVATE AEROFRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(physics_tests PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" DISCOVERY_TIMEOUT 60)
