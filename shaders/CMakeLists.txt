# Shaders are embedded into the binary (so a built terracast runs from anywhere, e.g. on the GPU
# device) and resolved by name; "#include "x.glsl"" lines are expanded by the host. ShaderEnums.h
# is C++ and GLSL alike: RenderOptions.h and Colormap.h include it, raycast.comp too.
set(TC_SHADER_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/raycast.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/composite.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/viewshed.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/ShaderEnums.h
  ${CMAKE_CURRENT_SOURCE_DIR}/params.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/tiles.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/lod.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/refine.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/traversal.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/globe.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/holes.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/colormap.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/colorlayer.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shade.glsl
)
string(REPLACE ";" "|" TC_SHADER_LIST "${TC_SHADER_FILES}")
set(TC_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedShaders.cpp)
add_custom_command(
  OUTPUT ${TC_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${TC_SHADER_CPP} "-DFILES=${TC_SHADER_LIST}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${TC_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding shaders" VERBATIM)
add_library(tc_shaders STATIC ${TC_SHADER_CPP})
target_include_directories(tc_shaders PUBLIC ${PROJECT_SOURCE_DIR})
