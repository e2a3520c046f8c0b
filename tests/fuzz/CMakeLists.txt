# libFuzzer targets, one per input reader (DISSEL_BUILD_FUZZERS=ON, clang only):
#   CXX=clang++ cmake -S . -B build-fuzz -DDISSEL_BUILD_FUZZERS=ON -DDISSEL_BUILD_TESTS=OFF \
#       -DDISSEL_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
# scripts/fuzz.sh does this and runs them. The readers are instrumented (coverage feedback
# and sanitizers), which is why this tree must be separate from the normal build.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DISSEL_BUILD_FUZZERS needs clang (configure with CXX=clang++), "
                      "found ${CMAKE_CXX_COMPILER_ID}")
endif()

set(DISSEL_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                           -fno-omit-frame-pointer)
# The entry points reach the readers and what is done with their results only: lib/src/core,
# io and geometry. Those sources are built here a second time as their own library, with
# coverage instrumentation (without libFuzzer's main) and the sanitizers; the rest of the
# library (the force models, the simulator, the inverse: most of its compile time) is not
# built in this tree at all (CI time, docs/performance.md). A target that needs more fails
# to link, naming the missing symbol.
file(GLOB DISSEL_FUZZ_READER_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/lib/src/core/*.cpp ${PROJECT_SOURCE_DIR}/lib/src/io/*.cpp
     ${PROJECT_SOURCE_DIR}/lib/src/geometry/*.cpp)
add_library(dissel_fuzz_readers STATIC ${DISSEL_FUZZ_READER_SOURCES})
target_include_directories(dissel_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/lib/include)
target_link_libraries(dissel_fuzz_readers
  PUBLIC Eigen3::Eigen Ceres::ceres ${DISSEL_NLOPT_TARGET} nlohmann_json::nlohmann_json PkgConfig::FFTW3
  PRIVATE dissel_warnings)
target_compile_features(dissel_fuzz_readers PUBLIC cxx_std_20)
target_compile_options(dissel_fuzz_readers PRIVATE -fsanitize=fuzzer-no-link ${DISSEL_FUZZ_SANITIZERS})
target_link_options(dissel_fuzz_readers INTERFACE -fsanitize=address,undefined)

add_library(dissel_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(dissel_fuzz_targets PUBLIC dissel_fuzz_readers PRIVATE dissel_warnings)
target_compile_options(dissel_fuzz_targets PRIVATE -fsanitize=fuzzer-no-link
                                                   ${DISSEL_FUZZ_SANITIZERS})

foreach(name stl csv offsets ship_json)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE dissel_fuzz_targets dissel_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${DISSEL_FUZZ_SANITIZERS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
