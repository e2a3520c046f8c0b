# The library: one target, dissel::dissel. Sources are picked up by folder so that
# adding a file under lib/src needs no edit here.
file(GLOB_RECURSE DISSEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dissel ${DISSEL_SOURCES})
add_library(dissel::dissel ALIAS dissel)
target_include_directories(dissel PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dissel
  PUBLIC Eigen3::Eigen Ceres::ceres ${DISSEL_NLOPT_TARGET} nlohmann_json::nlohmann_json PkgConfig::FFTW3 LAPACK::LAPACK
  PRIVATE $<BUILD_INTERFACE:dissel_warnings>)
target_compile_features(dissel PUBLIC cxx_std_20)
set_target_properties(dissel PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(DISSEL_SANITIZE)
  target_link_libraries(dissel PUBLIC $<BUILD_INTERFACE:dissel_warnings>)
endif()
