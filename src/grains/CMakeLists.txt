add_library(af_grains STATIC cell_list.cpp grain_system.cpp packing.cpp)
target_link_libraries(af_grains PUBLIC af_core)
