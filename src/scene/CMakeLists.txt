add_library(af_scene STATIC scene_keys.cpp scene_parser.cpp presets.cpp)
target_link_libraries(af_scene PUBLIC af_core tomlplusplus::tomlplusplus)
