# The scene's geometry as data: the grains' wall primitives, the gas grid's face table, the
# distance from the source (channel and radial cell). Above grains/ and gas/, below setup/.
add_library(af_domain STATIC domain.cpp)
target_link_libraries(af_domain PUBLIC af_grains af_gas)
