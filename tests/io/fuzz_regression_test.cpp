// Replays every seed of the fuzz corpus and every saved fuzzer regression through the same
// functions the fuzzers call (tests/fuzz/fuzz_targets.cpp): each must finish without an
// exception other than InputError, which those functions swallow. So a crash found once by
// scripts/fuzz.sh stays fixed in the ordinary test build.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"

namespace dissel {
namespace {

namespace fs = std::filesystem;

using FuzzFunction = int (*)(const std::uint8_t*, std::size_t);

std::vector<fs::path> inputs_of(const std::string& target) {
  std::vector<fs::path> files;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(DISSEL_SOURCE_DIR) / "tests" / "fuzz" / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.is_regular_file()) files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

void replay(const std::string& target, FuzzFunction function, std::size_t min_files) {
  const std::vector<fs::path> files = inputs_of(target);
  EXPECT_GE(files.size(), min_files) << "seed corpus of " << target << " missing";
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    std::ifstream in(file, std::ios::binary);
    ASSERT_TRUE(in) << "cannot read " << file;
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(function(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  }
}

TEST(FuzzRegression, Stl) { replay("stl", fuzz_stl, 5); }
TEST(FuzzRegression, Csv) { replay("csv", fuzz_csv, 5); }
TEST(FuzzRegression, Offsets) { replay("offsets", fuzz_offsets, 3); }
TEST(FuzzRegression, ShipJson) { replay("ship_json", fuzz_ship_json, 0); }

// The entry points take any bytes, including none at all.
TEST(FuzzRegression, EmptyInput) {
  const std::uint8_t none = 0;
  EXPECT_NO_THROW(fuzz_stl(&none, 0));
  EXPECT_NO_THROW(fuzz_csv(&none, 0));
  EXPECT_NO_THROW(fuzz_offsets(&none, 0));
  EXPECT_NO_THROW(fuzz_ship_json(&none, 0));
}

}  // namespace
}  // namespace dissel
