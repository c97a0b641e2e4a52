// Files for tests: the source tree's files, and a fresh folder per test named after it,
// removed afterwards.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace qs::strategy::testing {

// A file of the source tree, e.g. source_path("deploy/rules/red.yaml") (QS_SOURCE_DIR, set by
// qs_add_test; the working folder otherwise).
inline std::string source_path(const std::string& relative) {
  const char* dir = std::getenv("QS_SOURCE_DIR");
  return (std::filesystem::path(dir ? dir : ".") / relative).string();
}

class TempDir {
 public:
  TempDir()
      : path_(std::filesystem::temp_directory_path() /
              ("qs_strategy_" +
               std::string(
                   ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name()) +
               "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Writes `text` to the file `name` in the folder; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::string file = (path_ / name).string();
    std::ofstream(file) << text;
    return file;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace qs::strategy::testing
