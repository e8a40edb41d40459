# Benchmarks: built by default, never run by ctest. See README.md for the
# figures and the commands that produced them.
find_package(benchmark REQUIRED)

add_executable(bench_model bench_model.cc)
target_link_libraries(bench_model PRIVATE eocal::geo benchmark::benchmark_main eocal_warnings)

# Writes a measurements file of N synthetic rows for the file-to-file timing.
add_executable(make_bench_measurements make_bench_measurements.cc)
target_link_libraries(make_bench_measurements PRIVATE eocal::geo eocal::io eocal_warnings)

add_executable(bench_calibrate bench_calibrate.cc)
target_link_libraries(bench_calibrate PRIVATE eocal::calib eocal::io benchmark::benchmark_main eocal_warnings)
target_compile_definitions(bench_calibrate PRIVATE EOCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# bench_flight.h shares the tests' synthetic flights' noise (tests/calib/synthetic.h).
target_include_directories(bench_calibrate PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# Writes a calibration flight of N sightings for timing the whole process.
add_executable(make_bench_calibration make_bench_calibration.cc)
target_link_libraries(make_bench_calibration PRIVATE eocal::calib eocal::io eocal_warnings)
target_include_directories(make_bench_calibration PRIVATE ${PROJECT_SOURCE_DIR}/tests)

add_executable(bench_target_uncertainty bench_target_uncertainty.cc)
target_link_libraries(bench_target_uncertainty PRIVATE eocal::calib benchmark::benchmark_main eocal_warnings)

# Writes a 200 Hz SBET and events over it for timing `eocal sightings`.
add_executable(make_bench_trajectory make_bench_trajectory.cc)
target_link_libraries(make_bench_trajectory PRIVATE eocal::geo eocal::io eocal_warnings)

# One geolocate row in memory: the libraries' floor beside eocal's whole row.
add_executable(bench_geolocate_row bench_geolocate_row.cc)
target_link_libraries(bench_geolocate_row PRIVATE eocal::geo eocal::io benchmark::benchmark_main eocal_warnings)

# Writes N ST 0601 packets as raw KLV and as a TS for timing `eocal klv`.
add_executable(make_bench_klv make_bench_klv.cc)
target_link_libraries(make_bench_klv PRIVATE eocal::io eocal_warnings)

# Writes a W x W terrain GeoTIFF and N angle-only sightings of it for timing `geolocate --dem`.
add_executable(make_bench_dem make_bench_dem.cc)
target_link_libraries(make_bench_dem PRIVATE eocal::geo eocal::io GDAL::GDAL eocal_warnings)
