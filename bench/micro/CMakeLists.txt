# build/<preset>/bench/micro/aerofrac_micro [--benchmark_filter=REGEX]: the neighbour-list build,
# the contact pass, the deposit and one explicit gas step on cells of a few sizes.
add_executable(aerofrac_micro micro.cpp)
target_link_libraries(aerofrac_micro PRIVATE af_coupling benchmark::benchmark)
