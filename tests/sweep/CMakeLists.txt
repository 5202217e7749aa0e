# The sweep command end to end (tests/sweep/sweep_test.sh): a shell test of the built binary.
add_test(NAME sweep.end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:aerofrac>)
set_tests_properties(sweep.end_to_end PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" TIMEOUT 300)
