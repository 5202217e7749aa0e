# Grain dumps and the export formats, read by the real readers (VTK's Python, LAMMPS).
add_executable(export_tests test_export_formats.cpp)
target_link_libraries(export_tests PRIVATE af_io GTest::gtest_main)
# Debian's vtkmodules (python3-paraview or python3-vtk9) install into the system Python, which a user's PATH may hide.
if(EXISTS /usr/bin/python3)
  set(AF_PYTHON /usr/bin/python3)
else()
  set(AF_PYTHON python3)
endif()
target_compile_definitions(export_tests PRIVATE AF_EXPORT_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                                AF_PYTHON="${AF_PYTHON}")
include(GoogleTest)
gtest_discover_tests(export_tests TEST_PREFIX "export." DISCOVERY_TIMEOUT 60)
add_test(NAME export.cli_end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/export_cli_test.sh $<TARGET_FILE:aerofrac>)
set_tests_properties(export.cli_end_to_end PROPERTIES TIMEOUT 300)
add_test(NAME export.run_from_files COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_from_test.sh $<TARGET_FILE:aerofrac>)
set_tests_properties(export.run_from_files PROPERTIES TIMEOUT 120 ENVIRONMENT OMP_NUM_THREADS=1)
# ParaView (pvbatch under an Xvfb of the test's own) opens the VTK export and draws grains over
# the field of one output; skipped where ParaView or Xvfb is not installed.
add_test(NAME export.paraview_view COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview_test.sh
                                   $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(export.paraview_view PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180
                     ENVIRONMENT "OMP_NUM_THREADS=1")
# A radial run's export read by VTK and LAMMPS, run --from its data file, a channel's refused.
add_test(NAME export.radial_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/radial_export_test.sh $<TARGET_FILE:aerofrac>)
set_tests_properties(export.radial_run PROPERTIES TIMEOUT 120 ENVIRONMENT OMP_NUM_THREADS=1)
