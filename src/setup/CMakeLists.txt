# The resolved setup: a scene's modes, lengths, stiffness, contact law, gas grid and gas
# parameters, from its SceneDef (resolve_scene). Above grains/, gas/ and scene/, below coupling/.
add_library(af_setup STATIC setup.cpp)
target_link_libraries(af_setup PUBLIC af_grains af_gas af_domain af_scene)
