# The sweep's file format, its plan of runs and the run-folder state machine (`aerofrac sweep`).
add_library(af_sweep STATIC sweep_file.cpp sweep_plan.cpp run_state.cpp sweep_report.cpp run_pool.cpp)
target_link_libraries(af_sweep PUBLIC af_core af_io af_scene af_setup af_analysis
                      PRIVATE tomlplusplus::tomlplusplus fmt::fmt)
