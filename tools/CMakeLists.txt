file(GLOB DISSEL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dissel/*.cpp)
add_executable(dissel_cli ${DISSEL_CLI_SOURCES})
set_target_properties(dissel_cli PROPERTIES OUTPUT_NAME dissel)
target_link_libraries(dissel_cli PRIVATE dissel::dissel dissel::calibration CLI11::CLI11 dissel_warnings dissel_driver_flags)
if(DISSEL_PRECOMPILED_HEADERS)
  # CLI11 alone is 4.5 s of parsing in each of the 13 units that include commands.h.
  target_precompile_headers(dissel_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Dense> <filesystem> <iomanip>
                            <sstream> <string> <vector> [["dissel/core/error.h"]] [["dissel/io/ship_file.h"]]
                            [["dissel/dynamics/simulation.h"]] [["dissel/manoeuvres/manoeuvres.h"]])
endif()

# dissel report's reproducibility section: the version from project(), and the git commit of
# the source tree at build time (regenerated at every build, rewritten only when it changes).
set(DISSEL_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(dissel_git_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${DISSEL_GENERATED_DIR}/dissel_git_info.h
          -P ${PROJECT_SOURCE_DIR}/cmake/git_info.cmake
  BYPRODUCTS ${DISSEL_GENERATED_DIR}/dissel_git_info.h
  COMMENT "git commit for dissel report")
add_dependencies(dissel_cli dissel_git_info)
target_include_directories(dissel_cli PRIVATE ${DISSEL_GENERATED_DIR})
target_compile_definitions(dissel_cli PRIVATE DISSEL_VERSION="${PROJECT_VERSION}")

# dissel sweep's ranks (docs/sweep.md): only sweep_cmd.cpp includes mpi.h.
if(DISSEL_WITH_MPI)
  target_link_libraries(dissel_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(dissel_cli PRIVATE DISSEL_HAVE_MPI=1)
endif()
