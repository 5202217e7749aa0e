add_library(af_io STATIC atomic_file.cpp checkpoint.cpp npy.cpp run_folder.cpp)
target_link_libraries(af_io PUBLIC af_core)
