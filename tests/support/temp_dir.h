// A fresh temporary folder per test for the suites that open real stores: named after
// the suite's prefix, the process and the running test (or a counter outside a test),
// emptied before use. The caller removes it when done.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

namespace icedem::test {

inline std::filesystem::path fresh_temp_dir(const std::string& prefix) {
  static std::atomic<int> counter{0};
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  // Two servers in one test (or one outside a test) must not share a folder.
  const std::string name =
      (info ? std::string(info->name()) : std::string("none")) + "-" + std::to_string(counter++);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    (prefix + "-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace icedem::test
