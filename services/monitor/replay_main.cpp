// quadsoccer-replay: republishes a recording, or summarises it (--info), or adds its decoded
// tables (--decode), or exports it for standard tools (--export csv DIR | mcap FILE).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "common/dds/process_main.hpp"
#include "common/recording/decoded_tables.hpp"
#include "common/recording/localisation_error.hpp"
#include "common/recording/log_diff.hpp"
#include "common/recording/log_export.hpp"
#include "common/recording/log_format.hpp"
#include "common/recording/log_reader.hpp"
#include "common/recording/losses.hpp"
#include "common/recording/match_summary.hpp"
#include "common/util/cli.hpp"
#include "services/monitor/replayer.hpp"
#include "services/robot/strategy/strategy.hpp"

using namespace qs;
using namespace qs::monitor;
using namespace qs::recording;

namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

std::string value_or(const std::map<std::string, std::string>& m, const char* key,
                     const char* fallback) {
  const auto it = m.find(key);
  return it == m.end() || it->second.empty() ? fallback : it->second;
}

// Whether the recording ended cleanly, its tick range, and what it lost.
void print_state(const LogReader& log, const std::map<std::string, std::string>& match,
                 std::ostream& out) {
  const std::string first = value_or(match, log_format::kKeyFirstTick, "");
  const std::string last = value_or(match, log_format::kKeyLastTick, "");
  const std::string ticks = first.empty() ? "no ticks" : "ticks " + first + ".." + last;
  const auto complete = match.find(log_format::kKeyComplete);
  const bool clean =
      complete == match.end() ? match.count(log_format::kKeyEndTime) > 0 : complete->second == "1";
  if (clean) {
    out << "  complete: clean end, " << ticks << "\n";
  } else if (complete == match.end()) {
    out << "  truncated: the recording has no clean end (schema 1 log: tick range not recorded)\n";
  } else {
    out << "  truncated: recording ends at tick " << (last.empty() ? std::string("?") : last)
        << " without a clean end (" << ticks << " recorded)\n";
  }
  const std::string error = value_or(match, log_format::kKeyError, "");
  if (!error.empty()) out << "  log failed: " << error << "\n";
  if (complete == match.end()) return;  // schema 1: no loss account
  const std::vector<LossRow> rows = log.losses();
  std::map<std::string, uint64_t> by_cause;
  for (const LossRow& r : rows) by_cause[r.cause] += r.count;
  out << "  losses: " << format_losses(by_cause) << "\n";
  constexpr size_t kMaxRows = 100;
  size_t shown = 0;
  for (const LossRow& r : rows) {
    if (shown++ == kMaxRows) {
      out << "    ... " << rows.size() - kMaxRows
          << " more rows (sqlite3 FILE \"SELECT * FROM losses\")\n";
      break;
    }
    out << "    " << std::left << std::setw(18) << r.topic << std::setw(14)
        << (r.partition.empty() && r.writer.empty() ? "(reader)" : r.partition) << std::setw(14)
        << r.writer << std::setw(16) << r.cause << std::right << std::setw(8) << r.count;
    if (r.range)
      out << "  "
          << (r.cause == loss_cause::kDisk || r.cause == loss_cause::kQueueFull ? "numbers "
                                                                                : "missing ")
          << r.range->first << ".." << r.range->last;
    out << "\n";
  }
}

// The match summary with the rules named from the rule files the recording's match names
// (when they are here; a recording from elsewhere keeps its weights unnamed).
MatchSummary named_match_summary(const LogReader& log, const std::string& config) {
  MatchSummary result = match_summary(log);
  if (config.empty()) return result;
  try {
    name_rules(result, strategy::team_rule_names(
                           config::parse_match_config(config, log.path() + " (its match)"), true));
  } catch (const std::exception& e) {
    spdlog::warn("quadsoccer-replay: rules left unnamed: {}", e.what());
  }
  return result;
}

// --info --json: the same figures as print_info, one JSON object.
nlohmann::json info_json(const LogReader& log) {
  const auto match = log.match();
  nlohmann::json keys = nlohmann::json::object();
  for (const auto& [key, value] : match)
    if (key != log_format::kKeyIdl && key != log_format::kKeyConfig) keys[key] = value;
  const std::string config = value_or(match, log_format::kKeyConfig, "");
  keys["config_lines"] = config.empty() ? 0 : std::count(config.begin(), config.end(), '\n') + 1;
  keys["idl_bytes"] = value_or(match, log_format::kKeyIdl, "").size();
  nlohmann::json out = {{"recording", log.path()}, {"match", keys}};
  nlohmann::json losses = nlohmann::json::array();
  if (match.count(log_format::kKeyComplete))
    for (const LossRow& r : log.losses()) {
      nlohmann::json row = {{"topic", r.topic},
                            {"partition", r.partition},
                            {"writer", r.writer},
                            {"cause", r.cause},
                            {"count", r.count}};
      if (r.range) row["range"] = {r.range->first, r.range->last};
      losses.push_back(row);
    }
  out["losses"] = losses;
  nlohmann::json streams = nlohmann::json::array();
  int64_t t0 = INT64_MAX;
  for (const auto& p : log.summary()) t0 = std::min(t0, p.first_ns);
  for (const auto& p : log.summary())
    streams.push_back({{"topic", p.topic},
                       {"partition", p.partition},
                       {"writers", p.writers},
                       {"samples", p.samples},
                       {"cdr_bytes", p.bytes},
                       {"stored_bytes", p.stored},
                       {"first_s", static_cast<double>(p.first_ns - t0) / 1e9},
                       {"last_s", static_cast<double>(p.last_ns - t0) / 1e9}});
  out["streams"] = streams;
  if (!streams.empty()) out["source_start"] = log_format::iso_time(t0);
  out["result"] = match_summary_json(named_match_summary(log, config));
  return out;
}

void print_info(const LogReader& log, std::ostream& out) {
  const auto match = log.match();
  const auto parts = log.summary();
  uint64_t samples = 0, bytes = 0;
  int64_t t0 = INT64_MAX, t1 = INT64_MIN;
  for (const auto& p : parts) {
    samples += p.samples;
    bytes += p.bytes;
    t0 = std::min(t0, p.first_ns);
    t1 = std::max(t1, p.last_ns);
  }
  const std::string config = value_or(match, log_format::kKeyConfig, "");
  const size_t config_lines =
      config.empty() ? 0 : static_cast<size_t>(std::count(config.begin(), config.end(), '\n')) + 1;
  out << "recording " << log.path() << "\n"
      << "  schema " << value_or(match, log_format::kKeySchemaVersion, "?") << ", quadsoccer "
      << value_or(match, log_format::kKeyVersion, "?") << ", domain "
      << value_or(match, log_format::kKeyDomain, "?") << ", seed "
      << value_or(match, log_format::kKeySeed, "unknown") << ", camera frames 1 in "
      << value_or(match, log_format::kKeyCameraEvery, "?") << "\n"
      << "  started " << value_or(match, log_format::kKeyStartTime, "?") << ", ended "
      << value_or(match, log_format::kKeyEndTime, "unknown (monitor did not stop cleanly)") << "\n"
      << "  config: "
      << (config.empty() ? std::string("none") : std::to_string(config_lines) + " lines")
      << ", idl: " << value_or(match, log_format::kKeyIdl, "").size() << " bytes\n";
  print_state(log, match, out);
  if (parts.empty()) {
    out << "  no samples\n";
    return;
  }
  char total[160];
  std::snprintf(total, sizeof total, "  %llu samples, %.1f MB of CDR, source times %s .. +%.3f s\n",
                static_cast<unsigned long long>(samples), static_cast<double>(bytes) / 1e6,
                log_format::iso_time(t0).c_str(), static_cast<double>(t1 - t0) / 1e9);
  out << total << "\n";
  out << std::left << std::setw(18) << "topic" << std::setw(14) << "partition" << std::setw(14)
      << "writers" << std::right << std::setw(9) << "samples" << std::setw(12) << "first (s)"
      << std::setw(12) << "last (s)" << std::setw(12) << "span (s)"
      << "\n";
  for (const auto& p : parts) {
    out << std::left << std::setw(18) << p.topic << std::setw(14)
        << (p.partition.empty() ? "\"\"" : p.partition) << std::setw(14) << p.writers << std::right
        << std::setw(9) << p.samples << std::setw(12)
        << seconds(static_cast<double>(p.first_ns - t0) / 1e9) << std::setw(12)
        << seconds(static_cast<double>(p.last_ns - t0) / 1e9) << std::setw(12)
        << seconds(static_cast<double>(p.last_ns - p.first_ns) / 1e9) << "\n";
  }
  out << "(first/last: source timestamps in seconds after the earliest one)\n";
  const MatchSummary result = named_match_summary(log, config);
  if (result.has_game) {
    char line[160];
    std::snprintf(line, sizeof line, "\nresult: red %d : %d blue after %.1f s of play%s\n",
                  result.score_red, result.score_blue, result.match_time,
                  result.finished ? "" : " (the match had not finished)");
    out << line << format_robot_results(result);
  }
}

// The command line: the recording and which mode.
struct Args {
  std::string file;
  bool info = false;
  bool localisation = false;
  double skip_s = 0;
  std::string csv;
  ReplayOptions options;
  std::vector<std::string> diff;
  bool json = false, trail = false, digest = false;
  bool decode = false;
  std::vector<std::string> export_to;  // format, destination
};

// Parses the command line into args; returns -1 to go on, else the exit code (help, error).
int parse_args(int argc, char** argv, Args& a) {
  CLI::App app{
      "quadsoccer replay: republishes a recording with its partitions and timing, or summarises "
      "it"};
  double wait_timeout = 10;
  app.add_option("file", a.file, "recording (SQLite) written by quadsoccer-monitor");
  app.add_option("--diff", a.diff,
                 "compare two recordings tick by tick (A.db B.db): exit 0 identical, 1 different, "
                 "3 no difference but gaps or unequal lengths")
      ->expected(2);
  app.add_flag("--json", a.json,
               "with --diff or --info: one JSON object instead of lines (stdout)");
  app.add_flag("--trail", a.trail,
               "print the recording's hash trail, a line 'tick world_hash' per tick, and exit");
  app.add_flag("--digest", a.digest, "with --trail: one digest of the whole trail instead");
  app.add_flag("--info", a.info, "print what the recording holds and exit");
  app.add_flag("--decode", a.decode,
               "write the decoded tables into the recording (for logs recorded without them)");
  app.add_option("--export", a.export_to,
                 "export and exit: 'csv DIR' (one CSV per decoded table) or 'mcap FILE'")
      ->expected(2)
      ->allow_extra_args(false);  // the recording after it is the positional FILE
  app.add_flag("--localisation", a.localisation,
               "print the robots' self-localisation error against ground truth and exit");
  app.add_option("--skip-after-kickoff", a.skip_s,
                 "with --localisation: leave out the first seconds after each kick-off")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--csv", a.csv,
                 "with --localisation: also write every matched status as CSV to this file");
  app.add_option("--rate", a.options.rate, "speed factor (0 = as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--domain", a.options.domain.domain_id, "DDS domain id (0..230)");
  app.add_option("--dds-config", a.options.domain.config_file,
                 "Cyclone XML merged over the loopback settings (multi-host use)");
  app.add_option("--wait-readers", a.options.wait_readers,
                 "readers every writer must have matched before the start (0 = do not wait)");
  app.add_option("--wait-timeout", wait_timeout, "seconds to wait for those readers")
      ->check(CLI::NonNegativeNumber);
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer-replay")) return *rc;
  a.options.wait_timeout = std::chrono::milliseconds(static_cast<int64_t>(wait_timeout * 1000));
  if (a.file.empty() == a.diff.empty()) {
    std::cerr << "quadsoccer-replay: give one recording, or --diff A B (see --help)\n";
    return 2;
  }
  if (!a.export_to.empty() && a.export_to[0] != "csv" && a.export_to[0] != "mcap") {
    std::cerr << "quadsoccer-replay: unknown export format '" << a.export_to[0]
              << "' (csv, mcap)\n";
    return 2;
  }
  return -1;
}

// --localisation: the robots' self-localisation error against ground truth, the pairs to csv.
int run_localisation(const LogReader& log, const Args& a) {
  std::vector<PoseErrorSample> pairs;
  const LocalisationReport r = localisation_error(log, a.skip_s, &pairs);
  if (r.all.samples == 0) {
    std::cerr << "quadsoccer-replay: " << a.file
              << " holds no robot status in play with ground truth of its tick (record with "
                 "the truth "
                 "partition, e.g. ./quadsoccer match --log FILE)\n";
    return 2;
  }
  std::cout << format_localisation_report(r);
  if (!a.csv.empty()) {
    std::ofstream f(a.csv);
    f << "robot,tick,error_m,heading_error_rad,sigma_m\n";
    for (const auto& p : pairs)
      f << p.robot.name() << ',' << p.tick << ',' << p.error_m << ',' << p.heading_error_rad << ','
        << p.sigma_m << '\n';
    if (!f) {
      std::cerr << "quadsoccer-replay: cannot write " << a.csv << "\n";
      return 2;
    }
  }
  return 0;
}

// --decode: the decoded tables into the recording.
int run_decode(const std::string& file) {
  const DecodeCounts c = write_decoded_tables(file);
  uint64_t rows = 0;
  for (uint64_t n : c.rows) rows += n;
  std::cout << "replay: " << file << ": " << rows << " rows in " << decoded_tables().size()
            << " decoded tables from " << c.samples << " samples";
  if (c.undecodable) std::cout << " (" << c.undecodable << " samples did not decode)";
  std::cout << std::endl;
  return 0;
}

// --export csv DIR | mcap FILE
int run_export(const LogReader& log, const std::string& format, const std::string& to) {
  if (format == "csv") {
    const CsvExport e = export_csv(log, to);
    uint64_t rows = 0;
    for (const auto& [file, n] : e.rows) rows += n;
    std::cout << "replay: wrote " << e.rows.size() << " CSV files with " << rows << " rows to "
              << to << std::endl;
    return 0;
  }
  const McapExport e = export_mcap(log, to);
  std::cout << "replay: wrote " << to << ": " << e.messages << " messages on " << e.channels
            << " channels, " << e.schemas << " schemas, " << e.chunks << " chunks" << std::endl;
  return 0;
}

// Republishes the recording on its domain; 1 if a reliable reader missed samples.
int run_replay(const LogReader& log, const Args& a) {
  a.options.domain.validate();
  Replayer replayer(log, a.options);
  for (const auto& t : replayer.unknown_topics())
    spdlog::warn("quadsoccer-replay: skipping topic '{}' (unknown to this build)", t);
  char rate[32] = "max";
  if (a.options.rate > 0) std::snprintf(rate, sizeof rate, "%gx", a.options.rate);
  std::cout << "replay: " << a.file << " on domain " << a.options.domain.domain_id << ", "
            << replayer.writer_count() << " writers, rate " << rate << std::endl;
  replayer.wait_for_readers();
  const ReplayStats s = replayer.run(std::cerr);
  std::cout << "replay: published " << s.published << " samples in " << seconds(s.seconds) << " s";
  if (s.refused) std::cout << ", refused " << s.refused << " corrupt";
  if (s.skipped) std::cout << ", skipped " << s.skipped << " of unknown topics";
  if (s.interrupted) std::cout << " (interrupted)";
  if (s.undelivered == 0 && s.unacknowledged.empty() && !s.interrupted)
    std::cout << ", every reliable reader acknowledged every sample";
  std::cout << std::endl;
  if (s.undelivered || !s.unacknowledged.empty()) {
    std::string writers;
    for (const auto& w : s.unacknowledged) writers += (writers.empty() ? "" : ", ") + w;
    spdlog::error("quadsoccer-replay: {} samples not delivered (no acknowledgement for {} s){}",
                  s.undelivered, kReplayMaxBlocking.count() / 1000,
                  writers.empty() ? "" : "; not acknowledged at the end: " + writers);
    return 1;
  }
  return 0;
}

int do_main(int argc, char** argv) {
  Args a;
  if (const int code = parse_args(argc, argv, a); code >= 0) return code;
  try {
    if (!a.diff.empty()) return run_diff(a.diff[0], a.diff[1], a.json, std::cout);
    if (a.trail) return run_trail(a.file, a.digest, std::cout, std::cerr);
    if (a.decode) return run_decode(a.file);
    const LogReader log(a.file);
    if (!a.export_to.empty()) return run_export(log, a.export_to[0], a.export_to[1]);
    if (a.info) {
      if (a.json)
        std::cout << info_json(log).dump(2) << std::endl;
      else
        print_info(log, std::cout);
      return 0;
    }
    if (a.localisation) return run_localisation(log, a);
    return run_replay(log, a);
  } catch (const LogError& e) {
    std::cerr << "quadsoccer-replay: " << e.what() << "\n";
    return 2;
  } catch (const ExportError& e) {
    std::cerr << "quadsoccer-replay: " << e.what() << "\n";
    return 2;
  } catch (const ReplayError& e) {
    std::cerr << "quadsoccer-replay: " << e.what() << "\n";
    return 1;
  } catch (const std::invalid_argument& e) {
    std::cerr << "quadsoccer-replay: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return dds::run_process("quadsoccer-replay", argc, argv, do_main);
}
