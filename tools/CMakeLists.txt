file(GLOB DISSEL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dissel/*.cpp)
add_executable(dissel_cli ${DISSEL_CLI_SOURCES})
set_target_properties(dissel_cli PROPERTIES OUTPUT_NAME dissel)
target_link_libraries(dissel_cli PRIVATE dissel::dissel dissel::calibration dissel::report CLI11::CLI11 dissel_warnings dissel_driver_flags)
if(DISSEL_PRECOMPILED_HEADERS)
  # CLI11 alone is 4.5 s of parsing in each of the 13 units that include commands.h.
  target_precompile_headers(dissel_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Dense> <filesystem> <iomanip>
                            <sstream> <string> <vector> [["dissel/core/error.h"]] [["dissel/io/ship_file.h"]]
                            [["dissel/dynamics/simulation.h"]] [["dissel/manoeuvres/manoeuvres.h"]])
endif()

# dissel --version (the report's reproducibility section has its own: reporting/CMakeLists.txt).
target_compile_definitions(dissel_cli PRIVATE DISSEL_VERSION="${PROJECT_VERSION}")

# dissel sweep's ranks (docs/sweep.md): only sweep_cmd.cpp includes mpi.h.
if(DISSEL_WITH_MPI)
  target_link_libraries(dissel_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(dissel_cli PRIVATE DISSEL_HAVE_MPI=1)
endif()
