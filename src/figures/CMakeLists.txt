# The paper's figures as one call (`aerofrac figures` and the end of `aerofrac sweep`): the line
# figures of analysis/ and the renderer's density and pressure montages.
add_library(af_figures STATIC make_figures.cpp)
target_link_libraries(af_figures PUBLIC af_analysis af_render PRIVATE af_version fmt::fmt)
