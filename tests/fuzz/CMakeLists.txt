# libFuzzer targets, one per input reader (DISSEL_BUILD_FUZZERS=ON, clang only):
#   CXX=clang++ cmake -S . -B build-fuzz -DDISSEL_BUILD_FUZZERS=ON -DDISSEL_BUILD_TESTS=OFF \
#       -DDISSEL_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
# scripts/fuzz.sh does this and runs them. The library itself is instrumented (coverage
# feedback and sanitizers), which is why this tree must be separate from the normal build.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DISSEL_BUILD_FUZZERS needs clang (configure with CXX=clang++), "
                      "found ${CMAKE_CXX_COMPILER_ID}")
endif()

set(DISSEL_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                           -fno-omit-frame-pointer)
# Coverage instrumentation without libFuzzer's main for everything except the entry points;
# the sanitizer runtimes reach every program that links the library (the CLI too).
target_compile_options(dissel PRIVATE -fsanitize=fuzzer-no-link ${DISSEL_FUZZ_SANITIZERS})
target_link_options(dissel INTERFACE -fsanitize=address,undefined)

add_library(dissel_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(dissel_fuzz_targets PUBLIC dissel::dissel PRIVATE dissel_warnings)
target_compile_options(dissel_fuzz_targets PRIVATE -fsanitize=fuzzer-no-link
                                                   ${DISSEL_FUZZ_SANITIZERS})

foreach(name stl csv offsets ship_json)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE dissel_fuzz_targets dissel_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${DISSEL_FUZZ_SANITIZERS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
