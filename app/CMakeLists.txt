add_library(tc_render STATIC render/EglContext.cpp render/ShaderProgram.cpp render/RayCaster.cpp render/GlTileSink.cpp render/DisplayTransform.cpp
                             render/ImageFiles.cpp)
tc_target_defaults(tc_render)
target_link_libraries(tc_render PUBLIC tc_clipmap tc_layers tc_geo PkgConfig::EPOXY
                                PRIVATE tc_shaders PkgConfig::OIIO PkgConfig::OCIO)

add_subdirectory(reference)

add_executable(terracast cli/main.cpp cli/BuildCommand.cpp cli/InfoCommand.cpp cli/RenderCommand.cpp
                         cli/Args.cpp cli/RenderArgs.cpp cli/FlightCommands.cpp cli/BenchCommand.cpp
                         viewer/ViewCommand.cpp viewer/Sidecar.cpp)
tc_target_defaults(terracast)
target_link_libraries(terracast PRIVATE tc_render tc_refcast tc_clipmap tc_layers tc_geo glfw)

add_executable(tc-bench bench/BenchSpine.cpp cli/Args.cpp cli/RenderArgs.cpp cli/BenchCommand.cpp)
tc_target_defaults(tc-bench)
target_link_libraries(tc-bench PRIVATE tc_render tc_refcast tc_clipmap tc_layers tc_geo)
