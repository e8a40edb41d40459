# A program of someone else's that links the installed eocal libraries:
#   cmake -S examples/library_use -B build-use -DCMAKE_PREFIX_PATH=/where/eocal/is/installed
cmake_minimum_required(VERSION 3.25)
project(eocal_library_use LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(eocal 0.1 REQUIRED)
add_executable(geolocate_one geolocate_one.cc)
target_link_libraries(geolocate_one PRIVATE eocal::geo eocal::io)
