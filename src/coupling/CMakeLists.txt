add_library(af_coupling STATIC deposit.cpp kernel_filter.cpp simulation.cpp watchdog.cpp)
target_link_libraries(af_coupling PUBLIC af_setup)
