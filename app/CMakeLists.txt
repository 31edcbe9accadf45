add_library(tc_render STATIC render/EglContext.cpp render/ShaderProgram.cpp render/RayCaster.cpp render/RayCasterParams.cpp
                             render/ShaderParams.cpp render/GpuLayer.cpp render/RenderOptions.cpp render/OptionTable.cpp render/Sidecar.cpp render/GlTileSink.cpp render/DisplayTransform.cpp
                             render/ImageFiles.cpp render/VideoFile.cpp render/CameraGround.cpp render/CentreHit.cpp render/GlobeFrame.cpp
                             render/Footprint.cpp render/StoreStack.cpp render/CpuCaster.cpp
                             render/FrameFurniture.cpp)
tc_target_defaults(tc_render)
target_link_libraries(tc_render PUBLIC tc_draw tc_clipmap tc_layers tc_geo PkgConfig::EPOXY
                                PRIVATE tc_shaders PkgConfig::OIIO PkgConfig::OCIO PkgConfig::GDAL)

add_subdirectory(reference)

# Dear ImGui (Debian libimgui-dev: headers and libimgui.a) with its GLFW and OpenGL 3 backends,
# which Debian ships as example sources (scripts/setup.sh keeps a copy in .deps/ when a minimal
# image dropped /usr/share/doc). Third-party code: compiled without our warning flags.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_path(TC_IMGUI_BACKENDS imgui_impl_glfw.cpp PATHS /usr/share/doc/libimgui-dev/examples/backends
          ${PROJECT_SOURCE_DIR}/.deps/imgui-backends NO_DEFAULT_PATH REQUIRED)
add_library(tc_imgui STATIC ${TC_IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${TC_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(tc_imgui PUBLIC /usr/include/imgui /usr/include/imgui/backends)
target_link_libraries(tc_imgui PUBLIC PkgConfig::IMGUI glfw ${CMAKE_DL_LIBS})
if(TC_SANITIZE)
  # Dear ImGui's OpenGL loader (imgui_impl_opengl3_loader.h, Debian's copy, not ours) indexes one
  # past its function table by design: UBSan's bounds check stops the viewer there.
  target_compile_options(tc_imgui PRIVATE -fno-sanitize=undefined)
endif()

# Drawing on the CPU (a canvas, Dear ImGui's pixel font from its atlas) and the map furniture
# (legend, scale bar, north arrow, read-out) laid out once for renders and the viewer.
# The furniture's words (parts, notations, positions, placemark lists) apart: the options model
# needs them, not the font (the sidecar's fuzz target links only this).
add_library(tc_draw_text STATIC draw/FurnitureText.cpp)
tc_target_defaults(tc_draw_text)
target_link_libraries(tc_draw_text PUBLIC tc_geo PRIVATE PkgConfig::GEOGRAPHICLIB)
add_library(tc_draw STATIC draw/Canvas.cpp draw/Furniture.cpp)
tc_target_defaults(tc_draw)
target_link_libraries(tc_draw PUBLIC tc_draw_text tc_layers tc_geo PRIVATE PkgConfig::IMGUI PkgConfig::GEOGRAPHICLIB)

# Plots (Pareto scatter of frame time against error) drawn on the CPU with Dear ImGui's font atlas
# for text (no GL, no ImGui context) and written as PNG: no tc_render, so plotting tools and tests
# need no GPU stack.
add_library(tc_plot STATIC cli/ParetoPlot.cpp)
tc_target_defaults(tc_plot)
target_link_libraries(tc_plot PUBLIC tc_geo PRIVATE tc_draw PkgConfig::OIIO PkgConfig::IMGUI)

# The version (git describe), regenerated each build, rewritten only when it changes.
add_custom_target(tc_version BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/app/cli/Version.h
                  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DBASE=${PROJECT_VERSION}
                          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/app/cli/Version.h -P ${PROJECT_SOURCE_DIR}/cmake/Version.cmake)

# The commands that need no GDAL, OpenImageIO or GLFW: bench (flights; views, shading, refine)
# and the synthetic builder, with their camera sets read from assets/bench/ at run time.
add_library(tc_bench STATIC cli/Args.cpp cli/BenchCommand.cpp cli/BuildSynthetic.cpp bench/BenchViewSet.cpp
                            bench/BenchViews.cpp bench/BenchShading.cpp bench/BenchLayers.cpp bench/BenchRefine.cpp bench/RefineQuality.cpp bench/BenchSweep.cpp
                            bench/Extremes.cpp bench/BenchExtremes.cpp bench/BenchSoak.cpp bench/BenchCpu.cpp bench/BenchViewshed.cpp)
tc_target_defaults(tc_bench)
target_compile_definitions(tc_bench PRIVATE TC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tc_bench PUBLIC tc_render tc_refcast tc_clipmap tc_layers tc_geo tc_measure_gl)

# Measurement on the terrain (issue 16): line of sight, elevation profiles.
add_library(tc_measure STATIC measure/Ground.cpp measure/LineOfSight.cpp measure/Profile.cpp measure/Viewshed.cpp
                              measure/ViewshedTiff.cpp)
tc_target_defaults(tc_measure)
target_link_libraries(tc_measure PUBLIC tc_clipmap tc_geo PRIVATE PkgConfig::GEOGRAPHICLIB PkgConfig::GDAL)
# The viewshed on the GPU (shaders/viewshed.comp through EGL).
add_library(tc_measure_gl STATIC measure/ViewshedGl.cpp)
tc_target_defaults(tc_measure_gl)
target_link_libraries(tc_measure_gl PUBLIC tc_measure PRIVATE tc_render tc_shaders PkgConfig::EPOXY)

# The commands (CLI11 command line, the options model's CLI/JSON faces) and the viewer (app/viewer:
# model, script, HUD, window loop; app/viewer includes app/cli headers, never the reverse): linked by the binary
# and the tests.
add_library(tc_cli STATIC cli/CommandLine.cpp cli/Commands.cpp cli/BuildCommand.cpp cli/InfoCommand.cpp
                          cli/RenderCommand.cpp cli/FlightCommands.cpp cli/MeasureCommands.cpp viewer/ViewCommand.cpp
                          viewer/ViewerModel.cpp viewer/Script.cpp viewer/Hud.cpp)
tc_target_defaults(tc_cli)
add_dependencies(tc_cli tc_version)
target_include_directories(tc_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(tc_cli PUBLIC tc_measure tc_measure_gl tc_plot tc_bench tc_render tc_refcast tc_clipmap tc_layers tc_geo glfw tc_imgui)

add_executable(terracast cli/main.cpp)
tc_target_defaults(terracast)
target_link_libraries(terracast PRIVATE tc_cli)

# The device build: the same program (command line and commands from the same sources) with
# app/bench/DeviceCommands.cpp's table, linking no GDAL, OpenImageIO or GLFW, so that its
# shared-library closure travels to the GPU device (scripts/device_bundle.sh).
add_executable(terracast-device cli/main.cpp cli/CommandLine.cpp bench/DeviceCommands.cpp)
tc_target_defaults(terracast-device)
add_dependencies(terracast-device tc_version)
target_include_directories(terracast-device PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(terracast-device PRIVATE tc_bench)
set_source_files_properties(render/CpuCaster.cpp PROPERTIES COMPILE_OPTIONS "-O3")
