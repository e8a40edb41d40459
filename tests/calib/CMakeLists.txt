set(calib_tests bundle correlated_errors correlated_flight noise_components extended_terms model_check term_selection linear_estimator observation_cost observation_kinds sensor_config noise_model calibrate robust validation
  flight_simulation monte_carlo breakdown modern_flight survey_uncertainty term_prior tie_targets circular_error target_uncertainty compare
  flight_order track_residual terrain_uncertainty)
foreach(t ${calib_tests})
  eocal_add_test(NAME calib/${t}_test SOURCES ${t}_test.cc LIBS eocal::calib eocal::io)
  target_include_directories(calib_${t}_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endforeach()
