# The eocal program: one file per sub-command; main only dispatches. The
# commands are a library of their own so that the Python module (python/)
# calls the same code the program runs.
add_library(eocal_commands STATIC
  calibrate_command.cc
  calibration_inputs.cc
  compare_command.cc
  geolocate_command.cc
  klv_command.cc
  locate_command.cc
  sightings_command.cc
  model_check_output.cc
  noise_source.cc
  montecarlo_command.cc
  plan_command.cc
  progress_line.cc
  report/calibration_report.cc
  report/gnuplot_chart.cc
  report/html_page.cc
  report/monte_carlo_report.cc
  report_command.cc
  simulate_command.cc
  solve_options.cc
  statistics_output.cc
  term_list.cc
  terrain_options.cc
  validate_command.cc
  verdict_output.cc)
target_include_directories(eocal_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(eocal_commands PUBLIC
  eocal::geo eocal::io eocal::calib CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE eocal_warnings)
add_executable(eocal main.cc)
target_link_libraries(eocal PRIVATE eocal_commands eocal_warnings)
if(EOCAL_JEMALLOC)
  target_sources(eocal PRIVATE jemalloc_options.cc)
  target_link_libraries(eocal PRIVATE PkgConfig::JEMALLOC)
endif()
