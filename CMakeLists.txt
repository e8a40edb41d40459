cmake_minimum_required(VERSION 3.25)
project(eocal VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Calibration of an airborne electro-optical platform's installation errors")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EOCAL_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(EOCAL_BUILD_BENCHMARKS "Build the benchmarks in tests/bench/ (not run by ctest)" ON)
option(EOCAL_FUZZ "Build the libFuzzer targets of every reader (clang++; the fuzz preset)" OFF)
# The eocal program allocates with jemalloc on transparent huge pages: a
# 10^5-sighting calibration touches ~120 MB once, and on 4 KiB pages the
# first-touch faults alone cost a third of the run (tests/bench/README.md).
# OFF under the sanitizers, which bring their own allocator.
option(EOCAL_JEMALLOC "Link the eocal program against jemalloc (libjemalloc-dev)" ON)

# The Python module (python/, `import eocal`): on when pybind11 is found.
# Debian's interpreter is preferred: its numpy and pytest are the Debian
# packages the module is built and tested against.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
option(EOCAL_PYTHON "Build the Python module eocal (python/: pybind11, numpy)" ${pybind11_FOUND})
if(EOCAL_PYTHON)
  # The libraries go into the module, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Every target of ours compiles warning-clean under these.
add_library(eocal_warnings INTERFACE)
target_compile_options(eocal_warnings INTERFACE -Wall -Wextra -Wpedantic)

# --- Dependencies: Debian 12 packages (scripts/install-deps.sh installs them) ---
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)       # SHA-256 of the inputs
find_package(nlohmann_json 3 REQUIRED)
find_package(GDAL CONFIG REQUIRED)    # terrain rasters (geolocate --dem)
include(cmake/eocalGeographicLib.cmake)
find_package(PkgConfig REQUIRED)
# FFmpeg's demultiplexer and muxer: the KLV data stream of MPEG-2 transport streams.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
if(EOCAL_JEMALLOC)
  pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
endif()
include(GNUInstallDirs)

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/eocal/version.h @ONLY)

# Bottom up: each module links only what is below it.
add_subdirectory(geo)
add_subdirectory(io)
add_subdirectory(calib)
add_subdirectory(apps)
add_subdirectory(examples/tools)
if(EOCAL_PYTHON)
  add_subdirectory(python)
endif()

# --- Install: the program, the three libraries, their headers, a CMake package ---
install(TARGETS eocal_geo eocal_io eocal_calib EXPORT eocalTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS eocal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY geo/include/ io/include/ calib/include/ ${CMAKE_BINARY_DIR}/generated/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
include(CMakePackageConfigHelpers)
set(EOCAL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/eocal)
install(EXPORT eocalTargets NAMESPACE eocal:: DESTINATION ${EOCAL_CMAKE_DIR})
configure_package_config_file(cmake/eocalConfig.cmake.in
  ${CMAKE_BINARY_DIR}/eocalConfig.cmake INSTALL_DESTINATION ${EOCAL_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/eocalConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/eocalConfig.cmake ${CMAKE_BINARY_DIR}/eocalConfigVersion.cmake
  cmake/eocalGeographicLib.cmake DESTINATION ${EOCAL_CMAKE_DIR})

if(EOCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EOCAL_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
