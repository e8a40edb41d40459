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
# Debian ships GeographicLib with a Find module, not a config package.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION "${GeographicLib_LIBRARIES}"
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}")
endif()

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/eocal/version.h @ONLY)

# Bottom up: each module links only what is below it.
add_subdirectory(geo)
add_subdirectory(io)
add_subdirectory(calib)
add_subdirectory(apps)
add_subdirectory(examples/tools)

if(EOCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
