cmake_minimum_required(VERSION 3.20)
project(terracast VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
option(TC_WERROR "Treat warnings as errors" OFF)
set(TC_SANITIZE "" CACHE STRING "Sanitizer build: thread, address or empty")
if(TC_SANITIZE)
  add_compile_options(-fsanitize=${TC_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${TC_SANITIZE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TcTarget)
# Executables record only the shared libraries they use (so a binary carried to another machine,
# e.g. the GPU device, needs only those).
add_link_options(LINKER:--as-needed)

find_package(glm 0.9.9 CONFIG REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian 12's CMake configs for these are broken (notes/LIBRARIES.md): pkg-config only.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy>=1.5)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib>=2.1)
pkg_check_modules(GDAL REQUIRED IMPORTED_TARGET gdal>=3.6)
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO>=2.1)  # its CMake config is broken (LIBRARIES.md)
find_package(Threads REQUIRED)

add_subdirectory(geo)
add_subdirectory(layers)
add_subdirectory(clipmap)
add_subdirectory(shaders)
add_subdirectory(app)

enable_testing()
add_subdirectory(tests)
