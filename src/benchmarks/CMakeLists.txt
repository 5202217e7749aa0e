# The timing benchmarks of `aerofrac bench` (grain-only peer scene, gas stencil, coupled step,
# late phase) and the peer's scenes; bench/ holds the scripts and results.
add_library(af_benchmarks STATIC benchmarks.cpp scenes.cpp)
target_link_libraries(af_benchmarks PUBLIC af_run af_coupling af_io af_analysis PRIVATE fmt::fmt)
