// Test helpers: paths to the project's and the shared reference data.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace dissel::test {

inline std::string project_path(const std::string& relative) {
  return std::string(DISSEL_SOURCE_DIR) + "/" + relative;
}

inline std::string shared_data_path(const std::string& relative) {
  return std::string(DISSEL_SHARED_DATA_DIR) + "/" + relative;
}

}  // namespace dissel::test

// Skips the test (with the reason) when a reference file from ../shared is not present.
#define DISSEL_REQUIRE_FILE(path)                                                  \
  do {                                                                             \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "reference file absent: " << (path); \
  } while (0)
