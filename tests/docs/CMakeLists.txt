# The shell commands of README.md and docs/guide/*.md, run on tiny scenes (doc_commands_test.py):
# a documented command that no longer works fails here, naming the file and the line.
# About 30-40 s in release on a shared 2-core machine (the ASan stage of .ci/run leaves it out).
add_test(NAME docs.command_blocks
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands_test.py
                 $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.command_blocks PROPERTIES TIMEOUT 300
                     ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true;OMP_NUM_THREADS=1")
# Without Debian's python3 the test is listed as not run rather than failing or vanishing.
if(NOT EXISTS /usr/bin/python3)
  set_tests_properties(docs.command_blocks PROPERTIES DISABLED TRUE)
endif()
