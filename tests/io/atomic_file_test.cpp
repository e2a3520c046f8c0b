// Tests of atomic file writing and whole-file reading: content round-trips, a failed write
// leaves neither a partial file nor a temporary file behind, and errors are InputErrors
// naming the path.
#include "dissel/io/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dissel/core/error.h"

namespace dissel {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dissel_atomic_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesAndReplacesWithoutLeftovers) {
  const std::string path = (dir_ / "out.json").string();
  write_file_atomic(path, "first");
  EXPECT_EQ(slurp(path), "first");
  const std::string binary("a\0b\r\n", 5);
  write_file_atomic(path, binary);
  EXPECT_EQ(slurp(path), binary);
  write_file_atomic(path, "");
  EXPECT_EQ(slurp(path), "");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.json"});
}

TEST_F(AtomicFile, RoundTripsThroughReadFile) {
  std::string big(3 << 16, 'x');  // larger than one read buffer
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 7919 % 251);
  const std::string path = (dir_ / "big.bin").string();
  write_file_atomic(path, big);
  EXPECT_EQ(read_file(path), big);
}

TEST_F(AtomicFile, MissingFolderIsAnInputErrorAndLeavesNothing) {
  const std::string path = (dir_ / "no_such_dir" / "out.csv").string();
  try {
    write_file_atomic(path, "data");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.expected(), "a writable file");
    EXPECT_EQ(e.found(), "No such file or directory");
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFile, FailedRenameRemovesTheTemporaryAndKeepsTheTarget) {
  // The target is a non-empty folder: the temporary file is written, the rename fails.
  const fs::path target = dir_ / "result";
  fs::create_directories(target / "inside");
  EXPECT_THROW(write_file_atomic(target.string(), "data"), InputError);
  EXPECT_EQ(entries(), std::vector<std::string>{"result"});
  EXPECT_TRUE(fs::is_directory(target / "inside"));
}

TEST_F(AtomicFile, ReadFileErrors) {
  try {
    read_file((dir_ / "absent.txt").string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), (dir_ / "absent.txt").string());
    EXPECT_EQ(e.expected(), "a readable file");
    EXPECT_EQ(e.found(), "No such file or directory");
  }
  try {
    read_file(dir_.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.found(), "a directory");
  }
}

}  // namespace
}  // namespace dissel
