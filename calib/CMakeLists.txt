# eocal::calib -- estimators, observability, validation, simulation. Depends on eocal::geo.
# The estimators arrive with the calibration issue; for now the module holds
# the Ceres set-up that every program using it shares.
add_library(eocal_calib
  src/calibrate.cc
  src/ceres_logging.cc
  src/linear_estimator.cc
  src/noise_model.cc
  src/fisher_information.cc
  src/flight_plan.cc
  src/flight_simulation.cc
  src/monte_carlo.cc
  src/nonlinear_estimator.cc
  src/observability.cc
  src/simulation.cc
  src/validation.cc)
add_library(eocal::calib ALIAS eocal_calib)
set_target_properties(eocal_calib PROPERTIES EXPORT_NAME calib)
target_include_directories(eocal_calib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(eocal_calib
  PUBLIC eocal::geo Ceres::ceres
  PRIVATE $<BUILD_INTERFACE:eocal_warnings>)
