# libFuzzer targets, one per reader (configure with the "fuzz" preset: clang++-14).
# ctest runs each for EOCAL_FUZZ_SECONDS on its committed corpus, after
# replaying the corpus and any regression inputs (tests/fuzz/regressions/).
set(EOCAL_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs in ctest")
foreach(t measurements control_points calibration noise scenario prior trajectory sightings accuracy klv klv_ts dem)
  add_executable(${t}_fuzz ${t}_fuzz.cc)
  target_link_libraries(${t}_fuzz PRIVATE eocal::io)
  target_compile_options(${t}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${t}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${t})
  add_test(NAME fuzz/${t}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:${t}_fuzz> ${corpus}
            ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t} ${work} ${EOCAL_FUZZ_SECONDS})
  set_tests_properties(fuzz/${t} PROPERTIES TIMEOUT 600)
endforeach()
