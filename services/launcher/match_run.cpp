#include "services/launcher/match_run.hpp"

#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/dds/convert.hpp"
#include "common/dds/dds.hpp"
#include "common/recording/localisation_error.hpp"
#include "common/util/log.hpp"
#include "common/util/run_summary.hpp"
#include "services/robot/strategy/strategy.hpp"
#include "services/robot/strategy/team_loader.hpp"

namespace qs::launcher {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// "" when a TCP server can listen on 127.0.0.1:port now, else why not (the viewer's own
// bind decides; this only lets a busy port fail before any process starts)
std::string port_unavailable(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return std::strerror(errno);
  const int yes = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  const std::string why = ok ? "" : std::strerror(errno);
  close(fd);
  return why;
}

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

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", s);
  return buf;
}

// A child's last lines, indented, on stderr (after the one line saying what happened).
void print_tail(const Child& c) {
  for (const auto& l : c.tail) std::cerr << "  [" << c.name << "] " << l << "\n";
  if (c.tail.empty()) std::cerr << "  [" << c.name << "] (no output)\n";
}

std::string progress_text(const qs_msg_GameState& g, size_t robots_running) {
  static const char* phases[] = {"initial", "kick-off", "playing", "half-time", "finished"};
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "t %6.1f / %.0f s  half %d  red %d : %d blue  robots alive %d/%d (%zu processes)  %s  %.1fx",
      g.match_time, g.duration, g.half, g.score_red, g.score_blue, g.robots_alive, g.robots_total,
      robots_running, phases[std::min<int>(g.phase, 4)], g.real_time_factor);
  return buf;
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
    spdlog::warn("quadsoccer match: no localisation error from {}: {}", log, e.what());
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
      std::printf("; localisation error p50 %.2f m, p90 %.2f m", l->second.median_m,
                  l->second.p90_m);
      if (!truncated.empty()) std::cout << " (" << truncated << ")";
    }
    std::cout << std::endl;
  }
}

// "sim: hash trail digest 0x... over N ticks" among the simulator's last lines: the digest
// and the tick count, or empty.
std::pair<std::string, long long> hash_trail(const Child& sim) {
  for (auto l = sim.tail.rbegin(); l != sim.tail.rend(); ++l) {
    char digest[32] = {};
    long long ticks = 0;
    const auto at = l->find("hash trail digest ");
    if (at != std::string::npos &&
        std::sscanf(l->c_str() + at, "hash trail digest %31s over %lld ticks", digest, &ticks) == 2)
      return {digest, ticks};
  }
  return {"", 0};
}

}  // namespace

std::string exit_code_help() {
  std::string text = "Exit codes (the first that applies):\n";
  for (const auto& [code, what] : kExitCodes)
    text += "  " + std::to_string(code) + "  " + what + "\n";
  return text;
}

int finish_with_summary(const RunOptions& options, nlohmann::json s, int code) {
  nlohmann::json out = {{"program", "quadsoccer-launch"}, {"exit_code", code}};
  out.update(s);
  if (options.json && !options.json->print(out))
    spdlog::error("quadsoccer match: --json: cannot write the summary to stdout");
  std::string error;
  if (!util::write_run_summary(options.summary, out, &error)) {
    std::cerr << "quadsoccer match: " << error << "\n";
    return kBadStart;
  }
  return code;
}

struct MatchRun::Dds {
  Dds(uint32_t domain, const std::string& secure_dir)
      : participant(domain_config(domain, secure_dir), "launcher"),
        game_topic(participant, topics::kGameState),
        event_topic(participant, topics::kRefereeEvent),
        game_sub(participant, {topics::kGamePartition}),
        game_reader(game_sub, game_topic, dds::Qos::state(1)),
        event_reader(game_sub, event_topic, dds::Qos::events(64)),
        status_topic(participant, topics::kRobotStatus),
        status_sub(participant, {"robot/*"}),
        status_reader(status_sub, status_topic, dds::Qos::state(1).history_depth(64)) {}
  static dds::DomainConfig domain_config(uint32_t domain, const std::string& secure_dir) {
    dds::DomainConfig dc;
    dc.domain_id = domain;
    dc.secure_dir = secure_dir;
    return dc;
  }
  // the launcher watches the game state and the referee's events like any participant in "game"
  dds::Participant participant;
  dds::Topic<qs_msg_GameState> game_topic;
  dds::Topic<qs_msg_RefereeEvent> event_topic;
  dds::Subscriber game_sub;
  dds::Reader<qs_msg_GameState> game_reader;
  dds::Reader<qs_msg_RefereeEvent> event_reader;
  // the robots' status for the end-of-match table (the launcher is no robot: it may read them)
  dds::Topic<qs_msg_RobotStatus> status_topic;
  dds::Subscriber status_sub;
  dds::Reader<qs_msg_RobotStatus> status_reader;
};

MatchRun::MatchRun(const config::MatchConfig& m, const RunOptions& options, std::string bin)
    : m_(m), options_(options), bin_(std::move(bin)) {
  // the effective match description every child reads, so all agree on one configuration
  run_dir_ = (fs::temp_directory_path() / ("quadsoccer-" + std::to_string(getpid()))).string();
  fs::create_directories(run_dir_);
  match_file_ = run_dir_ + "/match.yaml";
  std::ofstream(match_file_) << "# effective match description written by quadsoccer-launch\n"
                             << config::match_config_yaml(m_) << "\n";
  rule_names_ = strategy::team_rule_names(m_, false);
  // --quiet: the children's own output (their end-of-run figures) stays in their tails
  group_.set_relay_output(util::log_level() != util::LogLevel::kQuiet);
  dds_ = std::make_unique<Dds>(m_.domain, options_.secure_dir);
  // the names of a team library's roles (preflight has loaded and checked it)
  for (auto& [team, names] : strategy::team_role_names(m_, false))
    role_names_[static_cast<int>(team)] = names;
}

MatchRun::~MatchRun() { remove_run_dir(); }

void MatchRun::remove_run_dir() {
  std::error_code ec;
  fs::remove_all(run_dir_, ec);
}

int MatchRun::play() {
  if (options_.view && !start_viewer()) {
    remove_run_dir();
    return finish_with_summary(options_, {{"error", "the viewer did not start"}}, kBadStart);
  }
  start();
  if (!supervise()) return finish_with_summary(options_, summary(), kBadStart);
  stop_in_order();
  // the results first (they fill what the summary reports), then the summary, which reads
  // the children's summaries from the run folder, then the folder goes
  const int code = results();
  const nlohmann::json s = summary();
  remove_run_dir();
  return finish_with_summary(options_, s, code);
}

bool MatchRun::start_viewer() {
  // the viewer takes about half a second to load (OpenCV's codecs); it starts beside the
  // match's processes rather than before them, and its port is checked here so that a busy
  // one still stops everything before it starts
  if (const std::string why = port_unavailable(options_.view_port); !why.empty()) {
    spdlog::error(
        "quadsoccer match: the viewer cannot listen on 127.0.0.1:{} ({}); nothing was "
        "started",
        options_.view_port, why);
    return false;
  }
  spdlog::info("quadsoccer match: live viewer at http://127.0.0.1:{}/", options_.view_port);
  viewer_ = &group_.start(
      "viewer", secured({bin_ + "/quadsoccer-view", "--domain", std::to_string(m_.domain),
                         "--match", match_file_, "--port", std::to_string(options_.view_port),
                         "--summary", child_summary_path("viewer")}));
  return true;
}

std::vector<std::string> MatchRun::secured(std::vector<std::string> argv) const {
  for (const std::string& flag : util::child_log_flags()) argv.push_back(flag);
  if (!options_.secure_dir.empty()) {
    argv.push_back("--secure");
    argv.push_back(options_.secure_dir);
  }
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + a;
  spdlog::debug("quadsoccer match: starting {}", line);
  return argv;
}

void MatchRun::start() {
  const std::string dom = std::to_string(m_.domain);
  spdlog::info(
      "quadsoccer match '{}': {} red v {} blue, {:g} s simulated, {}, seed {}, domain {}{}, {}",
      m_.name, m_.red.numbers.size(), m_.blue.numbers.size(), m_.duration,
      config::clock_mode_name(m_.mode), m_.seed, m_.domain, m_.log.empty() ? "" : ", log " + m_.log,
      weights_origin());
  if (!m_.log.empty())
    monitor_ =
        &group_.start("monitor", secured({bin_ + "/quadsoccer-monitor", "--log", m_.log, "--domain",
                                          dom, "--camera-every", std::to_string(m_.camera_every),
                                          // the simulator sends it the frames due alone
                                          "--camera-from", "record", "--match-info", match_file_,
                                          "--summary", child_summary_path("monitor")}));
  // the simulator leaves PHASE_INITIAL only once every robot and the monitor are matched;
  // not by the start timeout, it exits 2 naming who is missing (never "starts anyway")
  sim_ = &group_.start(
      "sim", secured({bin_ + "/quadsoccer-sim", "--match", match_file_, "--domain", dom,
                      m_.log.empty() ? "--no-wait-monitor" : "--wait-monitor", "--start-timeout",
                      std::to_string(m_.start_timeout), "--summary", child_summary_path("sim")}));
  for (const auto& k : m_.robots()) {
    if (std::find(options_.external.begin(), options_.external.end(), k) !=
        options_.external.end()) {
      spdlog::warn("quadsoccer match: {} is external: start its program on domain {} within {} s",
                   k.name(), dom, seconds_text(m_.start_timeout));
      continue;
    }
    group_.start(k.name(),
                 secured({bin_ + "/quadsoccer-robot", "--team", team_name(k.team), "--number",
                          std::to_string(k.number), "--domain", dom, "--match", match_file_,
                          "--summary", child_summary_path(k.name())}));
  }
  started_at_ = std::chrono::steady_clock::now();
  // the launcher's own bound, for a simulator that hangs before its start timeout can fire
  start_deadline_ = started_at_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(m_.start_timeout + 5.0));
  last_progress_ = started_at_ - 1h;
}

bool MatchRun::supervise() {
  while (sim_->running && !stop_match_) {
    const std::vector<Child*> exited = group_.pump(100ms);
    take_game();
    for (Child* c : exited) {
      on_exit(*c);
      if (!start_failure_.empty()) break;
    }
    if (!started_ && start_failure_.empty() && std::chrono::steady_clock::now() > start_deadline_) {
      start_failure_ = "the simulator did not start the match within " +
                       seconds_text(m_.start_timeout) + " s (start timeout) and did not say why";
      culprits_ = {sim_};
    }
    if (dds::Shutdown::requested()) {
      interrupted_ = true;
      break;
    }
    if (!start_failure_.empty()) {
      spdlog::error("quadsoccer match: {}; stopping everything", start_failure_);
      group_.stop_all(3s);  // first, so that the culprits' last lines include their final words
      for (const auto* c : culprits_) print_tail(*c);
      remove_run_dir();
      return false;
    }
    take_events();
    take_status();
    show_progress(false);
  }
  return true;
}

void MatchRun::take_game() {
  dds_->game_reader.take_each([&](const qs_msg_GameState& g, const dds_sample_info_t&) {
    game_ = g;
    have_game_ = true;
  });
  if (!started_ && have_game_ && game_.phase != qs_msg_PHASE_INITIAL) {
    started_ = true;
    spdlog::info(
        "quadsoccer match: every process ready after {} s; kick-off",
        seconds_text(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started_at_).count()));
  }
}

void MatchRun::on_exit(Child& c) {
  if (!started_) return on_failed_start(c);  // before kick-off any exit is a failed start
  if (&c == monitor_) return on_monitor_lost(c);
  // a robot that died while the match runs: start it again (the referee revives its body
  // when its commands come back; docs/match.md)
  if (&c == sim_ || &c == viewer_ || !c.failed() || respawned_[c.name] >= options_.respawn) return;
  respawn(c);
}

void MatchRun::on_failed_start(Child& c) {
  start_failure_ = c.name + " " + (c.failed() ? "failed" : "exited") + " before kick-off (" +
                   c.describe_exit() + ")";
  culprits_ = {&c};
  if (&c != sim_ || !WIFEXITED(c.status) || WEXITSTATUS(c.status) != 2) return;
  // the simulator's start timeout names who was not ready
  for (const auto& l : c.tail)
    if (const auto at = l.find("start timeout: "); at != std::string::npos) {
      start_failure_ = l.substr(at + 15);
      for (const auto& other : group_.children())
        if (l.find(other.name + " (") != std::string::npos) culprits_.push_back(&other);
    }
}

void MatchRun::on_monitor_lost(Child& c) {
  // loud at once: stderr and the progress line, with the match time it happened
  char at[64];
  std::snprintf(at, sizeof at, "at t %.1f s (tick %u)", game_.match_time, game_.tick);
  monitor_lost_ = at;
  if (isatty(STDERR_FILENO)) std::cerr << "\n";
  spdlog::error("quadsoccer match: monitor lost {} ({}): the recording {} ends there; {}",
                monitor_lost_, c.describe_exit(), m_.log,
                options_.stop_on_monitor_loss
                    ? "stopping the match (--on-monitor-loss stop)"
                    : "playing on unrecorded (--on-monitor-loss continue)");
  print_tail(c);
  show_progress(true);
  stop_match_ = options_.stop_on_monitor_loss;
}

void MatchRun::respawn(Child& c) {
  const int n = ++respawned_[c.name];
  c.replaced = true;
  spdlog::warn("quadsoccer match: {} died ({}); starting it again ({} of {})", c.name,
               c.describe_exit(), n, options_.respawn);
  const std::string name = c.name;
  const std::vector<std::string> argv = c.argv;
  group_.start(name, argv);  // may move nothing: children live in a deque
}

void MatchRun::take_events() {
  dds_->event_reader.take_each([&](const qs_msg_RefereeEvent& e, const dds_sample_info_t&) {
    if (!e.has_robot) return;
    const RobotKey who = dds::from_msg(e.robot);
    const std::string name = who.name();
    if (e.kind == qs_msg_EVENT_GOAL && recording::is_own_goal(dds::from_msg(e.team), who)) {
      recording::RobotResult& r = results_[who];
      r.robot = who;
      ++r.own_goals;
    }
    if (e.kind == qs_msg_EVENT_ROBOT_LOST)
      lost_robots_[name] += std::string(lost_robots_[name].empty() ? "" : ", ") + "lost at t " +
                            seconds_text(e.match_time) + " s";
    if (e.kind == qs_msg_EVENT_ROBOT_JOINED && lost_robots_.count(name))
      lost_robots_[name] += ", rejoined at t " + seconds_text(e.match_time) + " s";
  });
}

void MatchRun::take_status() {
  dds_->status_reader.take_each([&](const qs_msg_RobotStatus& st, const dds_sample_info_t&) {
    recording::RobotResult& r = results_[dds::from_msg(st.robot)];
    r.robot = dds::from_msg(st.robot);
    r.role_names = role_names_[static_cast<int>(r.robot.team)];
    r.role_seconds.assign(st.role_seconds._buffer,
                          st.role_seconds._buffer + st.role_seconds._length);
    r.weights.assign(st.rule_weights._buffer, st.rule_weights._buffer + st.rule_weights._length);
    if (const auto n = rule_names_.find(r.robot.team); n != rule_names_.end() && !r.weights.empty())
      r.rule_names = n->second;
    r.touches = st.touches;
    r.goals = st.goals;
    r.falls = st.falls;
  });
}

int MatchRun::own_goals(Team team) const {
  int n = 0;
  for (const auto& [key, r] : results_) n += key.team == team ? static_cast<int>(r.own_goals) : 0;
  return n;
}

size_t MatchRun::robots_running() const {
  size_t n = 0;
  for (const auto& c : group_.children())
    n += c.running && &c != sim_ && &c != monitor_ && &c != viewer_;
  return n;
}

// `now`: redraw at once (the monitor's loss); else at most every 200 ms on a terminal,
// every 10 s into a file.
void MatchRun::show_progress(bool now) {
  const std::string suffix =
      monitor_lost_.empty() ? std::string() : "  MONITOR LOST " + monitor_lost_ + ": unrecorded";
  if (util::log_level() == util::LogLevel::kQuiet) return;  // the progress is an info line
  if (now) {
    group_.set_progress_line(progress_text(game_, robots_running()) + suffix);
    return;
  }
  const auto t = std::chrono::steady_clock::now();
  const auto every = isatty(STDERR_FILENO) ? 200ms : 10000ms;
  if (have_game_ && t - last_progress_ >= every) {
    group_.set_progress_line(progress_text(game_, robots_running()) + suffix);
    last_progress_ = t;
  }
}

void MatchRun::stop_in_order() {
  if (isatty(STDERR_FILENO)) std::cerr << "\n";
  group_.stop(*sim_, 5s);
  for (auto& c : group_.children())
    if (&c != monitor_ && &c != sim_) group_.stop(c, 5s);
  // the monitor writes the decoded tables at its clean end: about 1.4 s per simulated
  // minute of 3 v 3 on a loaded 2-core machine, so its grace grows with the match and with
  // the robots in it (11 v 11 records almost four times the samples)
  const double robots_factor = std::max(1.0, static_cast<double>(m_.robots().size()) / 6.0);
  if (monitor_)
    group_.stop(*monitor_, std::chrono::milliseconds(static_cast<long>(
                               10000 + 100.0 * robots_factor *
                                           std::max(0.0, static_cast<double>(m_.duration)))));
  for (auto& c : group_.children()) {
    if (&c == monitor_ && !monitor_lost_.empty()) continue;  // reported as the monitor loss
    if (c.replaced) {
      spdlog::warn("quadsoccer match: {} was restarted after it died ({})", c.name,
                   c.describe_exit());
      degraded_.push_back(c.name + " died and was restarted");
      continue;
    }
    if (c.failed()) {
      spdlog::error("quadsoccer match: {} failed ({})", c.name, c.describe_exit());
      degraded_.push_back(c.name + " failed (" + c.describe_exit() + ")");
    }
  }
}

int MatchRun::results() {
  if (interrupted_) {
    spdlog::warn("quadsoccer match: interrupted");
    return kInterrupted;
  }
  take_events();
  take_status();
  for (const auto& [name, what] : lost_robots_) degraded_.push_back(name + " " + what);
  if (have_game_)
    std::cout << "final: red " << game_.score_red << " : " << game_.score_blue << " blue after "
              << game_.match_time << " s of play"
              << (stop_match_ ? " (stopped: the monitor was lost)" : "") << "; own goals: red "
              << own_goals(Team::kRed) << ", blue " << own_goals(Team::kBlue) << std::endl;
  localisation_ = localisation_from(m_.log);
  print_summaries(results_, localisation_,
                  monitor_lost_.empty()
                      ? ""
                      : "from a truncated recording, up to the monitor's loss " + monitor_lost_);
  if (!monitor_lost_.empty()) {
    spdlog::error(
        "quadsoccer match: the recording is incomplete: the monitor was lost {}; {} holds the "
        "match up to there",
        monitor_lost_, m_.log);
    return kMonitorLost;
  }
  if (!degraded_.empty()) {
    std::string list;
    for (const auto& d : degraded_) list += (list.empty() ? "" : "; ") + d;
    spdlog::warn("quadsoccer match: the match finished degraded: {}", list);
    return kDegraded;
  }
  return kClean;
}

// Which weights the learning robots start from, for the match's first line.
std::string MatchRun::weights_origin() const {
  const std::string& dir = m_.learning.weights_dir;
  if (dir.empty()) return "fresh weights (the rule file's)";
  size_t carried = 0;
  std::error_code ec;
  for (const auto& k : m_.robots())
    carried += fs::exists(
        fs::path(dir) / (std::string(team_name(k.team)) + "_" + std::to_string(k.number) + ".yaml"),
        ec);
  return carried ? "weights carried from " + dir + " (" + std::to_string(carried) +
                       " robots' files; saved there at the end)"
                 : "fresh weights, saved to " + dir + " at the end";
}

std::string MatchRun::child_summary_path(std::string name) const {
  std::replace(name.begin(), name.end(), '/', '-');
  return run_dir_ + "/summary-" + name + ".json";
}

// Every process the match started (a restarted robot once per start): its kind, the CPU it
// used (from wait4) and its own --summary, so one file holds the whole match's figures.
nlohmann::json MatchRun::processes_json() const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : group_.children()) {
    const std::string kind = (&c == sim_ || &c == monitor_ || &c == viewer_) ? c.name : "robot";
    nlohmann::json child = nullptr;
    std::ifstream in(child_summary_path(c.name));
    if (in) child = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (child.is_discarded()) child = nullptr;
    out.push_back({{"process", c.name},
                   {"kind", kind},
                   {"cpu_s", c.cpu_s < 0 ? nlohmann::json(nullptr) : nlohmann::json(c.cpu_s)},
                   {"summary", child}});
  }
  rusage self{};
  getrusage(RUSAGE_SELF, &self);
  out.push_back(
      {{"process", "launcher"},
       {"kind", "launcher"},
       {"cpu_s", static_cast<double>(self.ru_utime.tv_sec + self.ru_stime.tv_sec) +
                     static_cast<double>(self.ru_utime.tv_usec + self.ru_stime.tv_usec) / 1e6},
       {"summary", nullptr}});
  return out;
}

nlohmann::json MatchRun::summary() const {
  nlohmann::json s = {{"match", m_.name},
                      {"seed", m_.seed},
                      {"started", started_},
                      {"interrupted", interrupted_},
                      {"start_failure", start_failure_},
                      {"degraded", degraded_}};
  if (have_game_) {
    s["score"] = {{"red", game_.score_red}, {"blue", game_.score_blue}};
    s["match_time_s"] = game_.match_time;
  }
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& [key, r] : results_) {
    const auto lost = lost_robots_.find(key.name());
    nlohmann::json robot = recording::robot_result_json(r);
    robot["lost"] = lost == lost_robots_.end() ? "" : lost->second;
    if (const auto l = localisation_.find(key.name());
        l != localisation_.end() && l->second.samples)
      robot["localisation_error_m"] = {
          {"p50", l->second.median_m}, {"p90", l->second.p90_m}, {"samples", l->second.samples}};
    robots.push_back(robot);
  }
  s["robots"] = robots;
  // own goals by each team's robots (counted in the other team's score, in nobody's goals)
  s["own_goals"] = {{"red", own_goals(Team::kRed)}, {"blue", own_goals(Team::kBlue)}};
  nlohmann::json failed = nlohmann::json::array();
  for (const auto& c : group_.children())
    if (c.failed() || c.replaced)
      failed.push_back(
          {{"process", c.name}, {"exit", c.describe_exit()}, {"restarted", c.replaced}});
  s["failed_processes"] = failed;
  s["processes"] = processes_json();
  if (m_.log.empty()) {
    s["recording"] = nullptr;
  } else {
    s["recording"] = {{"path", m_.log},
                      {"complete", started_ && !interrupted_ && monitor_lost_.empty() && monitor_ &&
                                       !monitor_->failed()}};
  }
  if (sim_) {
    const auto [digest, ticks] = hash_trail(*sim_);
    if (!digest.empty()) {
      s["hash_trail_digest"] = digest;
      s["hash_trail_ticks"] = ticks;
    }
  }
  return s;
}

}  // namespace qs::launcher
