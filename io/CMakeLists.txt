# eocal::io -- files: CSV and YAML readers and writers, atomic output. Depends on eocal::geo.
add_library(eocal_io
  src/atomic_file.cc
  src/calibration_file.cc
  src/control_points.cc
  src/file_digest.cc
  src/klv.cc
  src/klv_file.cc
  src/klv_sightings.cc
  src/klv_writer.cc
  src/geojson_writer.cc
  src/csv_reader.cc
  src/csv_row.cc
  src/dem_file.cc
  src/dem_writer.cc
  src/events_file.cc
  src/geolocate_file.cc
  src/measurements.cc
  src/noise_file.cc
  src/number.cc
  src/prior_file.cc
  src/scenario_file.cc
  src/sightings_file.cc
  src/targets_file.cc
  src/located_targets_file.cc
  src/text.cc
  src/trajectory_file.cc
  src/accuracy_file.cc
  src/trajectory_writer.cc
  src/truth_file.cc
  src/yaml_reader.cc)
add_library(eocal::io ALIAS eocal_io)
set_target_properties(eocal_io PROPERTIES EXPORT_NAME io)
target_include_directories(eocal_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(eocal_io
  PUBLIC eocal::geo yaml-cpp Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto GDAL::GDAL PkgConfig::LIBAV $<BUILD_INTERFACE:eocal_warnings>)
