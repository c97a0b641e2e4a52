// quadsoccer-launch: plays a match. Checks everything it can before any process starts
// (preflight.hpp), then plays it (match_run.hpp: the simulator, one process per robot and
// the monitor as separate OS processes, supervised to the end). Exit codes: ExitCode.
// Reads the match file and the files it names; writes the effective match for the children
// and, with --summary FILE, the end-of-run summary (JSON).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>

#include "common/config/match_config.hpp"
#include "common/config/yaml_config.hpp"
#include "common/dds/dds.hpp"
#include "common/dds/process_main.hpp"
#include "common/util/cli.hpp"
#include "common/util/data_dir.hpp"
#include "services/launcher/match_run.hpp"
#include "services/launcher/preflight.hpp"

using namespace qs;

namespace {

// "--seed 42": a whole number in [0, kMaxSeed] (a negative or fractional seed is refused,
// never wrapped).
uint64_t parse_seed(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 16 &&
                      text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoull(text) > config::kMaxSeed)
    throw config::ConfigError("--seed '" + text + "': must be a whole number in [0, " +
                              std::to_string(config::kMaxSeed) + "]");
  return std::stoull(text);
}

// The command line: the match file and what overrides it, and how to run the match.
struct Flags {
  std::string config_file = "deploy/matches/default.yaml";
  std::optional<int> red, blue;
  std::optional<double> duration;
  std::optional<std::string> seed, log, mode, weights_dir;
  std::optional<uint32_t> domain;
  std::optional<double> learning_c;
  bool no_log = false;
  bool json = false;
  std::string on_monitor_loss = "stop";
  std::vector<std::string> external;  // --external TEAM/N
  launcher::RunOptions run;
};

// Parses the command line into `f`; an exit code for --help or a bad flag, else nothing.
std::optional<int> parse_flags(int argc, char** argv, Flags& f) {
  CLI::App app{"quadsoccer match: simulator, one process per robot and the monitor"};
  app.footer(launcher::exit_code_help());
  app.add_option("--config", f.config_file, "match description (deploy/matches/NAME.yaml)");
  app.add_option("--red", f.red, "number of red robots (numbered 1..N)")
      ->check(CLI::Range(0, kMaxRobotNumber));
  app.add_option("--blue", f.blue, "number of blue robots (numbered 1..N)")
      ->check(CLI::Range(0, kMaxRobotNumber));
  app.add_option("--duration", f.duration, "match length, simulated seconds");
  app.add_option("--seed", f.seed, "random seed, a whole number in [0, 9e15]");
  app.add_option("--domain", f.domain, "DDS domain id (0..230)");
  app.add_option("--log", f.log, "recording path (SQLite)");
  app.add_flag("--no-log", f.no_log, "no monitor, no recording");
  app.add_option("--mode", f.mode, "lockstep or realtime");
  app.add_option("--weights-dir", f.weights_dir,
                 "where learning robots load their rule weights at the start and save them at the "
                 "end (\"\" = neither)");
  app.add_option(
         "--respawn", f.run.respawn,
         "start a robot process again, up to this many times, when it dies during the match")
      ->check(CLI::Range(0, 100));
  app.add_option("--learning-c", f.learning_c,
                 "weight a rule gains on a ball touch (the paper: 150, 120, 90)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--on-monitor-loss", f.on_monitor_loss,
                 "when the monitor dies during the match: stop (the match, exit 3) or continue "
                 "(play on unrecorded, "
                 "exit 3 at the end)")
      ->check(CLI::IsMember({"stop", "continue"}));
  app.add_flag("--view", f.run.view,
               "start the live viewer (quadsoccer-view) with the match and print its URL first");
  app.add_option("--port", f.run.view_port, "with --view: the viewer's port on 127.0.0.1")
      ->check(CLI::Range(1, 65535));
  app.add_option("--secure", f.run.secure_dir,
                 "DDS Security: every process with its own identity in DIR (./quadsoccer secure "
                 "init DIR)");
  app.add_option("--summary", f.run.summary,
                 "write the end-of-run summary (JSON: exit code, seed, score, robots, failed "
                 "processes, recording, hash trail digest) to this file");
  app.add_option("--external", f.external,
                 "TEAM/N: leave this robot to a program started separately (repeatable; the "
                 "simulator waits for it up to timing.start_timeout_s; docs/your-team.md)");
  app.add_flag("--json", f.json,
               "print the end-of-match summary (the --summary JSON) on stdout, everything else "
               "on stderr");
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer match")) return *rc;
  f.run.stop_on_monitor_loss = f.on_monitor_loss == "stop";
  return std::nullopt;
}

// --external TEAM/N: a robot of the match; throws naming the flag otherwise.
RobotKey external_robot(const std::string& text, const config::MatchConfig& m) {
  const size_t slash = text.find('/');
  const auto fail = [&](const std::string& what) {
    throw config::ConfigError("--external '" + text + "': " + what);
  };
  if (slash == std::string::npos) fail("must be TEAM/NUMBER, e.g. red/3");
  RobotKey k;
  try {
    k = make_robot_key(text.substr(0, slash), std::stoi(text.substr(slash + 1)));
  } catch (const std::exception& e) {
    fail(std::string("must be TEAM/NUMBER, e.g. red/3 (") + e.what() + ")");
  }
  const auto robots = m.robots();
  if (std::find(robots.begin(), robots.end(), k) == robots.end())
    fail("the match has no robot " + k.name());
  return k;
}

// The match file with the flags applied, checked by the preflight; throws what is wrong.
config::MatchConfig effective_match(Flags& f, const std::string& bin) {
  config::MatchConfig m = config::load_match_config(f.config_file);
  if (f.red) m.red.numbers = config::numbers_1_to(*f.red);
  if (f.blue) m.blue.numbers = config::numbers_1_to(*f.blue);
  if (f.duration) m.duration = *f.duration;
  if (f.seed) m.seed = parse_seed(*f.seed);
  if (f.domain) m.domain = *f.domain;
  if (f.log) m.log = *f.log;
  if (f.no_log) m.log.clear();
  if (f.mode) m.mode = config::parse_clock_mode(*f.mode);
  if (f.weights_dir) m.learning.weights_dir = *f.weights_dir;
  if (f.learning_c) m.learning.C = *f.learning_c;
  launcher::preflight(m, bin, !m.log.empty());
  for (const std::string& e : f.external) f.run.external.push_back(external_robot(e, m));
  if (!f.run.secure_dir.empty())
    launcher::check_identities(m, f.run.secure_dir, !m.log.empty(), f.run.view);
  return m;
}

int do_main(int argc, char** argv) {
  Flags f;
  if (const auto code = parse_flags(argc, argv, f)) return *code;
  const util::JsonStdout json(f.json);
  f.run.json = &json;
  const std::string bin = util::executable_dir();
  config::MatchConfig m;
  try {
    m = effective_match(f, bin);
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer match: " << e.what() << "\n";
    return launcher::finish_with_summary(f.run, {{"error", e.what()}}, launcher::kBadStart);
  }
  return launcher::MatchRun(m, f.run, bin).play();
}

}  // namespace

int main(int argc, char** argv) {
  return dds::run_process("quadsoccer match", argc, argv, do_main);
}
