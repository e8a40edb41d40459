# The eocal program: one file per sub-command; main only dispatches.
add_executable(eocal
  main.cc
  geolocate_command.cc)
target_link_libraries(eocal PRIVATE eocal::geo eocal::io eocal::calib CLI11::CLI11 eocal_warnings)
