#pragma once
// Temporary directories for the io tests: one fresh directory per test, all removed when the test
// program ends (kept if the environment variable MOCCA_KEEP_TEST_FILES is set, for inspection).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace mocca::io::testing {

class TempDirs : public ::testing::Environment {
 public:
  static std::vector<std::filesystem::path>& all() {
    static std::vector<std::filesystem::path> dirs;
    return dirs;
  }
  void TearDown() override {
    if (std::getenv("MOCCA_KEEP_TEST_FILES") != nullptr) return;
    std::error_code ec;
    for (const auto& dir : all()) std::filesystem::remove_all(dir, ec);
  }
};

inline ::testing::Environment* const kTempDirs = ::testing::AddGlobalTestEnvironment(new TempDirs);

/// A new empty directory named after `name`, the current test and the process id.
inline std::filesystem::path freshDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("mocca_io_" + name + "_" + info->test_suite_name() + "_" +
                               info->name() + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  TempDirs::all().push_back(dir);
  return dir;
}

}  // namespace mocca::io::testing
