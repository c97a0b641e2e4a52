// quadsoccer-launch: plays a match. Starts the simulator, one process per robot and the
// monitor as separate OS processes; forwards their output with a prefix; shows a progress
// line (match time, score, robots alive); stops everything cleanly at the end or on
// Ctrl-C; exits non-zero naming the child that failed.
#include <CLI/CLI.hpp>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "common/config/match_config.hpp"
#include "common/config/yaml_config.hpp"
#include "common/dds/types.hpp"
#include "services/launcher/process_group.hpp"
#include "services/monitor/localisation_error.hpp"
#include "services/monitor/match_summary.hpp"

using namespace qs;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

std::string exe_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = 0;
  return fs::path(buf).parent_path().string();
}

// The effective match description every child reads, so all agree on one configuration.
std::string write_effective_match(const config::MatchConfig& m, const std::string& dir) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << m.name;
  out << YAML::Key << "duration" << YAML::Value << m.duration;
  out << YAML::Key << "halves" << YAML::Value << m.halves;
  out << YAML::Key << "seed" << YAML::Value << m.seed;
  out << YAML::Key << "mode" << YAML::Value << config::clock_mode_name(m.mode);
  out << YAML::Key << "domain" << YAML::Value << m.domain;
  out << YAML::Key << "log" << YAML::Value << m.log;
  out << YAML::Key << "field" << YAML::Value << m.field;
  out << YAML::Key << "robot_model" << YAML::Value << m.robot_model;
  out << YAML::Key << "calibration" << YAML::Value << m.calibration;
  out << YAML::Key << "teams" << YAML::Value << YAML::BeginMap;
  for (const auto* t : {&m.red, &m.blue}) {
    out << YAML::Key << (t == &m.red ? "red" : "blue") << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "numbers" << YAML::Value << YAML::Flow << t->numbers;
    out << YAML::Key << "program" << YAML::Value << t->program;
    if (!t->rules.empty()) out << YAML::Key << "rules" << YAML::Value << t->rules;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "timing" << YAML::Value << YAML::BeginMap << YAML::Key << "tick" << YAML::Value << m.tick
      << YAML::Key << "physics_step" << YAML::Value << m.physics_step << YAML::Key << "tick_deadline"
      << YAML::Value << m.tick_deadline << YAML::Key << "join_timeout" << YAML::Value << m.join_timeout
      << YAML::EndMap;
  out << YAML::Key << "camera" << YAML::Value << YAML::BeginMap << YAML::Key << "rate" << YAML::Value
      << m.camera_rate << YAML::Key << "width" << YAML::Value << m.camera_width << YAML::Key << "height"
      << YAML::Value << m.camera_height << YAML::EndMap;
  out << YAML::Key << "referee" << YAML::Value << YAML::BeginMap << YAML::Key << "ball_stuck_s" << YAML::Value
      << m.ball_stuck_s << YAML::Key << "fallen_reset_s" << YAML::Value << m.fallen_reset_s << YAML::Key
      << "lost_after_s" << YAML::Value << m.lost_after_s << YAML::EndMap;
  out << YAML::Key << "monitor" << YAML::Value << YAML::BeginMap << YAML::Key << "camera_every" << YAML::Value
      << m.camera_every << YAML::EndMap;
  out << YAML::Key << "learning" << YAML::Value << YAML::BeginMap << YAML::Key << "C" << YAML::Value
      << m.learning.C << YAML::Key << "B" << YAML::Value << m.learning.B << YAML::Key << "epsilon"
      << YAML::Value << m.learning.epsilon << YAML::Key << "weights_dir" << YAML::Value
      << m.learning.weights_dir << YAML::EndMap;
  out << YAML::EndMap;
  const std::string path = dir + "/match.yaml";
  std::ofstream(path) << "# effective match description written by quadsoccer-launch\n" << out.c_str() << "\n";
  return path;
}

// A log path must be writable before anything starts.
void check_log_path(const std::string& log) {
  const fs::path p(log);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  if (fs::is_directory(p)) throw config::ConfigError("log path '" + log + "' is a directory");
  const bool existed = fs::exists(p);
  FILE* f = std::fopen(log.c_str(), "a");
  if (!f) throw config::ConfigError("log path '" + log + "' cannot be written: " + std::strerror(errno));
  std::fclose(f);
  if (!existed) fs::remove(p, ec);
}


// The robots' self-localisation error over the match, from the recording (empty if there is
// none or it cannot be read: the table then goes without it).
std::map<std::string, monitor::PoseErrorStats> localisation_from(const std::string& log) {
  std::map<std::string, monitor::PoseErrorStats> out;
  if (log.empty() || !fs::exists(log)) return out;
  try {
    const monitor::LogReader reader(log);
    const auto report = monitor::localisation_error(reader);
    for (const auto& r : report.robots) out[r.robot] = r;
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer match: no localisation error from " << log << ": " << e.what() << "\n";
  }
  return out;
}

void print_summaries(const std::map<RobotKey, monitor::RobotResult>& all,
                     const std::map<std::string, monitor::PoseErrorStats>& localisation) {
  for (const auto& [key, r] : all) {
    std::cout << "  " << monitor::format_robot_result(r);
    if (const auto l = localisation.find(key.name()); l != localisation.end() && l->second.samples)
      std::printf("; localisation error p50 %.2f m, p90 %.2f m", l->second.median_m, l->second.p90_m);
    std::cout << std::endl;
  }
}

std::string progress_text(const qs_msg_GameState& g, size_t robots_running) {
  static const char* phases[] = {"initial", "kick-off", "playing", "half-time", "finished"};
  char buf[256];
  std::snprintf(buf, sizeof buf, "t %6.1f / %.0f s  half %d  red %d : %d blue  robots alive %d/%d (%zu processes)  %s  %.1fx",
                g.match_time, g.duration, g.half, g.score_red, g.score_blue, g.robots_alive, g.robots_total,
                robots_running, phases[std::min<int>(g.phase, 4)], g.real_time_factor);
  return buf;
}

int do_main(int argc, char** argv) {
  CLI::App app{"quadsoccer match: simulator, one process per robot and the monitor"};
  std::string config_file = "deploy/matches/default.yaml";
  std::optional<int> red, blue;
  std::optional<double> duration;
  std::optional<uint64_t> seed;
  std::optional<uint32_t> domain;
  std::optional<std::string> log, mode, weights_dir;
  std::optional<double> learning_c;
  int respawn = 0;
  bool no_log = false;
  app.add_option("--config", config_file, "match description (deploy/matches/NAME.yaml)");
  app.add_option("--red", red, "number of red robots (numbered 1..N)")->check(CLI::Range(0, kMaxRobotNumber));
  app.add_option("--blue", blue, "number of blue robots (numbered 1..N)")->check(CLI::Range(0, kMaxRobotNumber));
  app.add_option("--duration", duration, "match length, simulated seconds");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--domain", domain, "DDS domain id (0..230)");
  app.add_option("--log", log, "recording path (SQLite)");
  app.add_flag("--no-log", no_log, "no monitor, no recording");
  app.add_option("--mode", mode, "lockstep or realtime");
  app.add_option("--weights-dir", weights_dir,
                 "where learning robots load their rule weights at the start and save them at the end (\"\" = neither)");
  app.add_option("--respawn", respawn,
                 "start a robot process again, up to this many times, when it dies during the match")
      ->check(CLI::Range(0, 100));
  app.add_option("--learning-c", learning_c, "weight a rule gains on a ball touch (the paper: 150, 120, 90)")
      ->check(CLI::Range(0.0, 1e6));
  CLI11_PARSE(app, argc, argv);

  config::MatchConfig m;
  try {
    m = config::load_match_config(config_file);
    if (red) m.red.numbers = config::numbers_1_to(*red);
    if (blue) m.blue.numbers = config::numbers_1_to(*blue);
    if (duration) m.duration = *duration;
    if (seed) m.seed = *seed;
    if (domain) m.domain = *domain;
    if (log) m.log = *log;
    if (no_log) m.log.clear();
    if (mode) m.mode = config::parse_clock_mode(*mode);
    if (weights_dir) m.learning.weights_dir = *weights_dir;
    if (learning_c) m.learning.C = *learning_c;
    m.validate();
    if (!m.log.empty()) check_log_path(m.log);
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer match: " << e.what() << "\n";
    return 2;
  }

  const std::string run_dir = (fs::temp_directory_path() / ("quadsoccer-" + std::to_string(getpid()))).string();
  fs::create_directories(run_dir);
  const std::string match_file = write_effective_match(m, run_dir);
  const std::string bin = exe_dir();
  const std::string dom = std::to_string(m.domain);

  // the launcher watches the game state like any participant in "game"
  dds::DomainConfig dc;
  dc.domain_id = m.domain;
  dds::Participant participant(dc, "launcher");
  dds::Topic<qs_msg_GameState> game_topic(participant, topics::kGameState);
  dds::Subscriber game_sub(participant, {topics::kGamePartition});
  dds::Reader<qs_msg_GameState> game_reader(game_sub, game_topic, dds::Qos::state(1));
  // the robots' status for the end-of-match table (the launcher is no robot: it may read them)
  dds::Topic<qs_msg_RobotStatus> status_topic(participant, topics::kRobotStatus);
  dds::Subscriber status_sub(participant, {"robot/*"});
  dds::Reader<qs_msg_RobotStatus> status_reader(status_sub, status_topic, dds::Qos::state(1).history_depth(64));
  std::map<RobotKey, monitor::RobotResult> summaries;
  auto take_status = [&] {
    status_reader.take_each([&](const qs_msg_RobotStatus& st, const dds_sample_info_t&) {
      monitor::RobotResult& r = summaries[RobotKey::from_msg(st.robot)];
      r.robot = RobotKey::from_msg(st.robot);
      r.role_seconds.assign(st.role_seconds._buffer, st.role_seconds._buffer + st.role_seconds._length);
      r.weights.assign(st.rule_weights._buffer, st.rule_weights._buffer + st.rule_weights._length);
      r.touches = st.touches;
      r.goals = st.goals;
      r.falls = st.falls;
    });
  };

  launcher::ProcessGroup group;
  std::cout << "quadsoccer match '" << m.name << "': " << m.red.numbers.size() << " red v " << m.blue.numbers.size()
            << " blue, " << m.duration << " s simulated, " << config::clock_mode_name(m.mode) << ", seed " << m.seed
            << ", domain " << m.domain << (m.log.empty() ? "" : ", log " + m.log) << std::endl;
  launcher::Child* monitor = nullptr;
  if (!m.log.empty()) {
    monitor = &group.start("monitor", {bin + "/quadsoccer-monitor", "--log", m.log, "--domain", dom,
                                       "--camera-every", std::to_string(m.camera_every), "--match-info", match_file});
  }
  launcher::Child& sim = group.start("sim", {bin + "/quadsoccer-sim", "--match", match_file, "--domain", dom,
                                             m.log.empty() ? "--no-wait-monitor" : "--wait-monitor"});
  for (const auto& k : m.robots())
    group.start(k.name(), {bin + "/quadsoccer-robot", "--team", team_name(k.team), "--number",
                           std::to_string(k.number), "--domain", dom, "--match", match_file});

  qs_msg_GameState game{};
  bool have_game = false;
  auto last_progress = std::chrono::steady_clock::now() - 1h;
  bool interrupted = false;
  std::map<std::string, int> respawned;  // per robot name
  while (sim.running) {
    for (launcher::Child* c : group.pump(100ms)) {
      // a robot that died while the match runs: start it again (the referee revives its
      // body when its commands come back; docs/match.md)
      if (c == &sim || c == monitor || !c->failed() || respawned[c->name] >= respawn) continue;
      const int n = ++respawned[c->name];
      c->replaced = true;
      std::cerr << "quadsoccer match: " << c->name << " died (" << c->describe_exit() << "); starting it again ("
                << n << " of " << respawn << ")" << std::endl;
      const std::string name = c->name;
      const std::vector<std::string> argv = c->argv;
      group.start(name, argv);  // may move nothing: children live in a deque
    }
    game_reader.take_each([&](const qs_msg_GameState& g, const dds_sample_info_t&) {
      game = g;
      have_game = true;
    });
    take_status();
    if (dds::Shutdown::requested()) {
      interrupted = true;
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    const auto every = isatty(STDERR_FILENO) ? 200ms : 10000ms;
    if (have_game && now - last_progress >= every) {
      size_t running = 0;
      for (auto& c : group.children()) running += c.running && c.name != "sim" && c.name != "monitor";
      group.set_progress_line(progress_text(game, running));
      last_progress = now;
    }
  }
  if (isatty(STDERR_FILENO)) std::cerr << "\n";
  // stop in order: simulator, robots, then the monitor, so that it records to the end
  group.stop(sim, 5s);
  for (auto& c : group.children())
    if (&c != monitor && &c != &sim) group.stop(c, 5s);
  if (monitor) group.stop(*monitor, 10s);

  int failures = 0;
  for (auto& c : group.children()) {
    if (c.replaced) {
      std::cerr << "quadsoccer match: " << c.name << " was restarted after it died (" << c.describe_exit() << ")\n";
      continue;
    }
    if (c.failed()) {
      std::cerr << "quadsoccer match: " << c.name << " failed (" << c.describe_exit() << ")\n";
      ++failures;
    }
  }
  std::error_code ec;
  fs::remove_all(run_dir, ec);
  if (interrupted) {
    std::cerr << "quadsoccer match: interrupted\n";
    return 130;
  }
  take_status();
  if (have_game)
    std::cout << "final: red " << game.score_red << " : " << game.score_blue << " blue after " << game.match_time
              << " s of play" << std::endl;
  print_summaries(summaries, localisation_from(m.log));
  return failures ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  dds::Shutdown::install();
  try {
    return do_main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer match: " << e.what() << "\n";
    return 1;
  }
}
