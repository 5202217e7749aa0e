# The run layer: one scene run into its run folder (schedule, metrics table, checkpoint state,
# summary, folder claim and preflight, the loop). Linked by the app and tests/run.
add_library(af_run STATIC
  checkpoint_state.cpp
  checkpoint_writer.cpp
  figures_writer.cpp
  export_run.cpp
  output_writers.cpp
  grain_output.cpp
  metrics_row.cpp
  metrics_writer.cpp
  preflight.cpp
  run_claim.cpp
  run_limits.cpp
  run_log.cpp
  run_scene.cpp
  run_session.cpp
  schedule.cpp
  start_grains.cpp
  summary.cpp
  tip_growth.cpp)
target_link_libraries(af_run PUBLIC af_coupling af_io af_analysis af_render PRIVATE af_figures af_version
                      fmt::fmt)
