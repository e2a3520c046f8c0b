cmake_minimum_required(VERSION 3.20)
project(dissel VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DISSEL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DISSEL_BUILD_TESTS "Build the test suite" ON)
option(DISSEL_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(DISSEL_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
# The command-line program and the tests that run it as a process (cli_test, report_test).
# scripts/test.sh's sanitizer stage turns it off: there the sanitizers check the libraries,
# their readers and solvers, which the other tests drive directly (docs/performance.md).
option(DISSEL_BUILD_CLI "Build the dissel command-line program" ON)
# Precompiled headers for the driver code (the test programs and the program's own units):
# each of those units spends 2-5 s of its compilation parsing the same headers (gtest, CLI11,
# nlohmann/json, Eigen, the library's model headers). On by default with clang (the
# sanitizer stage of scripts/test.sh), where they take 40 % off the test programs'
# compilation; off with GCC, where they gained only 10 % and, at -O1, made GCC 12 print
# -Warray-bounds false positives in libstdc++'s string concatenation (docs/performance.md, "CI").
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(_dissel_pch_default ON)
else()
  set(_dissel_pch_default OFF)
endif()
option(DISSEL_PRECOMPILED_HEADERS "Precompile the headers the test programs and the program's units share"
       ${_dissel_pch_default})
# The Python module (pybind11, python/): on by default where Debian's pybind11-dev is installed.
# Debian's own interpreter is preferred to any other python3 on the PATH: its numpy and pytest
# come from the same packages (scripts/install-deps.sh).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python of the dissel module")
endif()
set(PYBIND11_FINDPYTHON ON)
# dissel sweep over MPI ranks (docs/sweep.md): optional, on where an MPI is installed
# (Debian: libopenmpi-dev openmpi-bin); without it the sweep runs on threads only.
if(DISSEL_BUILD_CLI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API from C++; not the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX QUIET)
  option(DISSEL_WITH_MPI "Build dissel sweep with MPI (needs an MPI: Debian libopenmpi-dev)" ${MPI_CXX_FOUND})
  if(DISSEL_WITH_MPI AND NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "DISSEL_WITH_MPI=ON needs an MPI (Debian: libopenmpi-dev openmpi-bin)")
  endif()
endif()
find_package(pybind11 2.6 CONFIG QUIET)
option(DISSEL_BUILD_PYTHON "Build the Python module (needs pybind11)" ${pybind11_FOUND})
if(DISSEL_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "DISSEL_BUILD_PYTHON=ON needs pybind11 (Debian: pybind11-dev python3-dev python3-numpy)")
  endif()
  # The libraries go into a shared module: position-independent code.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Every dependency is found once, here, from Debian 12 packages.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
# Debian ships two NLopt configs (C and C++ builds) under one package name; prefer the C++ one.
set(_dissel_nlopt_cxx_dir /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
if(NOT NLopt_DIR AND EXISTS ${_dissel_nlopt_cxx_dir}/NLoptConfig.cmake)
  set(NLopt_DIR ${_dissel_nlopt_cxx_dir} CACHE PATH "NLopt's CMake config folder" FORCE)
endif()
find_package(NLopt CONFIG REQUIRED)
if(TARGET NLopt::nlopt_cxx)
  set(DISSEL_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  set(DISSEL_NLOPT_TARGET NLopt::nlopt)
endif()
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# The panel methods' dense LU (core/dense_solve.h) goes through LAPACK: Debian's OpenBLAS,
# which selects its kernels for the processor at run time (no -march needed) and threads them.
set(BLA_VENDOR OpenBLAS)
find_package(LAPACK REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
if(DISSEL_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(DISSEL_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
endif()

add_library(dissel_warnings INTERFACE)
target_compile_options(dissel_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(DISSEL_SANITIZE)
  target_compile_options(dissel_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                   -fno-sanitize-recover=undefined)
  target_link_options(dissel_warnings INTERFACE -fsanitize=address,undefined)
endif()

# Extra compile flags for the driver code only: the test programs, the command-line
# program's own units and the Python module, not the libraries they call. scripts/test.sh's sanitizer stage sets
# -O0 here: those units are mostly template instantiation (gtest, CLI11, nlohmann/json,
# Eigen) and compile in about half the time at -O0, while the computation they drive stays in
# the libraries at the build type's level. The sanitizers instrument them either way.
set(DISSEL_DRIVER_CXX_FLAGS "" CACHE STRING
    "Extra compile flags for the test programs and the dissel program's own units (not the libraries)")
# Without them, an optimised build (Release, RelWithDebInfo: scripts/build.sh's tree) compiles
# the driver code at -O1: it is glue that drives the libraries, which stay at -O3, and -O1
# compiles it in 60-65 % of -O3's time (report_test 11.6 s against 19.0 s, calibration_test
# 14.0 s against 20.7 s, GCC 12) with no measurable change in a whole-process run
# (docs/performance.md, "CI").
add_library(dissel_driver_flags INTERFACE)
if(DISSEL_DRIVER_CXX_FLAGS)
  separate_arguments(_dissel_driver_flags UNIX_COMMAND "${DISSEL_DRIVER_CXX_FLAGS}")
  target_compile_options(dissel_driver_flags INTERFACE ${_dissel_driver_flags})
elseif(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
  target_compile_options(dissel_driver_flags INTERFACE -O1)
endif()

add_subdirectory(lib)
add_subdirectory(calibration)
add_subdirectory(reporting)
if(DISSEL_BUILD_CLI)
  add_subdirectory(tools)
endif()
if(DISSEL_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(DISSEL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DISSEL_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# Install and export, so that a downstream project can find_package(dissel).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS dissel dissel_calibration dissel_report dissel_warnings EXPORT disselTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY lib/include/dissel DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY calibration/include/dissel DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY reporting/include/dissel DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT disselTargets NAMESPACE dissel:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dissel)
configure_package_config_file(cmake/disselConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/disselConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dissel)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/disselConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/disselConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/disselConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dissel)
if(DISSEL_BUILD_CLI)
  install(TARGETS dissel_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
