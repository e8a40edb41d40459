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
target_include_directories(eocal_calib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(eocal_calib
  PUBLIC eocal::geo Ceres::ceres
  PRIVATE eocal_warnings)
