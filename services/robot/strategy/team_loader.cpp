#include "services/robot/strategy/team_loader.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "common/config/yaml_config.hpp"
#include "services/robot/strategy/team_static.hpp"

namespace qs::strategy {

namespace fs = std::filesystem;

namespace {

using config::ConfigError;

std::string program_folder() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string hex(uint64_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}

// The file a name stands for, or a ConfigError naming the folders searched.
std::string find_library(const std::string& name) {
  if (name.find('/') != std::string::npos) {
    if (!fs::exists(name)) throw ConfigError("team library '" + name + "': no such file");
    return name;
  }
  const std::string file = "lib" + name + ".so";
  std::string searched;
  for (const std::string& dir : team_search_path()) {
    const fs::path p = fs::path(dir) / file;
    if (fs::exists(p)) return fs::absolute(p).string();
    searched += (searched.empty() ? "" : ", ") + dir;
  }
  throw ConfigError("team library '" + name + "': " + file + " not found (searched " +
                    (searched.empty() ? std::string("nothing") : searched) +
                    "; set QS_TEAM_PATH to its folder)");
}

template <class Fn>
Fn symbol(void* handle, const char* name, const std::string& what) {
  void* s = dlsym(handle, name);
  if (!s) throw ConfigError(what + ": not a team library (no " + name + "; use QS_TEAM_LIBRARY)");
  return reinterpret_cast<Fn>(s);
}

std::shared_ptr<const TeamRegistry> registered(const std::string& name, TeamRegisterFn fn) {
  auto team = std::make_shared<TeamRegistry>(name);
  try {
    fn(*team);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  return team;
}

std::shared_ptr<const TeamRegistry> open_library(const std::string& name) {
  const std::string file = find_library(name);
  const std::string what = "team library '" + name + "' (" + file + ")";
  // the handle is never closed: the registered functions live in the library
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw ConfigError(what + ": " + dlerror());
  const auto abi = symbol<uint64_t (*)()>(handle, "qs_team_abi", what);
  if (abi() != team_abi_fingerprint())
    throw ConfigError(what + ": built against another team API (fingerprint " + hex(abi()) +
                      ", this program " + hex(team_abi_fingerprint()) +
                      "): rebuild it against these headers");
  return registered(name, symbol<TeamRegisterFn>(handle, "qs_team_register", what));
}

}  // namespace

std::vector<std::string> team_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("QS_TEAM_PATH")) {
    std::stringstream s(env);
    for (std::string dir; std::getline(s, dir, ':');)
      if (!dir.empty()) dirs.push_back(dir);
  }
  if (const std::string exe = program_folder(); !exe.empty())
    dirs.push_back((fs::path(exe).parent_path() / "lib" / "quadsoccer" / "teams").string());
  return dirs;
}

std::shared_ptr<const TeamRegistry> load_team_library(const std::string& name) {
  if (name.empty()) return nullptr;
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const TeamRegistry>> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = loaded.find(name); it != loaded.end()) return it->second;
  const auto st = static_teams().find(name);
  auto team = st != static_teams().end() ? registered(name, st->second) : open_library(name);
  loaded[name] = team;
  return team;
}

}  // namespace qs::strategy
