# The Snakemake workflow, locally and through a real one-node Slurm (tests/workflow/workflow_test.sh).
# It starts Slurm's daemons (root) and fails, saying why, where it cannot: never a silent skip.
add_test(NAME workflow.snakemake_local_and_slurm
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/workflow_test.sh $<TARGET_FILE:aerofrac> ${PROJECT_SOURCE_DIR})
# The longest test (about 40 s, much of it waiting on Snakemake and Slurm): a high COST has ctest
# start it first, beside the others, rather than alone at the end.
set_tests_properties(workflow.snakemake_local_and_slurm PROPERTIES
                     ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true" TIMEOUT 900 COST 200)
