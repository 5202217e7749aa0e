add_test(NAME cli.end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.end_to_end PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" TIMEOUT 300 COST 25)
# The guide's key reference is the binary's own table: a key added, renamed or redocumented
# without regenerating docs/guide/keys.md fails here, naming the command that regenerates it.
add_test(NAME cli.KeysDocMatchesBinary COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/keys_doc_test.sh $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR}/docs/guide/keys.md)
# The console on a pseudo-terminal: the progress line, a thermo row per output, RUN/log.txt with
# the same rows (appended on resume), --progress=line and --quiet.
add_test(NAME cli.ConsoleOnATerminal COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/console_test.py $<TARGET_FILE:aerofrac>)
set_tests_properties(cli.ConsoleOnATerminal PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true;OMP_NUM_THREADS=1" TIMEOUT 120)
