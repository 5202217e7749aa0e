# Micro-benchmarks (Google Benchmark) of the hot parts of one step; the whole-step benchmarks are
# `aerofrac bench` (bench/RESULTS.md).
add_subdirectory(micro)
