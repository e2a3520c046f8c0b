# The report engine (docs/report.md, dissel/report/report.h): the report campaign reader, the
# runner, the gnuplot figures and the HTML page. `dissel report`, the Python module and
# `dissel sweep` call it. Its units are glue that drives the libraries, compiled with the
# driver flags (CMakeLists.txt) as the program's own units are.
file(GLOB DISSEL_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dissel_report ${DISSEL_REPORT_SOURCES})
add_library(dissel::report ALIAS dissel_report)
set_target_properties(dissel_report PROPERTIES EXPORT_NAME report POSITION_INDEPENDENT_CODE ON)
target_include_directories(dissel_report PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dissel_report
  PUBLIC dissel::dissel dissel::calibration
  PRIVATE $<BUILD_INTERFACE:dissel_warnings> $<BUILD_INTERFACE:dissel_driver_flags>)
target_compile_features(dissel_report PUBLIC cxx_std_20)

# The report's reproducibility section: the version from project(), and the git commit of
# the source tree at build time (regenerated at every build, rewritten only when it changes).
set(DISSEL_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(dissel_git_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${DISSEL_GENERATED_DIR}/dissel_git_info.h
          -P ${PROJECT_SOURCE_DIR}/cmake/git_info.cmake
  BYPRODUCTS ${DISSEL_GENERATED_DIR}/dissel_git_info.h
  COMMENT "git commit for the report")
add_dependencies(dissel_report dissel_git_info)
target_include_directories(dissel_report PRIVATE $<BUILD_INTERFACE:${DISSEL_GENERATED_DIR}>)
target_compile_definitions(dissel_report PRIVATE DISSEL_VERSION="${PROJECT_VERSION}")
