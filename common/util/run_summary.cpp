#include "common/util/run_summary.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace qs::util {

bool write_run_summary(const std::string& path, const nlohmann::json& summary, std::string* error) {
  if (path.empty()) return true;
  const std::string tmp = path + ".tmp";
  const std::string text = summary.dump(2) + "\n";
  FILE* f = std::fopen(tmp.c_str(), "w");
  bool ok = f != nullptr;
  if (ok) ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (f != nullptr && std::fclose(f) != 0) ok = false;
  if (ok) ok = std::rename(tmp.c_str(), path.c_str()) == 0;
  if (!ok) {
    if (error != nullptr)
      *error = "cannot write the run summary " + path + ": " + std::strerror(errno);
    std::remove(tmp.c_str());
  }
  return ok;
}

nlohmann::json read_run_summary(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("run summary " + path + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("run summary " + path + ": not JSON (" + e.what() + ")");
  }
}

}  // namespace qs::util
