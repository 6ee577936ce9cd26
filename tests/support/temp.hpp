#pragma once
// A private temporary directory per test and process: CTest runs test cases in parallel
// processes, so fixed file names in /tmp race (a flaky test is a bug).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace mocca::test {

inline std::filesystem::path tempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info != nullptr ? std::string(info->test_suite_name()) + "_" + info->name()
                                     : std::string("global");
  for (char& c : name) {
    if (c == '/') c = '_';  // parameterised tests: "Robots/RobotModelTest"
  }
  auto dir = std::filesystem::temp_directory_path() /
             ("mocca_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` to `name`.yaml in the test's tempDir() and returns its path.
inline std::filesystem::path writeYaml(const std::string& name, const std::string& text) {
  const std::filesystem::path p = tempDir() / (name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

}  // namespace mocca::test
