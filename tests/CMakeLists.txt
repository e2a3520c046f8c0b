# Every tests/**/*_test.cpp is one gtest program; its tests are registered with ctest.
include(GoogleTest)
file(GLOB_RECURSE DISSEL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER DISSEL_TEST_SOURCES EXCLUDE REGEX "/fuzz/|/bench/")
# The CLI and report tests run the dissel program: built with it only.
if(NOT TARGET dissel_cli)
  list(FILTER DISSEL_TEST_SOURCES EXCLUDE REGEX "/cli/cli_test\\.cpp$|/report/report_test\\.cpp$")
endif()
add_library(dissel_test_support INTERFACE)
target_compile_definitions(dissel_test_support INTERFACE
  DISSEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DISSEL_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
target_include_directories(dissel_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
# The tests that build a potential-flow hull take a coarser mesh of it under the sanitizers
# (support/hull_test_ships.h).
if(DISSEL_SANITIZE)
  target_compile_definitions(dissel_test_support INTERFACE DISSEL_TEST_UNDER_SANITIZERS)
endif()
# The test programs whose own units instantiate the numerics they test (the hull pressure
# integrals, the panel and lattice solvers, the simulator for other scalar types, from the
# library's headers) keep the build type's optimisation when DISSEL_DRIVER_CXX_FLAGS lowers
# it for the rest: at -O0 under the sanitizers they ran 3.5-10 times slower (measured
# 2026-12-21, docs/performance.md), where the others ran as before.
set(DISSEL_NUMERIC_TESTS dissel_hull_test free_motion_test panel_added_mass_test double_body_test lifting_surface_test
    rudder_test submerged_body_test rudder_inflow_test kvlcc2_test symmetry_test)
# With DISSEL_PRECOMPILED_HEADERS the headers most test units include are compiled once per
# set of flags, in two small anchor targets (one with the driver flags, one without, for the
# numeric tests), and every test program reuses the one of its flags.
set(DISSEL_TEST_PCH_HEADERS <gtest/gtest.h> <Eigen/Dense> <cmath> <filesystem> <string> <vector>
    [["dissel/core/error.h"]] [["dissel/io/ship_file.h"]] [["dissel/dynamics/simulation.h"]]
    [["dissel/manoeuvres/manoeuvres.h"]])
if(DISSEL_PRECOMPILED_HEADERS)
  foreach(kind driver numeric)
    add_library(dissel_test_pch_${kind} OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/pch_anchor.cpp)
    target_link_libraries(dissel_test_pch_${kind} PRIVATE dissel::dissel dissel::calibration dissel_test_support
                          dissel_warnings GTest::gtest)
    target_precompile_headers(dissel_test_pch_${kind} PRIVATE ${DISSEL_TEST_PCH_HEADERS})
  endforeach()
  target_link_libraries(dissel_test_pch_driver PRIVATE dissel_driver_flags)
endif()
foreach(src ${DISSEL_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dissel::dissel dissel::calibration dissel::report dissel_test_support dissel_warnings
                        GTest::gtest GTest::gtest_main)
  if(NOT name IN_LIST DISSEL_NUMERIC_TESTS)
    target_link_libraries(${name} PRIVATE dissel_driver_flags)
    set(pch dissel_test_pch_driver)
  else()
    set(pch dissel_test_pch_numeric)
  endif()
  if(DISSEL_PRECOMPILED_HEADERS)
    target_precompile_headers(${name} REUSE_FROM ${pch})
  endif()
  # The dissel processes that the CLI and report tests start keep the potential-flow hull's
  # precompute in the build tree's own cache folder, not the user's (hydro/double_body_cache.h).
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "DISSEL_CACHE_DIR=${CMAKE_BINARY_DIR}/test-hull-cache")
endforeach()

# The fuzz regression test replays the corpus through the fuzzers' own entry points.
if(TARGET fuzz_regression_test)
  target_sources(fuzz_regression_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_targets.cpp)
endif()

if(DISSEL_BUILD_BENCHMARKS)
  file(GLOB DISSEL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  list(FILTER DISSEL_BENCH_SOURCES EXCLUDE REGEX "/convergence_tables\\.cpp$")
  foreach(src ${DISSEL_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE dissel::dissel dissel::calibration dissel::report dissel_test_support benchmark::benchmark)
  endforeach()
  # Not a Google Benchmark program: it prints the convergence tables of docs/convergence.md.
  add_executable(convergence_tables ${CMAKE_CURRENT_SOURCE_DIR}/bench/convergence_tables.cpp)
  target_link_libraries(convergence_tables PRIVATE dissel::dissel dissel_test_support dissel_warnings)
endif()

# The CLI test runs the built program, so it needs its path and must be built after it.
if(TARGET cli_test)
  target_compile_definitions(cli_test PRIVATE DISSEL_CLI_PATH="$<TARGET_FILE:dissel_cli>")
  add_dependencies(cli_test dissel_cli)
  if(DISSEL_WITH_MPI)  # the sweep's test on two MPI ranks
    target_compile_definitions(cli_test PRIVATE DISSEL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()
if(TARGET report_test)
  target_compile_definitions(report_test PRIVATE DISSEL_CLI_PATH="$<TARGET_FILE:dissel_cli>")
  add_dependencies(report_test dissel_cli)
endif()

# The Python module's tests (pytest): against the program's JSON, bad input, and the examples
# of docs/python.md.
if(TARGET dissel_python AND TARGET dissel_cli)
  add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;DISSEL_CLI=$<TARGET_FILE:dissel_cli>;DISSEL_SOURCE_DIR=${PROJECT_SOURCE_DIR};DISSEL_CACHE_DIR=${CMAKE_BINARY_DIR}/test-hull-cache")
endif()

# The command blocks of docs/ marked <!-- runnable --> run and exit 0 (tests/docs/run_doc_commands.py).
find_program(DISSEL_PYTHON3 python3)
if(TARGET dissel_cli AND DISSEL_PYTHON3)
  add_test(NAME docs.runnable_commands
           COMMAND ${DISSEL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_commands.py ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(docs.runnable_commands PROPERTIES TIMEOUT 600 ENVIRONMENT
    "DISSEL_CACHE_DIR=${CMAKE_BINARY_DIR}/test-hull-cache")
endif()

# find_package(dissel) from an installed tree works for a downstream project (not in the
# sanitizer build, whose library needs the sanitizer runtime at link time).
if(NOT DISSEL_SANITIZE)
add_test(NAME downstream.find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/check.cmake)
set_tests_properties(downstream.find_package PROPERTIES TIMEOUT 600)
endif()
