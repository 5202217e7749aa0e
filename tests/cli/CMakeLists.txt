add_test(NAME cli.end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.end_to_end PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" TIMEOUT 300 COST 25)
