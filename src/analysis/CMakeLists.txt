# Finger tip, finger spectrum, the fit of beta and the line figures (figs. 4 to 6).
add_library(af_analysis STATIC finger_analysis.cpp finger_shape.cpp fingering.cpp tip_speed.cpp
           power_law_fit.cpp run_data.cpp run_summary.cpp
            field_compare.cpp gnuplot.cpp figure_files.cpp figures.cpp radial_pattern.cpp
            radial_figures.cpp)
target_link_libraries(af_analysis PUBLIC af_core af_io PRIVATE PkgConfig::FFTW3 tomlplusplus::tomlplusplus
                      fmt::fmt)
