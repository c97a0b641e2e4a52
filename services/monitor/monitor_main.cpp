// quadsoccer-monitor: records every topic of every partition of a domain into SQLite, then
// (at a clean end, unless --no-decode) writes the decoded tables into it in one pass.
// Exit codes: 0 clean stop; 2 bad input (flags, an unwritable log path), before joining DDS;
// 3 the log failed while recording (disk full, I/O error), announced at once on stderr.
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "common/config/match_config.hpp"
#include "common/config/yaml_config.hpp"
#include "common/dds/process_main.hpp"
#include "common/dds/security.hpp"
#include "common/recording/decoded_tables.hpp"
#include "common/recording/log_format.hpp"
#include "common/recording/log_writer.hpp"
#include "common/recording/losses.hpp"
#include "common/recording/match_summary.hpp"
#include "common/util/cli.hpp"
#include "common/util/clock.hpp"
#include "common/util/run_summary.hpp"
#include "qs_idl_text.hpp"
#include "services/monitor/recorder.hpp"
#include "services/robot/strategy/strategy.hpp"

using namespace qs;
using namespace qs::monitor;
using namespace qs::recording;

namespace {

// The --match-info argument: a file's contents if it names one, else the text itself.
// Returns the text and the seed it holds ("" if none); throws on malformed YAML/JSON.
std::pair<std::string, std::string> read_match_info(const std::string& arg) {
  std::string text = arg;
  std::error_code ec;
  if (!arg.empty() && std::filesystem::is_regular_file(arg, ec)) {
    std::ifstream in(arg);
    std::stringstream buf;
    buf << in.rdbuf();
    text = buf.str();
  }
  std::string seed;
  if (!text.empty()) {
    YAML::Node node;
    try {
      node = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("--match-info is neither a file nor YAML/JSON text: " + e.msg);
    }
    if (node.IsMap() && node["seed"] && node["seed"].IsScalar())
      seed = node["seed"].as<std::string>();
  }
  return {text, seed};
}

std::string megabytes(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return buf;
}

uint64_t file_bytes(const std::string& path) {
  std::error_code ec;
  uint64_t total = 0;
  for (const char* suffix : {"", "-wal"}) {
    const auto n = std::filesystem::file_size(path + suffix, ec);
    if (!ec) total += n;
  }
  return total;
}

struct Flags {
  std::string log_path;
  dds::DomainConfig domain;
  int camera_every = 15;
  std::string camera_from = "robots";
  double duration = 0;
  std::string match_info;
  std::string match_file = "deploy/matches/default.yaml";
  bool seed_from_game = false;  // the description is --match's file: the game says the seed
  double stats_every = 10;
  std::string summary_file;
  bool no_decode = false;
};

void add_flags(CLI::App& app, Flags& f) {
  app.add_option("--log", f.log_path, "recording to write (SQLite; replaces an earlier recording)")
      ->required();
  app.add_option("--domain", f.domain.domain_id, "DDS domain id (0..230)");
  app.add_option("--secure", f.domain.secure_dir, dds::kSecureFlagHelp);
  app.add_option("--dds-config", f.domain.config_file,
                 "Cyclone XML merged over the loopback settings (multi-host use)");
  app.add_option("--camera-every", f.camera_every,
                 "record every Nth camera frame per robot (1 = all)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--camera-from", f.camera_from,
                 "where camera frames are read: 'robots' (every frame of the robots' partitions, "
                 "any publisher) or 'record' (the simulator's copies of the frames due, in "
                 "record/robot/T/N, at its monitor.camera_every, which must equal "
                 "--camera-every)")
      ->check(CLI::IsMember({"robots", "record"}));
  app.add_option("--duration", f.duration, "stop after S seconds (0 = until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--match-info", f.match_info,
                 "match description stored in the log: YAML/JSON text or a file (default: "
                 "--match's file)");
  app.add_option("--match", f.match_file,
                 "match file whose domain and monitor.camera_every apply unless given, as the "
                 "launcher's monitor gets them");
  app.add_option("--stats-every", f.stats_every,
                 "one stats line on stderr every S seconds (0 = none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--summary", f.summary_file, "write the end-of-run summary (JSON) to FILE");
  app.add_flag("--no-decode", f.no_decode,
               "leave out the decoded tables at the end (replay --decode LOG adds them later)");
}

// The role names of the match's team libraries as the recording's role_names key ("" when
// the description names none, or is not a match description).
std::string role_names_of(const std::string& match_text) {
  if (match_text.empty()) return "";
  try {
    const config::MatchConfig m = config::parse_match_config(match_text, "--match-info");
    return role_names_text(strategy::team_role_names(m, true));
  } catch (const std::exception& e) {
    spdlog::debug("monitor: no team library's role names from --match-info: {}", e.what());
    return "";
  }
}

// Creates the recording with the match's description; returns the seed of --match-info
// ("" if none, or if the game state is to say it). Throws LogError or std::invalid_argument on bad
// input.
std::string open_log(const Flags& f, std::optional<LogWriter>& log) {
  auto [match_text, seed] = read_match_info(f.match_info);
  if (f.seed_from_game) seed.clear();
  const int64_t start_ns = static_cast<int64_t>(wall_ns());
  log.emplace(f.log_path, std::vector<std::pair<std::string, std::string>>{
                              {log_format::kKeyVersion, QS_VERSION},
                              {log_format::kKeyIdl, QS_IDL_TEXT},
                              {log_format::kKeyConfig, match_text},
                              {log_format::kKeySeed, seed},
                              {log_format::kKeyStartTime, log_format::iso_time(start_ns)},
                              {log_format::kKeyStartNs, std::to_string(start_ns)},
                              {log_format::kKeyDomain, std::to_string(f.domain.domain_id)},
                              {log_format::kKeyCameraEvery, std::to_string(f.camera_every)},
                              {log_format::kKeyRoleNames, role_names_of(match_text)},
                          });
  return seed;
}

using Clock = std::chrono::steady_clock;

Clock::duration seconds_of(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// Records until a signal, the end of --duration or a failed log; one stats line on stderr
// every --stats-every seconds.
void record(const Flags& f, Recorder& recorder, LogWriter& log, Clock::time_point start) {
  const auto end = f.duration > 0 ? start + seconds_of(f.duration) : Clock::time_point::max();
  const auto period = seconds_of(f.stats_every > 0 ? f.stats_every : 1e9);
  auto next_stats = start + period;
  uint64_t last_written = 0;
  for (;;) {
    const bool stop = recorder.run_until(std::min(end, next_stats));
    if (stop || Clock::now() >= end || log.failed()) break;
    const auto s = log.stats();
    spdlog::info("monitor: {} samples (+{}), {}, queued {}, {}", s.written,
                 s.written - last_written, megabytes(file_bytes(f.log_path)),
                 megabytes(s.queued_bytes), format_losses(log.losses().by_cause()));
    last_written = s.written;
    next_stats += period;
  }
}

std::string last_tick_text(const LogWriter::Stats& s) {
  return s.last_tick >= 0 ? std::to_string(s.last_tick) : std::string("none");
}

LogWriter::TopicCount count_of(const LogWriter::Stats& s, const std::string& topic) {
  const auto it = s.topics.find(topic);
  return it == s.topics.end() ? LogWriter::TopicCount{} : it->second;
}

// The log failed while recording: loud at once (the file, the error, what is safe), then
// closed without draining.
void stop_failed_log(const Flags& f, LogWriter& log) {
  const auto s = log.stats();
  spdlog::error(
      "quadsoccer-monitor: writing log '{}' failed: {}; recording stopped, last tick safely "
      "recorded: {}",
      f.log_path, s.error, last_tick_text(s));
  log.close();
  spdlog::error("quadsoccer-monitor: {} keeps {} samples; {}", f.log_path, s.written,
                format_losses(log.losses().by_cause()));
}

// A clean stop after the drain: the end time, then everything queued.
void close_log(LogWriter& log) {
  const int64_t end_ns = static_cast<int64_t>(wall_ns());
  log.set_match(log_format::kKeyEndTime, log_format::iso_time(end_ns));
  log.set_match(log_format::kKeyEndNs, std::to_string(end_ns));
  log.close();
}

// What writing the decoded tables at the clean end took.
struct DecodeReport {
  bool done = false;
  uint64_t rows = 0;
  double wall_s = 0, cpu_s = 0;
  uint64_t added_bytes = 0;
  std::string error;
};

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// The decoded tables (decoded_tables.hpp) into the closed recording; a failure leaves the
// raw recording as it is and is said on stderr.
DecodeReport decode_log(const Flags& f) {
  DecodeReport r;
  if (f.no_decode) return r;
  const uint64_t before = file_bytes(f.log_path);
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  try {
    const DecodeCounts counts = write_decoded_tables(f.log_path, TableSet::kAtEnd);
    for (uint64_t n : counts.rows) r.rows += n;
    r.done = true;
  } catch (const LogError& e) {
    r.error = e.what();
    spdlog::warn(
        "quadsoccer-monitor: warning: {} (the raw samples are complete; replay --decode adds "
        "the tables)",
        r.error);
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.cpu_s = cpu_seconds() - c0;
  const uint64_t after = file_bytes(f.log_path);
  r.added_bytes = after > before ? after - before : 0;
  if (r.done)
    std::cout << "monitor: decoded tables: " << r.rows << " rows in " << std::fixed
              << std::setprecision(2) << r.wall_s << " s (cpu " << r.cpu_s
              << " s; the whole monitor " << cpu_seconds() << " s), +" << megabytes(r.added_bytes)
              << std::endl;
  return r;
}

// The end-of-run report on stdout: the totals, then one line per topic.
void print_report(const Flags& f, const Recorder& recorder, LogWriter& log, double seconds) {
  const auto s = log.stats();
  std::cout << "monitor: recorded " << s.written << " samples in " << std::fixed
            << std::setprecision(1) << seconds << " s into " << f.log_path << " ("
            << megabytes(file_bytes(f.log_path)) << "), " << format_losses(log.losses().by_cause())
            << std::endl;
  for (const auto& [topic, rs] : recorder.stats()) {
    const LogWriter::TopicCount c = count_of(s, topic);
    std::cout << "  " << std::left << std::setw(18) << topic << std::right << std::setw(9)
              << c.written;
    if (rs.skipped)
      std::cout << "  (" << rs.skipped << " frames skipped: 1 in " << f.camera_every << " kept)";
    if (c.dropped) std::cout << "  (" << c.dropped << " dropped: queue full)";
    if (c.disk) std::cout << "  (" << c.disk << " lost: log failed)";
    std::cout << "\n";
  }
  std::cout << std::flush;
}

// The end-of-run summary (common/util/run_summary.hpp) of a recording that started: what
// print_report() prints, per topic and in total.
nlohmann::json summary_of(const Flags& f, const Recorder& recorder, LogWriter& log, int exit_code,
                          double wall_s) {
  const auto s = log.stats();
  nlohmann::json topics = nlohmann::json::object();
  for (const auto& [topic, rs] : recorder.stats()) {
    const LogWriter::TopicCount c = count_of(s, topic);
    topics[topic] = {{"written", c.written}, {"received", rs.received}, {"skipped", rs.skipped},
                     {"dropped", c.dropped}, {"disk", c.disk},          {"bytes", c.bytes}};
  }
  const auto& losses = log.losses();
  return {{"program", "quadsoccer-monitor"},
          {"exit_code", exit_code},
          {"recording", f.log_path},
          {"complete", exit_code == 0},
          {"samples", s.written},
          {"batches", recorder.batches()},
          {"topics", topics},
          {"losses", {{"total", losses.total()}, {"by_cause", losses.by_cause()}}},
          {"last_tick", s.last_tick},
          {"error", s.error},
          {"file_bytes", file_bytes(f.log_path)},
          {"wall_s", wall_s}};
}

// Writes the summary (if --summary); a summary that cannot be written turns a clean exit
// into 1.
int with_summary(const Flags& f, const nlohmann::json& summary, int exit_code) {
  std::string error;
  if (util::write_run_summary(f.summary_file, summary, &error)) return exit_code;
  std::cerr << "quadsoccer-monitor: " << error << "\n";
  return exit_code == 0 ? 1 : exit_code;
}

// Records with an open log until the end; the exit code (0 clean, 3 the log failed).
int run_recording(const Flags& f, LogWriter& log, bool seed_from_game_state) {
  RecorderOptions options;
  options.domain = f.domain;
  options.camera_every = f.camera_every;
  parse_camera_source(f.camera_from, options.camera_from);
  options.seed_from_game_state = seed_from_game_state;
  // the log is open and writable: only now the readers appear (the simulator's check that a
  // monitor reads ground truth then means a recording)
  Recorder recorder(options, log);
  log.on_failure([&recorder] { recorder.interrupt(); });
  spdlog::info("monitor: recording {}", f.log_path);
  spdlog::debug("monitor: domain {}, camera frames: 1 in {}, from the {} partitions",
                f.domain.domain_id, f.camera_every, f.camera_from);
  const auto start = Clock::now();
  record(f, recorder, log, start);
  const auto wall_s = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  if (log.failed()) {
    stop_failed_log(f, log);
    return with_summary(f, summary_of(f, recorder, log, 3, wall_s()), 3);
  }
  // flush: what the readers still hold, then everything queued
  recorder.drain();
  const double seconds = wall_s();
  close_log(log);
  print_report(f, recorder, log, seconds);
  const auto s = log.stats();
  const DecodeReport decoded = s.error.empty() ? decode_log(f) : DecodeReport{};
  int code = 0;
  if (!s.error.empty()) {
    spdlog::error("quadsoccer-monitor: writing log '{}' failed: {}; last tick safely recorded: {}",
                  f.log_path, s.error, last_tick_text(s));
    code = 3;
  }
  nlohmann::json summary = summary_of(f, recorder, log, code, seconds);
  summary["decoded"] = {{"done", decoded.done},
                        {"rows", decoded.rows},
                        {"wall_s", decoded.wall_s},
                        {"cpu_s", decoded.cpu_s},
                        {"added_bytes", decoded.added_bytes},
                        {"error", decoded.error}};
  summary["file_bytes"] = file_bytes(f.log_path);
  return with_summary(f, summary, code);
}

// Started by hand, the monitor takes what the launcher would give it from the match file:
// its domain, its camera decimation and the match description itself. Throws ConfigError
// naming the file when it cannot be read.
void apply_match_defaults(const CLI::App& app, Flags& f) {
  const bool domain = app.get_option("--domain")->count() > 0;
  const bool camera = app.get_option("--camera-every")->count() > 0;
  if (domain && camera && !f.match_info.empty()) return;  // nothing to take from it
  const config::MatchConfig m = config::load_match_config(f.match_file);
  if (!domain) f.domain.domain_id = m.domain;
  if (!camera) f.camera_every = m.camera_every;
  if (!f.match_info.empty()) return;
  // a simulator started by hand may play another seed than its match file's
  f.match_info = config::match_config_yaml(m);
  f.seed_from_game = true;
}

// Bad input (a flag, an unwritable log path): one line, exit 2.
int refused(const Flags& f, const std::exception& e) {
  std::cerr << "quadsoccer-monitor: " << e.what() << "\n";
  return with_summary(f, {{"program", "quadsoccer-monitor"}, {"exit_code", 2}, {"error", e.what()}},
                      2);
}

int do_main(int argc, char** argv) {
  CLI::App app{"quadsoccer monitor: records every topic of every partition into a SQLite log"};
  Flags f;
  add_flags(app, f);
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer-monitor")) return *rc;

  // everything a user can get wrong is refused before recording starts
  std::optional<LogWriter> log;
  try {
    apply_match_defaults(app, f);
    f.domain.validate();
    if (!f.domain.secure_dir.empty()) dds::security_files(f.domain.secure_dir, "monitor");
    const std::string seed = open_log(f, log);
    return run_recording(f, *log, seed.empty());
  } catch (const LogError& e) {
    return refused(f, e);
  } catch (const std::invalid_argument& e) {
    return refused(f, e);
  } catch (const config::ConfigError& e) {
    return refused(f, e);
  }
}

}  // namespace

int main(int argc, char** argv) {
  return dds::run_process("quadsoccer-monitor", argc, argv, do_main);
}
