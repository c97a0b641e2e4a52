#include "common/util/data_dir.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace qs::util {

namespace fs = std::filesystem;

namespace {

bool holds_deploy(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "deploy", ec);
}

// True when `exe_dir` lies inside the build tree this library was compiled for.
bool in_build_tree(const fs::path& exe_dir) {
  std::error_code ec;
  const fs::path build = fs::weakly_canonical(QS_BUILD_TREE_DIR, ec);
  if (ec) return false;
  const fs::path exe = fs::weakly_canonical(exe_dir, ec);
  if (ec) return false;
  const auto [b, e] = std::mismatch(build.begin(), build.end(), exe.begin(), exe.end());
  return b == build.end();
}

std::string find_data_dir() {
  if (const char* env = std::getenv("QUADSOCCER_DATA_DIR"); env && *env) return env;
  const fs::path exe = executable_dir();
  const fs::path installed = (exe / ".." / "share" / "quadsoccer").lexically_normal();
  if (holds_deploy(installed)) return installed.string();
  if (in_build_tree(exe) && holds_deploy(QS_SOURCE_TREE_DIR)) return QS_SOURCE_TREE_DIR;
  return "";
}

}  // namespace

std::string executable_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = 0;
  return fs::path(buf).parent_path().string();
}

const std::string& data_dir() {
  static const std::string dir = find_data_dir();
  return dir;
}

std::string resolve_data_path(const std::string& path) {
  std::error_code ec;
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path, ec)) return path;
  if (data_dir().empty()) return path;
  const fs::path candidate = fs::path(data_dir()) / path;
  return fs::exists(candidate, ec) ? candidate.string() : path;
}

}  // namespace qs::util
