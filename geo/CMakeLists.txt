# eocal::geo -- frames, the one geo-location model, WGS-84. Depends on nothing of ours.
add_library(eocal_geo
  src/geolocator.cc
  src/sensor_model.cc
  src/terrain_intersection.cc
  src/trajectory.cc
  src/wgs84.cc)
add_library(eocal::geo ALIAS eocal_geo)
set_target_properties(eocal_geo PROPERTIES EXPORT_NAME geo)
target_include_directories(eocal_geo PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(eocal_geo
  PUBLIC Eigen3::Eigen GeographicLib::GeographicLib
  PRIVATE $<BUILD_INTERFACE:eocal_warnings>)
