add_library(tc_layers STATIC GdalSource.cpp SyntheticSource.cpp Colormap.cpp)
tc_target_defaults(tc_layers)
target_link_libraries(tc_layers PUBLIC tc_geo PRIVATE PkgConfig::GDAL)
