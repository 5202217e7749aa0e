add_test(NAME cli.end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.end_to_end PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" TIMEOUT 300 COST 25)
# The guide's key reference is the binary's own table: a key added, renamed or redocumented
# without regenerating docs/guide/keys.md fails here, naming the command that regenerates it.
add_test(NAME cli.KeysDocMatchesBinary COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/keys_doc_test.sh $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR}/docs/guide/keys.md)
