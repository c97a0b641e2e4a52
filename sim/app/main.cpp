// quadsoccer-sim: the referee-simulator process.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "common/config/match_config.hpp"
#include "common/dds/process_main.hpp"
#include "common/dds/security.hpp"
#include "common/util/cli.hpp"
#include "common/util/run_summary.hpp"
#include "sim/app/simulation.hpp"

using namespace qs;

namespace {

// The summary file's folder must exist and be writable before the match is played.
void check_summary_path(const std::string& path) {
  if (path.empty()) return;
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(dir) || access(dir.c_str(), W_OK) != 0)
    throw std::invalid_argument("--summary " + path + ": folder " + dir.string() +
                                " does not exist or is not writable");
}

// Plays the match and writes its summary to `summary_file` (if given); the exit code
// (0 played, 2 start timeout, 1 the summary could not be written).
int play(const sim::SimulationOptions& opt, const std::string& summary_file) {
  sim::Simulation simulation(opt);
  sim::SimulationSummary summary;
  int code = 0;
  try {
    summary = simulation.run();
  } catch (const sim::StartTimeout& e) {
    std::cout << std::flush;
    std::cerr << "quadsoccer-sim: " << e.what() << "\n";
    code = 2;
  }
  std::string error;
  if (util::write_run_summary(summary_file, sim::summary_json(summary, code), &error)) return code;
  std::cerr << "quadsoccer-sim: " << error << "\n";
  return code == 0 ? 1 : code;
}

int do_main(int argc, char** argv) {
  CLI::App app{"quadsoccer referee-simulator: ODE world, referee, clock; one process"};
  std::string match_file = "deploy/matches/default.yaml";
  sim::SimulationOptions opt;
  std::optional<double> duration;
  std::optional<uint64_t> seed;
  std::optional<std::string> mode;
  std::optional<int> red, blue;
  bool no_wait = false;
  std::string summary_file;
  app.add_option("--match", match_file, "match description (deploy/matches/NAME.yaml)");
  app.add_option("--domain", opt.domain.domain_id, "DDS domain id (0..230)");
  app.add_option("--dds-config", opt.domain.config_file,
                 "Cyclone XML merged over the loopback settings (multi-host use)");
  app.add_option("--secure", opt.domain.secure_dir, dds::kSecureFlagHelp);
  app.add_option("--duration", duration, "match length, simulated s");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--mode", mode, "lockstep or realtime");
  app.add_option("--red", red, "number of red robots")->check(CLI::Range(0, kMaxRobotNumber));
  app.add_option("--blue", blue, "number of blue robots")->check(CLI::Range(0, kMaxRobotNumber));
  app.add_flag("--wait-monitor", opt.wait_monitor, "start only when a monitor reads ground truth");
  app.add_flag("--no-wait-monitor", no_wait, "start without waiting for a monitor (default)");
  app.add_option(
         "--start-timeout", opt.start_timeout,
         "exit 2 naming who is missing if not every robot (and the monitor) is matched within S s, "
         "instead of starting anyway after the match's join timeout (0 = that)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--summary", summary_file, "write the end-of-run summary (JSON) to FILE");
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer-sim")) return *rc;
  try {
    opt.match = config::load_match_config(match_file);
    if (duration) opt.match.duration = *duration;
    if (seed) opt.match.seed = *seed;
    if (mode) opt.match.mode = config::parse_clock_mode(*mode);
    if (red) opt.match.red.numbers = config::numbers_1_to(*red);
    if (blue) opt.match.blue.numbers = config::numbers_1_to(*blue);
    if (!app.get_option("--domain")->count()) opt.domain.domain_id = opt.match.domain;
    opt.match.validate();
    opt.domain.validate();
    if (!opt.domain.secure_dir.empty()) dds::security_files(opt.domain.secure_dir, "sim");
    check_summary_path(summary_file);
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer-sim: " << e.what() << "\n";
    return 2;
  }
  if (no_wait) opt.wait_monitor = false;
  return play(opt, summary_file);
}

}  // namespace

int main(int argc, char** argv) { return dds::run_process("quadsoccer-sim", argc, argv, do_main); }
