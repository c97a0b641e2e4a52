// One match as the launcher plays it, after its preflight: writes the effective match file
// for the children, starts the simulator, one process per robot and the monitor, supervises
// the start (every process ready within the start timeout, or everything stops), shows the
// progress line, announces a lost monitor at once, restarts dead robots (--respawn), stops
// everything in order at the end and prints the results. Reads the game state and referee
// events (the launcher is a participant in "game") and the robots' status; costs one DDS
// participant and a poll every 100 ms. Writes the end-of-run summary (--summary).
#pragma once

#include <array>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "common/config/match_config.hpp"
#include "common/dds/types.hpp"
#include "common/recording/localisation_error.hpp"
#include "common/recording/match_summary.hpp"
#include "common/util/json_stdout.hpp"
#include "services/launcher/process_group.hpp"

namespace qs::launcher {

// The exit codes of ./quadsoccer match, the first that applies (also in --help and README).
enum ExitCode : int {
  kClean = 0,
  kDegraded = 1,
  kBadStart = 2,
  kMonitorLost = 3,
  kInterrupted = 130
};
// Each code with what it means, for --help.
std::string exit_code_help();

struct RunOptions {
  int respawn = 0;                   // restarts per robot process that dies during play
  bool stop_on_monitor_loss = true;  // --on-monitor-loss stop (else continue)
  std::string summary;               // --summary FILE; "" = none
  bool view = false;                 // --view: the live viewer (quadsoccer-view) with the match
  int view_port = 8080;              // --port: its port (on 127.0.0.1)
  std::string secure_dir;            // --secure DIR: DDS Security, each process its identity
  // --external TEAM/N: robots of the match the launcher does not start; another program
  // joins as them (the simulator waits for them as for any robot, start_timeout_s)
  std::vector<RobotKey> external;
  const util::JsonStdout* json = nullptr;  // --json: the summary on stdout, the rest on stderr
};

// Writes the end-of-run summary `s` (with program and exit_code) to options.summary ("" =
// none) and, with --json, to stdout; returns `code`, or kBadStart when the file
// cannot be written (after saying why).
int finish_with_summary(const RunOptions& options, nlohmann::json s, int code);

class MatchRun {
 public:
  // `m` passed its preflight; `bin` is the folder of the project's programs.
  MatchRun(const config::MatchConfig& m, const RunOptions& options, std::string bin);
  ~MatchRun();
  MatchRun(const MatchRun&) = delete;
  MatchRun& operator=(const MatchRun&) = delete;

  // Plays the match to its end; returns the exit code (and writes the summary).
  int play();

 private:
  struct Dds;  // the launcher's participant and readers

  // --view: starts quadsoccer-view on the match's domain and waits until it serves (its URL
  // is then the first thing printed); false when it did not start (it says why).
  bool start_viewer();
  std::string child_summary_path(std::string name) const;  // in the run folder
  std::string weights_origin() const;
  nlohmann::json processes_json() const;
  // `argv` of a child: with the launcher's --quiet/--verbose, and --secure DIR when the match
  // is secure; the command is a debug line.
  std::vector<std::string> secured(std::vector<std::string> argv) const;
  void start();
  // Until the simulator ends, the monitor is lost (with stop) or Ctrl-C; false after a
  // failed start (everything stopped, the culprits' last lines printed).
  bool supervise();
  // One exited child: a failed start, the monitor's loss or a robot to restart.
  void on_exit(Child& c);
  void on_failed_start(Child& c);
  void on_monitor_lost(Child& c);
  void respawn(Child& c);
  void take_game();
  void take_events();
  void take_status();
  void show_progress(bool now);
  size_t robots_running() const;
  int own_goals(Team team) const;  // by that team's robots, from the GOAL events
  // Simulator, robots, then the monitor (so that it records to the end).
  void stop_in_order();
  // Prints what made the match degraded, the final score and the robots' table; returns the
  // exit code.
  int results();
  nlohmann::json summary() const;
  void remove_run_dir();

  config::MatchConfig m_;
  std::array<std::vector<std::string>, 2> role_names_;  // by Team: a team library's role names
  RunOptions options_;
  std::string bin_;
  std::string run_dir_;
  std::string match_file_;
  std::map<Team, std::vector<std::string>> rule_names_;  // of each learning team's weights
  std::map<std::string, recording::PoseErrorStats> localisation_;  // by robot, at the end
  std::unique_ptr<Dds> dds_;
  ProcessGroup group_;
  Child* sim_ = nullptr;
  Child* monitor_ = nullptr;
  Child* viewer_ = nullptr;
  std::chrono::steady_clock::time_point started_at_, start_deadline_, last_progress_;

  qs_msg_GameState game_{};
  bool have_game_ = false;
  bool started_ = false;  // the simulator left PHASE_INITIAL: every process was ready
  bool interrupted_ = false;
  bool stop_match_ = false;
  std::string start_failure_;             // one line: who and why
  std::vector<const Child*> culprits_;    // whose last lines follow it
  std::string monitor_lost_;              // "" or "at t 12.3 s (tick 1230)"
  std::map<std::string, int> respawned_;  // per robot name
  std::map<RobotKey, recording::RobotResult> results_;
  // robots the referee declared lost during play, and when they came back:
  // name -> "lost at t 3.1 s[, rejoined at t 5.0 s]"
  std::map<std::string, std::string> lost_robots_;
  std::vector<std::string> degraded_;  // what made the match less than whole
};

}  // namespace qs::launcher
