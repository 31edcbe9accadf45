add_library(tc_clipmap STATIC Codec.cpp Crc32.cpp Manifest.cpp Store.cpp PyramidBuilder.cpp ColorLayer.cpp StoreDirectory.cpp Residency.cpp TileLoader.cpp ClipmapCache.cpp SyntheticGlobal.cpp)
tc_target_defaults(tc_clipmap)
target_link_libraries(tc_clipmap PUBLIC tc_layers tc_geo Threads::Threads PRIVATE PkgConfig::ZSTD PkgConfig::LERC PkgConfig::ZLIB)
