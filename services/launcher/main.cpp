// quadsoccer-launch: plays a match. Checks everything it can before any process starts
// (preflight.hpp); starts the simulator, one process per robot and the monitor as
// separate OS processes; forwards their output with a prefix; supervises the start (every
// process ready within the start timeout, or everything stops: exit 2 with the culprit's
// last lines); shows a progress line (match time, score, robots alive); announces a lost
// monitor at once; stops everything cleanly at the end or on Ctrl-C. Exit codes: kExitCodes.
// Reads the game state and referee events (the launcher is a participant in "game") and the
// robots' status; costs one DDS participant and a poll every 100 ms.
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "common/dds/convert.hpp"
#include "common/config/match_config.hpp"
#include "common/config/yaml_config.hpp"
#include "common/dds/types.hpp"
#include "services/launcher/preflight.hpp"
#include "services/launcher/process_group.hpp"
#include "common/recording/localisation_error.hpp"
#include "common/recording/match_summary.hpp"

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
  const std::string path = dir + "/match.yaml";
  std::ofstream(path) << "# effective match description written by quadsoccer-launch\n" << config::match_config_yaml(m) << "\n";
  return path;
}

// The robots' self-localisation error over the match, from the recording (empty if there is
// none or it cannot be read: the table then goes without it).
std::map<std::string, recording::PoseErrorStats> localisation_from(const std::string& log) {
  std::map<std::string, recording::PoseErrorStats> out;
  if (log.empty() || !fs::exists(log)) return out;
  try {
    const recording::LogReader reader(log);
    const auto report = recording::localisation_error(reader);
    for (const auto& r : report.robots) out[r.robot] = r;
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer match: no localisation error from " << log << ": " << e.what() << "\n";
  }
  return out;
}

// `truncated`: "" for a complete recording, else what the figures are from (they then say so).
void print_summaries(const std::map<RobotKey, recording::RobotResult>& all,
                     const std::map<std::string, recording::PoseErrorStats>& localisation,
                     const std::string& truncated) {
  for (const auto& [key, r] : all) {
    std::cout << "  " << recording::format_robot_result(r);
    if (const auto l = localisation.find(key.name());
        l != localisation.end() && l->second.samples) {
      std::printf("; localisation error p50 %.2f m, p90 %.2f m", l->second.median_m, l->second.p90_m);
      if (!truncated.empty()) std::cout << " (" << truncated << ")";
    }
    std::cout << std::endl;
  }
}

// The exit codes of ./quadsoccer match, the first that applies (also in --help and README).
enum ExitCode : int {
  kClean = 0,
  kDegraded = 1,
  kBadStart = 2,
  kMonitorLost = 3,
  kInterrupted = 130
};
constexpr std::pair<int, const char*> kExitCodes[] = {
    {kClean,
     "the match was played to its end, every robot in it throughout, recorded (unless --no-log)"},
    {kDegraded,
     "the match finished degraded: a process failed during play or a robot was lost (the output "
     "says which)"},
    {kBadStart,
     "bad input (flags, match or referenced files; nothing started) or a failed start (a process "
     "died or "
     "was not ready within the start timeout; everything stopped)"},
    {kMonitorLost, "the monitor was lost during the match: the recording is incomplete"},
    {kInterrupted, "interrupted (Ctrl-C, SIGTERM)"},
};

std::string exit_code_help() {
  std::string text = "Exit codes (the first that applies):\n";
  for (const auto& [code, what] : kExitCodes)
    text += "  " + std::to_string(code) + "  " + what + "\n";
  return text;
}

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

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", s);
  return buf;
}

// A child's last lines, indented, on stderr (after the one line saying what happened).
void print_tail(const launcher::Child& c) {
  for (const auto& l : c.tail) std::cerr << "  [" << c.name << "] " << l << "\n";
  if (c.tail.empty()) std::cerr << "  [" << c.name << "] (no output)\n";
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
  app.footer(exit_code_help());
  std::string config_file = "deploy/matches/default.yaml";
  std::optional<int> red, blue;
  std::optional<double> duration;
  std::optional<std::string> seed, log, mode, weights_dir;
  std::optional<uint32_t> domain;
  std::optional<double> learning_c;
  int respawn = 0;
  bool no_log = false;
  std::string on_monitor_loss = "stop";
  app.add_option("--config", config_file, "match description (deploy/matches/NAME.yaml)");
  app.add_option("--red", red, "number of red robots (numbered 1..N)")->check(CLI::Range(0, kMaxRobotNumber));
  app.add_option("--blue", blue, "number of blue robots (numbered 1..N)")->check(CLI::Range(0, kMaxRobotNumber));
  app.add_option("--duration", duration, "match length, simulated seconds");
  app.add_option("--seed", seed, "random seed, a whole number in [0, 9e15]");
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
  app.add_option("--on-monitor-loss", on_monitor_loss,
                 "when the monitor dies during the match: stop (the match, exit 3) or continue "
                 "(play on unrecorded, "
                 "exit 3 at the end)")
      ->check(CLI::IsMember({"stop", "continue"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "quadsoccer match: " << e.what() << " (see --help)\n";
    return kBadStart;
  }

  const std::string bin = exe_dir();
  config::MatchConfig m;
  try {
    m = config::load_match_config(config_file);
    if (red) m.red.numbers = config::numbers_1_to(*red);
    if (blue) m.blue.numbers = config::numbers_1_to(*blue);
    if (duration) m.duration = *duration;
    if (seed) m.seed = parse_seed(*seed);
    if (domain) m.domain = *domain;
    if (log) m.log = *log;
    if (no_log) m.log.clear();
    if (mode) m.mode = config::parse_clock_mode(*mode);
    if (weights_dir) m.learning.weights_dir = *weights_dir;
    if (learning_c) m.learning.C = *learning_c;
    launcher::preflight(m, bin, !m.log.empty());
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer match: " << e.what() << "\n";
    return kBadStart;
  }
  const bool stop_on_monitor_loss = on_monitor_loss == "stop";

  const std::string run_dir = (fs::temp_directory_path() / ("quadsoccer-" + std::to_string(getpid()))).string();
  fs::create_directories(run_dir);
  const std::string match_file = write_effective_match(m, run_dir);
  const std::string dom = std::to_string(m.domain);
  auto remove_run_dir = [&] {
    std::error_code ec;
    fs::remove_all(run_dir, ec);
  };

  // the launcher watches the game state and the referee's events like any participant in "game"
  dds::DomainConfig dc;
  dc.domain_id = m.domain;
  dds::Participant participant(dc, "launcher");
  dds::Topic<qs_msg_GameState> game_topic(participant, topics::kGameState);
  dds::Topic<qs_msg_RefereeEvent> event_topic(participant, topics::kRefereeEvent);
  dds::Subscriber game_sub(participant, {topics::kGamePartition});
  dds::Reader<qs_msg_GameState> game_reader(game_sub, game_topic, dds::Qos::state(1));
  dds::Reader<qs_msg_RefereeEvent> event_reader(game_sub, event_topic, dds::Qos::events(64));
  // the robots' status for the end-of-match table (the launcher is no robot: it may read them)
  dds::Topic<qs_msg_RobotStatus> status_topic(participant, topics::kRobotStatus);
  dds::Subscriber status_sub(participant, {"robot/*"});
  dds::Reader<qs_msg_RobotStatus> status_reader(status_sub, status_topic, dds::Qos::state(1).history_depth(64));
  std::map<RobotKey, recording::RobotResult> summaries;
  auto take_status = [&] {
    status_reader.take_each([&](const qs_msg_RobotStatus& st, const dds_sample_info_t&) {
      recording::RobotResult& r = summaries[dds::from_msg(st.robot)];
      r.robot = dds::from_msg(st.robot);
      r.role_seconds.assign(st.role_seconds._buffer, st.role_seconds._buffer + st.role_seconds._length);
      r.weights.assign(st.rule_weights._buffer, st.rule_weights._buffer + st.rule_weights._length);
      r.touches = st.touches;
      r.goals = st.goals;
      r.falls = st.falls;
    });
  };
  // robots the referee declared lost during play, and when they came back
  std::map<std::string, std::string>
      lost_robots;  // name -> "lost at t 3.1 s[, rejoined at t 5.0 s]"
  auto take_events = [&] {
    event_reader.take_each([&](const qs_msg_RefereeEvent& e, const dds_sample_info_t&) {
      if (!e.has_robot) return;
      const std::string name = dds::from_msg(e.robot).name();
      if (e.kind == qs_msg_EVENT_ROBOT_LOST)
        lost_robots[name] += std::string(lost_robots[name].empty() ? "" : ", ") + "lost at t " +
                             seconds_text(e.match_time) + " s";
      if (e.kind == qs_msg_EVENT_ROBOT_JOINED && lost_robots.count(name))
        lost_robots[name] += ", rejoined at t " + seconds_text(e.match_time) + " s";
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
  // the simulator leaves PHASE_INITIAL only once every robot and the monitor are matched;
  // not by the start timeout, it exits 2 naming who is missing (never "starts anyway")
  launcher::Child& sim =
      group.start("sim", {bin + "/quadsoccer-sim", "--match", match_file, "--domain", dom,
                          m.log.empty() ? "--no-wait-monitor" : "--wait-monitor", "--start-timeout",
                          std::to_string(m.start_timeout)});
  for (const auto& k : m.robots())
    group.start(k.name(), {bin + "/quadsoccer-robot", "--team", team_name(k.team), "--number",
                           std::to_string(k.number), "--domain", dom, "--match", match_file});
  const auto started_at = std::chrono::steady_clock::now();
  // the launcher's own bound, for a simulator that hangs before its start timeout can fire
  const auto start_deadline =
      started_at + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(m.start_timeout + 5.0));

  qs_msg_GameState game{};
  bool have_game = false;
  bool started = false;  // the simulator left PHASE_INITIAL: every process was ready
  auto last_progress = std::chrono::steady_clock::now() - 1h;
  bool interrupted = false;
  std::string start_failure;                     // one line: who and why
  std::vector<const launcher::Child*> culprits;  // whose last lines follow it
  std::string monitor_lost;                      // "" or "at t 12.3 s (tick 1230)"
  bool stop_match = false;
  std::map<std::string, int> respawned;  // per robot name
  auto robots_running = [&] {
    size_t n = 0;
    for (auto& c : group.children()) n += c.running && &c != &sim && &c != monitor;
    return n;
  };
  auto progress_suffix = [&] {
    return monitor_lost.empty() ? std::string() : "  MONITOR LOST " + monitor_lost + ": unrecorded";
  };
  while (sim.running && !stop_match) {
    const std::vector<launcher::Child*> exited = group.pump(100ms);
    game_reader.take_each([&](const qs_msg_GameState& g, const dds_sample_info_t&) {
      game = g;
      have_game = true;
    });
    if (!started && have_game && game.phase != qs_msg_PHASE_INITIAL) {
      started = true;
      std::cout << "quadsoccer match: every process ready after "
                << seconds_text(
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - started_at)
                           .count())
                << " s; kick-off" << std::endl;
    }
    for (launcher::Child* c : exited) {
      if (!started) {
        // before kick-off any exit is a failed start
        start_failure = c->name + " " + (c->failed() ? "failed" : "exited") + " before kick-off (" +
                        c->describe_exit() + ")";
        culprits = {c};
        if (c == &sim && WIFEXITED(c->status) && WEXITSTATUS(c->status) == 2)
          for (const auto& l : c->tail)
            if (const auto at = l.find("start timeout: "); at != std::string::npos) {
              start_failure = l.substr(at + 15);
              for (const auto& other : group.children())
                if (l.find(other.name + " (") != std::string::npos) culprits.push_back(&other);
            }
        break;
      }
      if (c == monitor) {
        // loud at once: stderr and the progress line, with the match time it happened
        char at[64];
        std::snprintf(at, sizeof at, "at t %.1f s (tick %u)", game.match_time, game.tick);
        monitor_lost = at;
        std::cerr << (isatty(STDERR_FILENO) ? "\n" : "") << "quadsoccer match: monitor lost "
                  << monitor_lost << " (" << c->describe_exit() << "): the recording " << m.log
                  << " ends there; "
                  << (stop_on_monitor_loss ? "stopping the match (--on-monitor-loss stop)"
                                           : "playing on unrecorded (--on-monitor-loss continue)")
                  << std::endl;
        print_tail(*c);
        group.set_progress_line(progress_text(game, robots_running()) + progress_suffix());
        stop_match = stop_on_monitor_loss;
        continue;
      }
      // a robot that died while the match runs: start it again (the referee revives its
      // body when its commands come back; docs/match.md)
      if (c == &sim || !c->failed() || respawned[c->name] >= respawn) continue;
      const int n = ++respawned[c->name];
      c->replaced = true;
      std::cerr << "quadsoccer match: " << c->name << " died (" << c->describe_exit() << "); starting it again ("
                << n << " of " << respawn << ")" << std::endl;
      const std::string name = c->name;
      const std::vector<std::string> argv = c->argv;
      group.start(name, argv);  // may move nothing: children live in a deque
    }
    if (!started && start_failure.empty() && std::chrono::steady_clock::now() > start_deadline) {
      start_failure = "the simulator did not start the match within " +
                      seconds_text(m.start_timeout) + " s (start timeout) and did not say why";
      culprits = {&sim};
    }
    if (dds::Shutdown::requested()) {
      interrupted = true;
      break;
    }
    if (!start_failure.empty()) {
      std::cerr << "quadsoccer match: " << start_failure << "; stopping everything" << std::endl;
      group.stop_all(3s);  // first, so that the culprits' last lines include their final words
      for (const auto* c : culprits) print_tail(*c);
      remove_run_dir();
      return kBadStart;
    }
    take_events();
    take_status();
    const auto now = std::chrono::steady_clock::now();
    const auto every = isatty(STDERR_FILENO) ? 200ms : 10000ms;
    if (have_game && now - last_progress >= every) {
      group.set_progress_line(progress_text(game, robots_running()) + progress_suffix());
      last_progress = now;
    }
  }
  if (isatty(STDERR_FILENO)) std::cerr << "\n";
  // stop in order: simulator, robots, then the monitor, so that it records to the end
  group.stop(sim, 5s);
  for (auto& c : group.children())
    if (&c != monitor && &c != &sim) group.stop(c, 5s);
  if (monitor) group.stop(*monitor, 10s);

  std::vector<std::string> degraded;  // what made the match less than whole
  for (auto& c : group.children()) {
    if (&c == monitor && !monitor_lost.empty()) continue;  // reported as the monitor loss
    if (c.replaced) {
      std::cerr << "quadsoccer match: " << c.name << " was restarted after it died (" << c.describe_exit() << ")\n";
      degraded.push_back(c.name + " died and was restarted");
      continue;
    }
    if (c.failed()) {
      std::cerr << "quadsoccer match: " << c.name << " failed (" << c.describe_exit() << ")\n";
      degraded.push_back(c.name + " failed (" + c.describe_exit() + ")");
    }
  }
  remove_run_dir();
  if (interrupted) {
    std::cerr << "quadsoccer match: interrupted\n";
    return kInterrupted;
  }
  take_events();
  take_status();
  for (const auto& [name, what] : lost_robots) degraded.push_back(name + " " + what);
  if (have_game)
    std::cout << "final: red " << game.score_red << " : " << game.score_blue << " blue after "
              << game.match_time << " s of play"
              << (stop_match ? " (stopped: the monitor was lost)" : "") << std::endl;
  print_summaries(summaries, localisation_from(m.log),
                  monitor_lost.empty()
                      ? ""
                      : "from a truncated recording, up to the monitor's loss " + monitor_lost);
  if (!monitor_lost.empty()) {
    std::cerr << "quadsoccer match: the recording is incomplete: the monitor was lost "
              << monitor_lost << "; " << m.log << " holds the match up to there\n";
    return kMonitorLost;
  }
  if (!degraded.empty()) {
    std::string list;
    for (const auto& d : degraded) list += (list.empty() ? "" : "; ") + d;
    std::cerr << "quadsoccer match: the match finished degraded: " << list << "\n";
    return kDegraded;
  }
  return kClean;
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
