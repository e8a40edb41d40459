# Tools that make the bundled example data (see examples/README.md).
add_executable(make_example_flight make_example_flight.cc)
target_link_libraries(make_example_flight PRIVATE eocal::geo eocal::io eocal_warnings)
