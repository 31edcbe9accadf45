# ctest labels: `unit` needs no GPU; `gpu` needs an OpenGL 4.5 context through EGL (Mesa
# llvmpipe in CI). Tests read the real data fetched by scripts/fetch_data.sh and stores the
# `stores` fixture builds from it.
set(TC_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
set(TC_STORE_DIR ${CMAKE_BINARY_DIR}/test-stores)

function(tc_test name label)
  add_executable(${name} ${ARGN})
  tc_target_defaults(${name})
  target_compile_definitions(${name} PRIVATE TC_DATA_DIR="${TC_DATA_DIR}" TC_STORE_DIR="${TC_STORE_DIR}"
                                             TC_TERRACAST="$<TARGET_FILE:terracast>"
                                             TC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS ${label} FIXTURES_REQUIRED stores TIMEOUT 900)
endfunction()

add_test(NAME stores_fixture
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_test_stores.sh $<TARGET_FILE:terracast> ${TC_DATA_DIR}
                 ${TC_STORE_DIR})
set_tests_properties(stores_fixture PROPERTIES FIXTURES_SETUP stores LABELS "unit;gpu")

tc_test(test_pyramid unit test_pyramid.cpp)
target_link_libraries(test_pyramid PRIVATE tc_clipmap)
tc_test(test_frames unit test_frames.cpp)
target_link_libraries(test_frames PRIVATE tc_clipmap tc_geo tc_refcast PkgConfig::GEOGRAPHICLIB)
tc_test(test_cli unit test_cli.cpp)
target_link_libraries(test_cli PRIVATE tc_clipmap)
target_compile_definitions(test_cli PRIVATE TC_TERRACAST_DEVICE="$<TARGET_FILE:terracast-device>")
add_dependencies(test_cli terracast terracast-device)
tc_test(test_cpu_reference unit test_cpu_reference.cpp)
target_link_libraries(test_cpu_reference PRIVATE tc_refcast tc_clipmap)
tc_test(test_cpu_lod unit test_cpu_lod.cpp)
target_link_libraries(test_cpu_lod PRIVATE tc_refcast tc_clipmap)
tc_test(test_cpu_backend gpu test_cpu_backend.cpp)
target_link_libraries(test_cpu_backend PRIVATE tc_render tc_clipmap)
add_dependencies(test_cpu_backend terracast)
tc_test(test_gpu_reference gpu test_gpu_reference.cpp)
target_link_libraries(test_gpu_reference PRIVATE tc_render tc_refcast tc_clipmap PkgConfig::OIIO)
tc_test(test_golden gpu test_golden.cpp)
target_link_libraries(test_golden PRIVATE tc_render tc_clipmap PkgConfig::OIIO)
tc_test(test_clipmap_cache unit test_clipmap_cache.cpp)
target_link_libraries(test_clipmap_cache PRIVATE tc_clipmap)
tc_test(test_streaming gpu test_streaming.cpp)
target_link_libraries(test_streaming PRIVATE tc_render tc_refcast tc_clipmap)
# These build their own stores: no need for the real-data fixture (and the TSan build has no
# terracast binary to make it).
set_tests_properties(test_pyramid test_cpu_reference test_cpu_lod test_clipmap_cache PROPERTIES FIXTURES_REQUIRED "")
tc_test(test_flight gpu test_flight.cpp)  # the budget case opens an EGL context
target_link_libraries(test_flight PRIVATE tc_geo tc_render)
add_dependencies(test_flight terracast)
tc_test(test_colormap unit test_colormap.cpp)
target_link_libraries(test_colormap PRIVATE tc_layers)
set_tests_properties(test_colormap PROPERTIES FIXTURES_REQUIRED "")
tc_test(test_plot unit test_plot.cpp)  # Pareto plots drawn on the CPU, PNG through OIIO
target_link_libraries(test_plot PRIVATE tc_plot PkgConfig::OIIO)
set_tests_properties(test_plot PROPERTIES FIXTURES_REQUIRED "")
tc_test(test_color_layer gpu test_color_layer.cpp)
target_link_libraries(test_color_layer PRIVATE tc_render tc_clipmap)
tc_test(test_layer_stack gpu test_layer_stack.cpp)
target_link_libraries(test_layer_stack PRIVATE tc_render tc_clipmap)
tc_test(test_dense_reference unit test_dense_reference.cpp)  # the dense reference: skip = march
target_link_libraries(test_dense_reference PRIVATE tc_bench)
tc_test(test_accuracy gpu test_accuracy.cpp)
target_link_libraries(test_accuracy PRIVATE tc_bench)
add_dependencies(test_accuracy terracast)  # bench sweep --from-csv through the binary
tc_test(test_refine gpu test_refine.cpp)
target_link_libraries(test_refine PRIVATE tc_render tc_refcast tc_clipmap)
tc_test(test_goto unit test_goto.cpp)
target_link_libraries(test_goto PRIVATE tc_geo PkgConfig::GEOGRAPHICLIB)
set_tests_properties(test_goto PROPERTIES FIXTURES_REQUIRED "")
tc_test(test_viewer gpu test_viewer.cpp)  # runs terracast view under xvfb-run (Mesa GLX)
target_link_libraries(test_viewer PRIVATE tc_render tc_clipmap tc_geo PkgConfig::OIIO)
target_link_libraries(test_viewer PRIVATE tc_cli)
add_dependencies(test_viewer terracast)
tc_test(test_options gpu test_options.cpp)  # the options table through the real binary (renders on llvmpipe)
target_link_libraries(test_options PRIVATE tc_cli)
add_dependencies(test_options terracast)
tc_test(test_script gpu test_script.cpp)  # the viewer's script interpreter on an EGL context, no window
target_link_libraries(test_script PRIVATE tc_cli)
tc_test(test_render_options gpu test_render_options.cpp)  # terracast render's options, on its pixels
target_link_libraries(test_render_options PRIVATE tc_render tc_refcast tc_clipmap PkgConfig::OIIO)
add_dependencies(test_render_options terracast)
tc_test(test_orientation gpu test_orientation.cpp)  # south-up rasters, the antimeridian
target_link_libraries(test_orientation PRIVATE tc_render tc_refcast tc_clipmap PkgConfig::OIIO PkgConfig::GDAL)
add_dependencies(test_orientation terracast)
tc_test(test_shader_params gpu test_shader_params.cpp)
target_link_libraries(test_shader_params PRIVATE tc_render tc_clipmap)
tc_test(test_globe_gpu gpu test_globe_gpu.cpp)  # issue 12: the globe on the GPU against formulas
target_link_libraries(test_globe_gpu PRIVATE tc_render tc_refcast tc_clipmap tc_layers tc_geo PkgConfig::GEOGRAPHICLIB)
tc_test(test_store_stack gpu test_store_stack.cpp)  # issue 12: several stores on one globe
target_link_libraries(test_store_stack PRIVATE tc_render tc_clipmap tc_layers tc_geo PkgConfig::GDAL)
tc_test(test_stack_reference gpu test_stack_reference.cpp)  # the stack against a CPU reference of the composite surface
target_link_libraries(test_stack_reference PRIVATE tc_render tc_refcast tc_clipmap tc_layers tc_geo PkgConfig::GEOGRAPHICLIB)
tc_test(test_codec unit test_codec.cpp)  # issue 13: compressed tiles
target_link_libraries(test_codec PRIVATE tc_clipmap tc_layers tc_geo)
tc_test(test_mosaic gpu test_mosaic.cpp)  # issue 13: a store from the tiles of one grid
target_link_libraries(test_mosaic PRIVATE tc_render tc_clipmap tc_layers tc_geo PkgConfig::GDAL)
tc_test(test_vertical_datum gpu test_vertical_datum.cpp)  # issue 13: geoid and ellipsoid heights, EGM96 through PROJ
target_link_libraries(test_vertical_datum PRIVATE tc_render tc_clipmap tc_layers tc_geo PkgConfig::GDAL)
tc_test(test_any_crs gpu test_any_crs.cpp)  # issue 13: national grids through PROJ against GDAL's transform
target_link_libraries(test_any_crs PRIVATE tc_render tc_clipmap tc_layers tc_geo PkgConfig::GDAL PkgConfig::GEOGRAPHICLIB)
tc_test(test_extremes gpu test_extremes.cpp)  # issue 11: extreme cameras against the CPU reference
target_link_libraries(test_extremes PRIVATE tc_bench tc_render tc_refcast tc_clipmap tc_layers)
# The fuzz targets' corpus replays (fuzz_corpus_*, label unit); the libFuzzer binaries with -DTC_FUZZ=ON.
add_subdirectory(fuzz)
tc_test(test_hostile_files unit test_hostile_files.cpp)  # issue 11, the writing side (runs the binary)
target_link_libraries(test_hostile_files PRIVATE tc_clipmap)
add_dependencies(test_hostile_files terracast)
tc_test(test_hostile_files_gpu gpu test_hostile_files_gpu.cpp)  # issue 11: full disk while rendering (llvmpipe)
add_dependencies(test_hostile_files_gpu terracast)
tc_test(test_hostile_stores gpu test_hostile_stores.cpp)  # hostile files through the binary (two cases open EGL)
target_link_libraries(test_hostile_stores PRIVATE tc_clipmap PkgConfig::GDAL)
add_dependencies(test_hostile_stores terracast)
tc_test(test_hostile_numbers gpu test_hostile_numbers.cpp)  # issue 11: numbers, cameras, the viewer's bad lines
target_link_libraries(test_hostile_numbers PRIVATE tc_cli PkgConfig::GEOGRAPHICLIB)
add_dependencies(test_hostile_numbers terracast)
tc_test(test_x11_colours unit test_x11_colours.cpp)  # issue 11 #14: every X11 colour name
target_link_libraries(test_x11_colours PRIVATE tc_layers)
set_tests_properties(test_x11_colours PROPERTIES FIXTURES_REQUIRED "")
tc_test(test_ray_geometry gpu test_ray_geometry.cpp)  # issue 11 #14-#16, #18: seams, regional edges, active area, walls
target_link_libraries(test_ray_geometry PRIVATE tc_render tc_refcast tc_clipmap)
if(TC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # gcc 12's -Wmaybe-uninitialized gives false positives inside libstdc++'s <regex> when the
  # sanitizers change inlining; the same files are clean, warnings as errors, in the normal build.
  set_source_files_properties(test_render_options.cpp test_hostile_stores.cpp PROPERTIES COMPILE_OPTIONS
                                                                                          -Wno-maybe-uninitialized)
endif()
tc_test(test_globe_reference unit test_globe_reference.cpp)  # issue 12: the globe's CPU reference
target_link_libraries(test_globe_reference PRIVATE tc_refcast tc_clipmap tc_geo PkgConfig::GEOGRAPHICLIB)
tc_test(test_curved_reference unit test_curved_reference.cpp)  # the curved flat frame's CPU reference
target_link_libraries(test_curved_reference PRIVATE tc_refcast tc_clipmap tc_geo PkgConfig::GEOGRAPHICLIB)
tc_test(test_los unit test_los.cpp)  # issue 16: line of sight against a brute force on the real SRTM3 and the horizon
target_link_libraries(test_los PRIVATE tc_measure tc_clipmap tc_geo PkgConfig::GDAL PkgConfig::GEOGRAPHICLIB)
tc_test(test_vector_layer unit test_vector_layer.cpp)  # issue 16: vector layers against GDAL's rasterizer, the mix in linear light
target_link_libraries(test_vector_layer PRIVATE tc_clipmap tc_layers tc_geo PkgConfig::GDAL PkgConfig::OIIO)
add_dependencies(test_vector_layer terracast)
tc_test(test_output_formats unit test_output_formats.cpp)  # issue 16: -o as PNG, JPEG, TIFF, EXR
target_link_libraries(test_output_formats PRIVATE PkgConfig::OIIO)
add_dependencies(test_output_formats terracast)
tc_test(test_viewshed_gpu gpu test_viewshed_gpu.cpp)  # issue 16: the GPU viewshed against the CPU's
target_link_libraries(test_viewshed_gpu PRIVATE tc_measure_gl tc_render tc_clipmap)
tc_test(test_viewshed unit test_viewshed.cpp)  # issue 16: viewshed against lineOfSight and gdal_viewshed
target_link_libraries(test_viewshed PRIVATE tc_measure tc_clipmap tc_layers tc_geo PkgConfig::GDAL)
tc_test(test_furniture unit test_furniture.cpp)  # map furniture laid out and painted on the CPU
target_link_libraries(test_furniture PRIVATE tc_draw tc_layers tc_geo PkgConfig::GEOGRAPHICLIB)
set_tests_properties(test_furniture PROPERTIES FIXTURES_REQUIRED "")
tc_test(test_furniture_render unit test_furniture_render.cpp)  # issue 16: furniture on real renders (CPU backend)
target_link_libraries(test_furniture_render PRIVATE tc_measure tc_render tc_clipmap PkgConfig::OIIO PkgConfig::GEOGRAPHICLIB)
add_dependencies(test_furniture_render terracast)
