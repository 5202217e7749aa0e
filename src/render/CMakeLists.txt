# The renderer: OSMesa (llvmpipe) with GLSL 330 core shaders, libpng, FreeType, toml++ (montage).
#
# Never link libGL here or in anything that links af_render: libOSMesa exports the gl* entry
# points itself, and with libGL also linked the calls resolve to libGL's dispatch table, which
# has no current context; then nothing renders and no error is reported.

# The shaders are real files in shaders/; a small script turns them into a header of raw string
# literals at build time, re-run whenever a shader (or the script) changes.
set(AF_SHADER_DIR ${PROJECT_SOURCE_DIR}/shaders)
file(GLOB AF_SHADER_FILES CONFIGURE_DEPENDS ${AF_SHADER_DIR}/*.vert ${AF_SHADER_DIR}/*.frag)
set(AF_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/render/shaders_embedded.hpp)
add_custom_command(
  OUTPUT ${AF_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUT=${AF_SHADER_HEADER} "-DSHADERS=${AF_SHADER_FILES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${AF_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

add_library(af_render STATIC
  colormap.cpp
  font.cpp
  frame_decor.cpp
  frame_series.cpp
  gl_renderer.cpp
  image.cpp
  layout.cpp
  montage.cpp
  movie.cpp
  png_io.cpp
  ${AF_SHADER_HEADER})
target_include_directories(af_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(af_render
  PUBLIC af_core af_io
  PRIVATE PkgConfig::OSMESA PNG::PNG Freetype::Freetype tomlplusplus::tomlplusplus)
