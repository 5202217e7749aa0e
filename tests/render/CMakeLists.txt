# Renderer tests: OSMesa runs headless, so these need no display. The shader cache is off so
# that a test run never writes to ~/.cache or reads a stale cache.
add_executable(render_tests
  test_colormap_layout.cpp
  test_frames.cpp
  test_png.cpp
  test_movie_montage.cpp)
target_link_libraries(render_tests PRIVATE af_render af_run GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE
  AF_RENDER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
include(GoogleTest)
# The "render." prefix lets `ctest -R render` pick these out.
gtest_discover_tests(render_tests
  TEST_PREFIX "render."
  PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true"
  DISCOVERY_TIMEOUT 60)
