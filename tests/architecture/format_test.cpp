// The code format: every C++ source of the tree is as clang-format (the repository's
// .clang-format) writes it. A failure names the files; `clang-format -i FILE` fixes one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "common/testing/child_process.hpp"
#include "common/testing/test_domain.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::string> sources(const std::string& root) {
  std::vector<std::string> out;
  for (const char* top : {"common", "sim", "services", "tools", "tests"}) {
    if (!fs::exists(fs::path(root) / top)) continue;
    for (const auto& e : fs::recursive_directory_iterator(fs::path(root) / top)) {
      const auto ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".cpp" || ext == ".hpp")) out.push_back(e.path().string());
    }
  }
  return out;
}

std::string clang_format() {
  for (const char* name : {"/usr/bin/clang-format", "/usr/bin/clang-format-14"})
    if (fs::exists(name)) return name;
  return "";
}

// The files clang-format --dry-run reports, from its "FILE:LINE:COL: error: ..." lines.
std::set<std::string> reported(const std::string& output) {
  std::set<std::string> files;
  size_t start = 0;
  while (start < output.size()) {
    size_t end = output.find('\n', start);
    if (end == std::string::npos) end = output.size();
    const std::string line = output.substr(start, end - start);
    const auto colon = line.find(':');
    if (line.find(": error: code should be clang-formatted") != std::string::npos &&
        colon != std::string::npos)
      files.insert(line.substr(0, colon));
    start = end + 1;
  }
  return files;
}

TEST(CodeFormat, EverySourceIsClangFormatted) {
  const std::string tool = clang_format();
  ASSERT_FALSE(tool.empty()) << "clang-format is not installed (./quadsoccer installs it)";
  const std::string root = qs::test_support::source_dir();
  const auto files = sources(root);
  ASSERT_GT(files.size(), 200u);
  std::vector<std::string> argv = {tool, "--dry-run", "-Werror", "--style=file"};
  argv.insert(argv.end(), files.begin(), files.end());
  const auto r = qs::test_support::run(argv, std::chrono::seconds(120));
  ASSERT_FALSE(r.timed_out);
  const auto bad = reported(r.out);
  std::string list;
  for (const auto& f : bad) list += "  clang-format -i " + fs::relative(f, root).string() + "\n";
  EXPECT_EQ(r.exit_code, 0) << bad.size() << " file(s) differ from .clang-format; to fix:\n"
                            << list;
  EXPECT_TRUE(bad.empty()) << list;
}

// The check can fail: a badly formatted file is reported by name.
TEST(CodeFormat, ABadlyFormattedFileIsNamed) {
  const std::string tool = clang_format();
  ASSERT_FALSE(tool.empty()) << "clang-format is not installed (./quadsoccer installs it)";
  qs::test_support::TempDir dir;
  const std::string f = dir.file("bad.cpp");
  { std::ofstream(f) << "int   main( ){return 0;}\n"; }
  const auto r = qs::test_support::run(
      {tool, "--dry-run", "-Werror",
       "--style=file:" + qs::test_support::source_dir() + "/.clang-format", f},
      std::chrono::seconds(30));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(reported(r.out).count(f), 1u) << r.out;
}

}  // namespace
