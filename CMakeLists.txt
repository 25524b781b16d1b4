cmake_minimum_required(VERSION 3.20)
project(VirEnWorkstation VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(VIREN_BUILD_TESTS "Build tests and benchmarks" ON)
option(VIREN_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
# Off for users (a newer compiler's new warning must not break their build); on in CI and in the
# dev preset, so that no warning lands on main.
option(VIREN_WERROR "Treat compiler warnings as errors in VirEn's own targets" OFF)
option(VIREN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (asan preset)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Build-tree layout mirrors the install: bin/ for programs, plugins/ for module plugins.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(VIREN_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
include(GNUInstallDirs)
set(VIREN_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/viren/plugins)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)
set(CMAKE_AUTOUIC ON)

find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui Widgets Concurrent Sql Network Test)
# Debian's VTK 9.1 CMake config refers to MPI::MPI_C: without it the generate step fails far from
# the cause, so a missing MPI is a configure error here.
find_package(MPI REQUIRED COMPONENTS C)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel
             CommonTransforms FiltersCore FiltersGeneral IOXML IOImage IOGeometry IOPLY
             ImagingCore GUISupportQt RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2)
find_package(GDCM REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# libdeflate (Debian libdeflate-dev): fast gzip for the volume formats. No CMake config in 1.14.
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h REQUIRED)
find_library(LIBDEFLATE_LIBRARY deflate REQUIRED)
add_library(libdeflate::libdeflate UNKNOWN IMPORTED)
set_target_properties(libdeflate::libdeflate PROPERTIES IMPORTED_LOCATION "${LIBDEFLATE_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${LIBDEFLATE_INCLUDE_DIR}")
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc photo videoio)
# DICOM networking (C-ECHO, C-FIND, C-GET, C-MOVE, C-STORE) and the study database's header
# reading: DCMTK (Debian libdcmtk-dev). GDCM stays the image reader.
find_package(DCMTK REQUIRED CONFIG)

# Directory-scoped, so they reach only the targets VirEn builds (never the imported libraries).
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(VIREN_WERROR)
  add_compile_options(-Werror)
endif()
add_compile_definitions(VIREN_VERSION="${PROJECT_VERSION}")
if(VIREN_BUILD_FUZZERS)
  # Instrument everything for coverage and sanitizers; only fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VIREN_SANITIZE)
  # Frame pointers for readable stacks; undefined behaviour aborts (a test fails) instead of
  # printing and going on.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/VirenModule.cmake)

add_subdirectory(ui)
add_subdirectory(modules)
add_subdirectory(app)
if(VIREN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
