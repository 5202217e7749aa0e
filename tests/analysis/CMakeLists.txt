add_executable(analysis_tests
  finger_analysis_test.cpp
  finger_shape_test.cpp
  fingering_test.cpp
  power_law_fit_test.cpp
  figures_test.cpp
  field_compare_test.cpp
  radial_pattern_test.cpp
  radial_figures_test.cpp)
# figures_test.cpp draws figs. 2 and 3 through the figures library (the renderer's montage).
target_link_libraries(analysis_tests PRIVATE af_figures fmt::fmt GTest::gtest_main)
include(GoogleTest)
# The "analysis." prefix lets `ctest -R analysis` pick these out. The montage test renders with
# OSMesa: no shader cache, so a test run never writes to ~/.cache or reads a stale one.
gtest_discover_tests(analysis_tests
  TEST_PREFIX "analysis."
  PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true"
  DISCOVERY_TIMEOUT 60)
# scripts/finger_metrics (the ensemble's finger metrics, issue J) on synthetic run folders.
# python3 comes with scripts/install-deps --with-tests (the README's test command).
# Debian's python3 (numpy, tomllib) where it is, as the scripts' own first line names it.
find_program(AF_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(AF_PYTHON3 python3)
if(AF_PYTHON3)
  add_test(NAME analysis.finger_metrics_script
           COMMAND ${AF_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/finger_metrics_test.py
                   ${PROJECT_SOURCE_DIR}/scripts/finger_metrics)
endif()
# scripts/regime_map (the regime map, issue O 3) on synthetic run folders with known answers.
if(AF_PYTHON3)
  add_test(NAME analysis.regime_map_script
           COMMAND ${AF_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/regime_map_test.py
                   ${PROJECT_SOURCE_DIR}/scripts/regime_map)
endif()
# scripts/merge_metrics (kept runs gain the columns of a rerun, issue O) on small tables.
if(AF_PYTHON3)
  add_test(NAME analysis.merge_metrics_script
           COMMAND ${AF_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/merge_metrics_test.py
                   ${PROJECT_SOURCE_DIR}/scripts/merge_metrics)
endif()
# scripts/convergence_study's order of convergence, extrapolation and tip speed (issue O 6).
if(AF_PYTHON3)
  add_test(NAME analysis.convergence_study_script
           COMMAND ${AF_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/convergence_study_test.py
                   ${PROJECT_SOURCE_DIR}/scripts/convergence_study)
endif()
# scripts/seed_study's verdicts on run folders with known answers (issue T's rule).
if(AF_PYTHON3)
  add_test(NAME analysis.seed_study_script
           COMMAND ${AF_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/seed_study_test.py
                   ${PROJECT_SOURCE_DIR}/scripts/seed_study)
endif()
