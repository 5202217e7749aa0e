add_library(af_io STATIC atomic_file.cpp checkpoint.cpp csv.cpp grain_dump.cpp grain_files.cpp lammps_writer.cpp npy.cpp run_files.cpp
            run_folder.cpp vtk_writer.cpp)
target_link_libraries(af_io PUBLIC af_core)
