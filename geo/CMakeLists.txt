add_library(tc_geo STATIC Georef.cpp Camera.cpp Flight.cpp Goto.cpp AtomicFile.cpp InputFile.cpp Number.cpp Globe.cpp Proj.cpp)
tc_target_defaults(tc_geo)
target_link_libraries(tc_geo PUBLIC glm::glm PRIVATE PkgConfig::GEOGRAPHICLIB PkgConfig::PROJ)
