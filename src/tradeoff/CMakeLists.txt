# The tradeoff study (`aerofrac tradeoff`): the ladder of settings, the study that runs them
# against a reference, and the report.
add_library(af_tradeoff STATIC ladder.cpp report.cpp study.cpp)
target_link_libraries(af_tradeoff PUBLIC af_run af_analysis af_setup fmt::fmt)
