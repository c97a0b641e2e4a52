// quadsoccer-monitor: records every topic of every partition of a domain into SQLite.
// Exit codes: 0 clean stop; 2 bad input (flags, an unwritable log path), before joining DDS;
// 3 the log failed while recording (disk full, I/O error), announced at once on stderr.
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "common/recording/log_format.hpp"
#include "common/recording/log_writer.hpp"
#include "common/recording/losses.hpp"
#include "common/util/clock.hpp"
#include "qs_idl_text.hpp"
#include "services/monitor/recorder.hpp"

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

int do_main(int argc, char** argv) {
  CLI::App app{"quadsoccer monitor: records every topic of every partition into a SQLite log"};
  std::string log_path;
  dds::DomainConfig domain;
  int camera_every = 15;
  double duration = 0;
  std::string match_info_arg;
  double stats_every = 10;
  app.add_option("--log", log_path, "recording to write (SQLite; replaces an earlier recording)")
      ->required();
  app.add_option("--domain", domain.domain_id, "DDS domain id (0..230)");
  app.add_option("--dds-config", domain.config_file,
                 "Cyclone XML for multi-host use (default: loopback only)");
  app.add_option("--camera-every", camera_every,
                 "record every Nth camera frame per robot (1 = all)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--duration", duration, "stop after S seconds (0 = until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--match-info", match_info_arg,
                 "match description stored in the log: YAML/JSON text or a file");
  app.add_option("--stats-every", stats_every,
                 "one stats line on stderr every S seconds (0 = none)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);

  // everything a user can get wrong is refused before recording starts
  std::optional<LogWriter> log;
  try {
    domain.validate();
    const auto [match_text, seed] = read_match_info(match_info_arg);
    const int64_t start_ns = static_cast<int64_t>(wall_ns());
    log.emplace(log_path, std::vector<std::pair<std::string, std::string>>{
                              {log_format::kKeyVersion, QS_VERSION},
                              {log_format::kKeyIdl, QS_IDL_TEXT},
                              {log_format::kKeyConfig, match_text},
                              {log_format::kKeySeed, seed},
                              {log_format::kKeyStartTime, log_format::iso_time(start_ns)},
                              {log_format::kKeyStartNs, std::to_string(start_ns)},
                              {log_format::kKeyDomain, std::to_string(domain.domain_id)},
                              {log_format::kKeyCameraEvery, std::to_string(camera_every)},
                          });
    RecorderOptions options;
    options.domain = domain;
    options.camera_every = camera_every;
    options.seed_from_game_state = seed.empty();
    // the log is open and writable: only now the readers appear (the simulator's check that a
    // monitor reads ground truth then means a recording)
    Recorder recorder(options, *log);
    log->on_failure([&recorder] { recorder.interrupt(); });
    std::cout << "monitor: recording " << log_path << std::endl;
    std::cerr << "monitor: domain " << domain.domain_id << ", camera frames: 1 in " << camera_every
              << std::endl;

    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    const auto end = duration > 0 ? start + std::chrono::duration_cast<clock::duration>(
                                                std::chrono::duration<double>(duration))
                                  : clock::time_point::max();
    const auto period = std::chrono::duration_cast<clock::duration>(
        std::chrono::duration<double>(stats_every > 0 ? stats_every : 1e9));
    auto next_stats = start + period;
    uint64_t last_written = 0;
    for (;;) {
      const bool stop = recorder.run_until(std::min(end, next_stats));
      if (stop || clock::now() >= end || log->failed()) break;
      const auto s = log->stats();
      std::cerr << "monitor: " << s.written << " samples (+" << s.written - last_written << "), "
                << megabytes(file_bytes(log_path)) << ", queued " << megabytes(s.queued_bytes)
                << ", " << format_losses(log->losses().by_cause()) << std::endl;
      last_written = s.written;
      next_stats += period;
    }

    if (log->failed()) {
      // loud at once: the file, the error, what is safe; then stop without draining
      const auto s = log->stats();
      std::cerr << "quadsoccer-monitor: writing log '" << log_path << "' failed: " << s.error
                << "; recording stopped, last tick safely recorded: "
                << (s.last_tick >= 0 ? std::to_string(s.last_tick) : std::string("none"))
                << std::endl;
      log->close();
      std::cerr << "quadsoccer-monitor: " << log_path << " keeps " << s.written << " samples; "
                << format_losses(log->losses().by_cause()) << std::endl;
      return 3;
    }

    // flush: what the readers still hold, then everything queued
    recorder.drain();
    const double seconds = std::chrono::duration<double>(clock::now() - start).count();
    const int64_t end_ns = static_cast<int64_t>(wall_ns());
    log->set_match(log_format::kKeyEndTime, log_format::iso_time(end_ns));
    log->set_match(log_format::kKeyEndNs, std::to_string(end_ns));
    log->close();
    const auto s = log->stats();

    std::cout << "monitor: recorded " << s.written << " samples in " << std::fixed
              << std::setprecision(1) << seconds << " s into " << log_path << " ("
              << megabytes(file_bytes(log_path)) << "), " << format_losses(log->losses().by_cause())
              << std::endl;
    for (const auto& [topic, rs] : recorder.stats()) {
      const auto it = s.topics.find(topic);
      const LogWriter::TopicCount c = it == s.topics.end() ? LogWriter::TopicCount{} : it->second;
      std::cout << "  " << std::left << std::setw(18) << topic << std::right << std::setw(9)
                << c.written;
      if (rs.skipped)
        std::cout << "  (" << rs.skipped << " frames skipped: 1 in " << camera_every << " kept)";
      if (c.dropped) std::cout << "  (" << c.dropped << " dropped: queue full)";
      if (c.disk) std::cout << "  (" << c.disk << " lost: log failed)";
      std::cout << "\n";
    }
    std::cout << std::flush;
    if (!s.error.empty()) {
      std::cerr << "quadsoccer-monitor: writing log '" << log_path << "' failed: " << s.error
                << "; last tick safely recorded: "
                << (s.last_tick >= 0 ? std::to_string(s.last_tick) : std::string("none")) << "\n";
      return 3;
    }
    return 0;
  } catch (const LogError& e) {
    std::cerr << "quadsoccer-monitor: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "quadsoccer-monitor: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  dds::Shutdown::install();
  try {
    return do_main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "quadsoccer-monitor: " << e.what() << "\n";
    return 1;
  }
}
