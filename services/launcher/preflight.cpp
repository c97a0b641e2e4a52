#include "services/launcher/preflight.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "common/config/yaml_config.hpp"
#include "common/dds/security.hpp"
#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "services/robot/strategy/rule_learning.hpp"
#include "services/robot/strategy/rule_set.hpp"
#include "services/robot/strategy/strategy.hpp"
#include "services/robot/strategy/team_loader.hpp"
#include "services/robot/vision/calibration.hpp"

namespace qs::launcher {

namespace fs = std::filesystem;
using config::ConfigError;

namespace {

// A folder the processes will write into: created if missing, then a probe file written
// and removed (a full disk or a read-only mount shows here, not in the middle of a match).
void check_writable_folder(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  const fs::path d = dir.empty() ? fs::path(".") : dir;
  fs::create_directories(d, ec);
  std::error_code probe_ec;
  if (!fs::is_directory(d, probe_ec))
    throw ConfigError(what + " '" + d.string() + "' cannot be written: " +
                      (fs::exists(d, probe_ec) ? std::string("not a folder")
                                               : "cannot be created (" + ec.message() + ")"));
  const fs::path probe = d / (".quadsoccer-probe-" + std::to_string(getpid()));
  FILE* f = std::fopen(probe.c_str(), "w");
  const bool ok = f && std::fputs("probe\n", f) >= 0;
  const int err = errno;
  if (f && std::fclose(f) != 0 && ok) {
    fs::remove(probe, ec);
    throw ConfigError(what + " '" + d.string() + "' cannot be written: " + std::strerror(errno));
  }
  fs::remove(probe, ec);
  if (!ok)
    throw ConfigError(what + " '" + d.string() + "' cannot be written: " + std::strerror(err));
}

void check_log_path(const std::string& log) {
  const fs::path p(log);
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw ConfigError("log path '" + log + "' is a directory");
  check_writable_folder(p.parent_path(), "log folder");
  const bool existed = fs::exists(p, ec);
  FILE* f = std::fopen(log.c_str(), "a");
  if (!f) throw ConfigError("log path '" + log + "' cannot be written: " + std::strerror(errno));
  std::fclose(f);
  if (!existed) fs::remove(p, ec);
}

void check_program(const std::string& bin_dir, const std::string& name) {
  const std::string path = bin_dir + "/" + name;
  if (access(path.c_str(), X_OK) != 0)
    throw ConfigError("cannot start " + path + ": " + std::strerror(errno) +
                      " (build it with ./quadsoccer build)");
}

}  // namespace

void preflight(const config::MatchConfig& m, const std::string& bin_dir, bool with_monitor) {
  m.validate();
  check_program(bin_dir, "quadsoccer-sim");
  check_program(bin_dir, "quadsoccer-robot");
  if (with_monitor) check_program(bin_dir, "quadsoccer-monitor");
  // what the simulator and every robot load at their start
  model::load_field_model(m.field);
  model::load_robot_model(m.robot_model);
  if (!m.calibration.empty()) vision::load_calibration(m.calibration);
  const std::string where = m.file.empty() ? std::string("match") : m.file;
  for (const auto* team : {&m.red, &m.blue}) {
    const Team colour = team == &m.red ? Team::kRed : Team::kBlue;
    if (team->numbers.empty()) continue;
    strategy::ProgramKind kind;
    try {
      kind = strategy::parse_program_kind(team->program, colour);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(where + ": teams." + team_name(colour) + ".program: " + e.what());
    }
    std::shared_ptr<const strategy::TeamRegistry> library;
    try {
      library = strategy::load_team_library(team->library);
    } catch (const ConfigError& e) {
      throw ConfigError(where + ": teams." + team_name(colour) + ".library: " + e.what());
    }
    if (kind != strategy::ProgramKind::kLearning) continue;
    if (team->rules.empty())
      throw ConfigError(where + ": teams." + team_name(colour) +
                        ": the learning program needs a rules file");
    const strategy::RuleSet rules = strategy::load_rule_set(team->rules, library.get());
    for (int number : team->numbers) {
      const std::string weights = strategy::weights_file(m.learning.weights_dir, {colour, number});
      std::error_code ec;
      if (!weights.empty() && fs::exists(weights, ec)) strategy::load_weights(weights, rules);
    }
    if (!m.learning.weights_dir.empty())
      check_writable_folder(m.learning.weights_dir, "weights folder");
  }
  if (!m.log.empty()) check_log_path(m.log);
}

void check_identities(const config::MatchConfig& m, const std::string& dir, bool with_monitor,
                      bool with_viewer) {
  std::vector<std::string> names = {"sim", "launcher"};
  if (with_monitor) names.push_back("monitor");
  if (with_viewer) names.push_back("viewer");
  for (const auto& k : m.robots()) names.push_back(k.partition());
  for (const auto& n : names) dds::security_files(dir, n);
}

}  // namespace qs::launcher
