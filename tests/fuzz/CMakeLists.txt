# Fuzz targets (issue 11). Each fuzz_<target>.cpp is one target; tests/corpus/<target>/ holds its
# seeds and every input that ever found something.
#  - Every build: fuzz_replay links all targets and the ctests fuzz_corpus_<target> (label unit)
#    run each corpus file through them (gcc, no libFuzzer needed).
#  - -DTC_FUZZ=ON with clang++ (scripts/fuzz.sh): one libFuzzer binary per target,
#    -fsanitize=fuzzer,address,undefined (the whole tree is built with the sanitizers then).
set(TC_FUZZ_TARGETS manifest tile cpt flight sidecar script goto codec)
# What each target links (its reader's library).
set(TC_FUZZ_LIBS_manifest tc_clipmap)
set(TC_FUZZ_LIBS_tile tc_clipmap)
set(TC_FUZZ_LIBS_cpt tc_layers)
set(TC_FUZZ_LIBS_flight tc_geo)
# The sidecar reader and the options model only (not the GL half of tc_render: a shorter build).
set(TC_FUZZ_LIBS_sidecar tc_clipmap tc_draw_text)
set(TC_FUZZ_SOURCES_sidecar ${PROJECT_SOURCE_DIR}/app/render/Sidecar.cpp ${PROJECT_SOURCE_DIR}/app/render/RenderOptions.cpp
                            ${PROJECT_SOURCE_DIR}/app/render/OptionTable.cpp)
# The viewer model and its script language over the render library, without the window, GLFW
# or OpenImageIO (NoImageFiles.cpp; --as-needed drops the unused libraries), so the binary runs
# on the GPU device: scripts/fuzz.sh --bin there.
set(TC_FUZZ_LIBS_script tc_bench)
set(TC_FUZZ_SOURCES_script ${PROJECT_SOURCE_DIR}/app/viewer/ViewerModel.cpp ${PROJECT_SOURCE_DIR}/app/viewer/Script.cpp
                           NoImageFiles.cpp)
set(TC_FUZZ_LIBS_goto tc_geo)
set(TC_FUZZ_LIBS_codec tc_clipmap)

add_library(tc_fuzz_support STATIC FuzzStore.cpp)
tc_target_defaults(tc_fuzz_support)
target_link_libraries(tc_fuzz_support PUBLIC tc_clipmap)

set(_sources)
foreach(t ${TC_FUZZ_TARGETS})
  list(APPEND _sources fuzz_${t}.cpp)
endforeach()
add_executable(fuzz_replay FuzzReplay.cpp ${_sources})
tc_target_defaults(fuzz_replay)
target_link_libraries(fuzz_replay PRIVATE tc_fuzz_support tc_cli)
foreach(t ${TC_FUZZ_TARGETS})
  add_test(NAME fuzz_corpus_${t} COMMAND fuzz_replay ${t} ${PROJECT_SOURCE_DIR}/tests/corpus/${t})
  set_tests_properties(fuzz_corpus_${t} PROPERTIES LABELS unit TIMEOUT 300)
endforeach()

if(TC_FUZZ)
  foreach(t ${TC_FUZZ_TARGETS})
    add_executable(fuzz_${t} fuzz_${t}.cpp ${TC_FUZZ_SOURCES_${t}})
    tc_target_defaults(fuzz_${t})
    target_compile_definitions(fuzz_${t} PRIVATE TC_FUZZ_LIBFUZZER)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${t} PRIVATE ${TC_FUZZ_LIBS_${t}})
    if(t STREQUAL script)
      target_link_options(fuzz_${t} PRIVATE -Wl,--as-needed)
    endif()
    if(t STREQUAL tile OR t STREQUAL script)
      target_link_libraries(fuzz_${t} PRIVATE tc_fuzz_support)  # they write small stores
    endif()
  endforeach()
endif()
