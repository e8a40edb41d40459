find_package(GTest REQUIRED)
include(GoogleTest)

# eocal_add_test(NAME module/name_test SOURCES ... LIBS ...): one GoogleTest
# executable, its cases registered with ctest as module/name_test.Case.
function(eocal_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  string(REPLACE "/" "_" target ${T_NAME})
  add_executable(${target} ${T_SOURCES})
  target_link_libraries(${target} PRIVATE ${T_LIBS} GTest::gmock GTest::gtest GTest::gtest_main eocal_warnings)
  target_compile_definitions(${target} PRIVATE
    EOCAL_BINARY="$<TARGET_FILE:eocal>"
    EOCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EOCAL_MAKE_EXAMPLE_FLIGHT="$<TARGET_FILE:make_example_flight>")
  gtest_discover_tests(${target} TEST_PREFIX "${T_NAME}." DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
endfunction()

add_subdirectory(geo)
add_subdirectory(io)
add_subdirectory(calib)
add_subdirectory(apps)
if(EOCAL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The installed package, used by another project (examples/library_use).
add_test(NAME install/library_use
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/library_use_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          "${CMAKE_CXX_FLAGS}")
set_tests_properties(install/library_use PROPERTIES TIMEOUT 300)

# The reports, rendered in headless Chromium (screenshots in build/report/).
add_test(NAME report/headless_chromium
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/report/headless_chromium_test.sh
          $<TARGET_FILE:eocal> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/report)
set_tests_properties(report/headless_chromium PROPERTIES TIMEOUT 600)

# Every command on the bundled examples, byte for byte: the SHA-256 of each
# output, standard output and error against tests/golden/expected.sha256
# (bash tests/golden/run_examples.sh build/apps/eocal . build/golden --update
# rewrites it when a change of output is meant).
add_test(NAME golden/examples
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/golden/run_examples.sh $<TARGET_FILE:eocal> ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/golden)
set_tests_properties(golden/examples PROPERTIES TIMEOUT 300)

# No function in calib/ over 80 lines (the size the pipeline's stages keep
# to): scripts/function_lengths.py names any that grows past it.
add_test(NAME lint/calib_function_lengths
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/function_lengths.py --limit 80 ${PROJECT_SOURCE_DIR}/calib)

# docs/ describes every key and column the readers accept, every term,
# quantity, command and option (tests/docs/docs_cover_the_readers.py).
add_test(NAME docs/cover_the_readers
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/docs/docs_cover_the_readers.py ${PROJECT_SOURCE_DIR})

# The Python module (python/): pytest over tests/python with the built
# package, and the installed package imported from a clean prefix.
if(EOCAL_PYTHON)
  add_test(NAME python/pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python/pytest PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;EOCAL_BINARY=$<TARGET_FILE:eocal>;EOCAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_test(NAME install/python_module
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/python_module_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${Python_EXECUTABLE} ${EOCAL_PYTHON_INSTALL_DIR})
  set_tests_properties(install/python_module PROPERTIES TIMEOUT 300)
endif()
