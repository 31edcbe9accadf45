add_library(tc_layers STATIC GdalSource.cpp SyntheticImagery.cpp SyntheticSource.cpp SyntheticCity.cpp Colormap.cpp X11Colours.cpp VectorOverlay.cpp PointPlaces.cpp)
tc_target_defaults(tc_layers)
target_link_libraries(tc_layers PUBLIC tc_geo Threads::Threads PRIVATE PkgConfig::GDAL)
# resolveColormap looks for GMT tables in the repository's data/cpt (scripts/fetch_data.sh).
target_compile_definitions(tc_layers PRIVATE TC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
