# eocal::calib -- estimators, observability, validation, simulation. Depends on eocal::geo.
# The estimators arrive with the calibration issue; for now the module holds
# the Ceres set-up that every program using it shares.
add_library(eocal_calib
  src/ceres_logging.cc)
add_library(eocal::calib ALIAS eocal_calib)
target_include_directories(eocal_calib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(eocal_calib
  PUBLIC eocal::geo Ceres::ceres
  PRIVATE eocal_warnings)
