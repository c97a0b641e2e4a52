// Recording size and speed: what each topic of a recording takes on disk, how fast it reads
// back, and how fast the monitor's log writer writes it again.
//
//   recording_bench LOG [--out COPY.db] [--no-write] [--seeks N] [--codecs]
//
// Reads LOG (any schema): per topic samples, CDR bytes, bytes stored and their ratio, and
// the file's tables (SQLite's dbstat); then one pass over every sample (decompression and
// merge into recording order), N random fetches by rowid (the viewer's seek), and, unless
// --no-write, every sample pushed again through LogWriter into COPY (default: a temporary
// file next to /tmp, removed) at full speed. Prints MB/s of CDR, samples/s, the writer's
// CPU per sample and per second of the recorded match. Costs one read and one write of LOG.
// --codecs instead codes every stream again by each codec, block size and zstd level and
// prints the stored bytes per topic (holds every sample in memory: for short recordings).
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <thread>

#include "common/recording/log_format.hpp"
#include "common/recording/log_reader.hpp"
#include "common/recording/log_writer.hpp"
#include "common/recording/sample_block.hpp"
#include "common/util/cli.hpp"
#include "common/util/json_stdout.hpp"
#include "common/util/stats.hpp"

using namespace qs::recording;
using Clock = std::chrono::steady_clock;

namespace {

double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Totals {
  uint64_t samples = 0, bytes = 0;
  int64_t first_ns = 0, last_ns = 0;
};

Totals print_sizes(const LogReader& log, nlohmann::json& fig) {
  std::map<std::string, PartitionSummary> topics;
  Totals t;
  for (const auto& p : log.summary()) {
    auto& s = topics[p.topic];
    s.samples += p.samples;
    s.bytes += p.bytes;
    s.stored += p.stored;
    t.first_ns = t.samples ? std::min(t.first_ns, p.first_ns) : p.first_ns;
    t.last_ns = std::max(t.last_ns, p.last_ns);
    t.samples += p.samples;
    t.bytes += p.bytes;
  }
  uint64_t stored = 0;
  std::printf("%s: schema %d, %.1f s of samples, %.1f MB on disk\n", log.path().c_str(),
              log.schema(), static_cast<double>(t.last_ns - t.first_ns) / 1e9,
              static_cast<double>(std::filesystem::file_size(log.path())) / 1e6);
  std::printf("  %-20s %9s %10s %10s %6s\n", "topic", "samples", "CDR MB", "stored MB", "ratio");
  fig["schema"] = log.schema();
  fig["span_s"] = static_cast<double>(t.last_ns - t.first_ns) / 1e9;
  fig["file_mb"] = static_cast<double>(std::filesystem::file_size(log.path())) / 1e6;
  for (const auto& [name, s] : topics) {
    fig["topics"].push_back({{"topic", name},
                             {"samples", s.samples},
                             {"cdr_mb", static_cast<double>(s.bytes) / 1e6},
                             {"stored_mb", static_cast<double>(s.stored) / 1e6}});
    std::printf("  %-20s %9llu %10.2f %10.2f %5.1fx\n", name.c_str(),
                static_cast<unsigned long long>(s.samples), static_cast<double>(s.bytes) / 1e6,
                static_cast<double>(s.stored) / 1e6,
                s.stored ? static_cast<double>(s.bytes) / static_cast<double>(s.stored) : 0.0);
    stored += s.stored;
  }
  std::printf("  %-20s %9llu %10.2f %10.2f %5.1fx\n", "all samples",
              static_cast<unsigned long long>(t.samples), static_cast<double>(t.bytes) / 1e6,
              static_cast<double>(stored) / 1e6,
              stored ? static_cast<double>(t.bytes) / static_cast<double>(stored) : 0.0);
  fig["all"] = {{"samples", t.samples},
                {"cdr_mb", static_cast<double>(t.bytes) / 1e6},
                {"stored_mb", static_cast<double>(stored) / 1e6}};
  try {
    qs::recording::sql::Stmt q(log.db(),
                               "SELECT name, SUM(pgsize) FROM dbstat GROUP BY name "
                               "ORDER BY 2 DESC LIMIT 8");
    std::printf("  largest tables and indexes (MB):");
    while (q.step()) {
      std::printf(" %s %.1f,", q.text_at(0).c_str(), static_cast<double>(q.int_at(1)) / 1e6);
      fig["largest_tables_mb"][q.text_at(0)] = static_cast<double>(q.int_at(1)) / 1e6;
    }
    std::printf("\n");
  } catch (const qs::recording::sql::Error&) {
  }
  return t;
}

void bench_read(const LogReader& log, const Totals& t, nlohmann::json& fig) {
  const auto t0 = Clock::now();
  const double c0 = cpu_s();
  uint64_t n = 0, bytes = 0;
  log.for_each([&](const LoggedSample& s) {
    ++n;
    bytes += s.size;
    return true;
  });
  const double wall = since(t0), cpu = cpu_s() - c0;
  std::printf("read: %llu samples in %.2f s (cpu %.2f s): %.0f MB/s of CDR, %.0f samples/s\n",
              static_cast<unsigned long long>(n), wall, cpu,
              static_cast<double>(bytes) / 1e6 / wall, static_cast<double>(n) / wall);
  fig["read"] = {{"samples", n},
                 {"wall_s", wall},
                 {"cpu_s", cpu},
                 {"cdr_mb_per_s", static_cast<double>(bytes) / 1e6 / wall},
                 {"samples_per_s", static_cast<double>(n) / wall}};
  if (n != t.samples)
    std::printf("  (the summary counts %llu)\n", static_cast<unsigned long long>(t.samples));
}

// On a reader of its own: no visit has indexed any block yet.
void bench_seeks(const std::string& path, uint64_t samples, int seeks, nlohmann::json& fig) {
  if (samples == 0 || seeks <= 0) return;
  const LogReader log(path);
  std::mt19937_64 rng(1);
  qs::Samples ms;
  double first = 0;
  std::vector<uint8_t> cdr;
  for (int i = 0; i < seeks; ++i) {
    const auto rowid = static_cast<int64_t>(1 + rng() % samples);
    const auto t0 = Clock::now();
    log.cdr_of(rowid, cdr);
    ms.add(since(t0) * 1e3);
    if (i == 0) first = since(t0) * 1e3;
  }
  std::printf(
      "seek: %d random samples by rowid: median %.3f ms, p99 %.3f ms, max %.3f ms; the first "
      "%.1f ms (it indexes every block's seqs)\n",
      seeks, ms.quantile(0.5), ms.quantile(0.99), ms.max(), first);
  fig["seek"] = {{"seeks", seeks},
                 {"median_ms", ms.quantile(0.5)},
                 {"p99_ms", ms.quantile(0.99)},
                 {"max_ms", ms.max()},
                 {"first_ms", first}};
}

void bench_write(const LogReader& log, const Totals& t, const std::string& out,
                 nlohmann::json& fig) {
  std::map<int64_t, std::shared_ptr<const Stream>> streams;
  for (const auto& s : log.streams()) streams[s.id] = std::make_shared<Stream>(s);
  // the read pass alone, to subtract it from the copy's cpu
  const double r0 = cpu_s();
  log.for_each([](const LoggedSample&) { return true; });
  const double read_cpu = cpu_s() - r0;
  const auto t0 = Clock::now();
  const double c0 = cpu_s();
  LogWriter copy(out, {});
  log.for_each([&](const LoggedSample& s) {
    while (copy.stats().queued_bytes > (size_t{64} << 20))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    copy.push(Record{streams.at(s.stream), s.source_ns, s.reception_ns,
                     std::vector<uint8_t>(s.cdr, s.cdr + s.size)});
    return true;
  });
  copy.close();
  const double wall = since(t0), cpu = cpu_s() - c0 - read_cpu;
  const auto st = copy.stats();
  // seconds of match: the recorded ticks (10 ms), else the samples' time span
  const auto m = log.match();
  double match_s = static_cast<double>(t.last_ns - t.first_ns) / 1e9;
  if (m.count("first_tick") && m.count("last_tick"))
    match_s =
        static_cast<double>(std::stoll(m.at("last_tick")) - std::stoll(m.at("first_tick")) + 1) *
        0.01;
  std::printf(
      "write: %llu samples in %.2f s: %.0f MB/s of CDR, %.0f samples/s; writer cpu %.2f s "
      "(compression %.2f s): %.1f us per sample, %.1f ms per second of match; %.1f MB\n",
      static_cast<unsigned long long>(st.written), wall, static_cast<double>(t.bytes) / 1e6 / wall,
      static_cast<double>(st.written) / wall, cpu, st.compress_s,
      cpu / static_cast<double>(std::max<uint64_t>(1, st.written)) * 1e6,
      match_s > 0 ? cpu / match_s * 1e3 : 0.0,
      static_cast<double>(std::filesystem::file_size(out)) / 1e6);
  fig["write"] = {
      {"samples", st.written},
      {"wall_s", wall},
      {"cdr_mb_per_s", static_cast<double>(t.bytes) / 1e6 / wall},
      {"samples_per_s", static_cast<double>(st.written) / wall},
      {"writer_cpu_s", cpu},
      {"compression_s", st.compress_s},
      {"us_per_sample", cpu / static_cast<double>(std::max<uint64_t>(1, st.written)) * 1e6},
      {"ms_per_match_s", match_s > 0 ? cpu / match_s * 1e3 : 0.0},
      {"file_mb", static_cast<double>(std::filesystem::file_size(out)) / 1e6},
      {"lost", st.dropped + st.disk}};
  if (st.dropped || st.disk)
    std::printf("  lost %llu\n", static_cast<unsigned long long>(st.dropped + st.disk));
}

// --codecs: every stream's samples coded again in blocks of each size, by each codec that
// applies to them, at each zstd level: the stored bytes per topic (for choosing the codecs).
struct CodecTrial {
  block::Codec codec;
  size_t block_samples;
  int level;
};

std::vector<CodecTrial> trials_for(const block::Samples& s, const std::string& topic) {
  std::vector<block::Codec> codecs = {block::kRows};
  const block::Codec chosen = block::choose_codec(s, topic);
  if (chosen == block::kPredicted) codecs = {block::kRows, block::kColumns, block::kPredicted};
  if (chosen == block::kFrames || chosen == block::kPixels) codecs = {block::kPixels, chosen};
  if (chosen == block::kPixels) codecs = {block::kPixels};
  std::vector<CodecTrial> out;
  for (block::Codec c : codecs)
    for (size_t b : {size_t{256}, size_t{1024}, size_t{4096}})
      for (int level : {3, 9, 19}) out.push_back({c, b, level});
  return out;
}

void bench_codecs(const LogReader& log) {
  std::map<int64_t, std::string> topic_of;
  for (const auto& s : log.streams()) topic_of[s.id] = s.topic;
  std::map<int64_t, block::Samples> all;
  log.for_each([&](const LoggedSample& s) {
    all[s.stream].add(s.rowid, s.source_ns, s.reception_ns, s.cdr, s.size);
    return true;
  });
  struct Cell {
    uint64_t bytes = 0;
    double seconds = 0;
  };
  std::map<std::string, std::map<std::tuple<int, size_t, int>, Cell>> table;
  for (const auto& [id, samples] : all) {
    const std::string& topic = topic_of[id];
    for (const CodecTrial& t : trials_for(samples, topic)) {
      Cell& c = table[topic][{t.codec, t.block_samples, t.level}];
      const size_t cap = log_format::kBlockBytes * t.block_samples / log_format::kBlockSamples;
      block::Samples b;
      auto flush = [&] {
        if (b.size() == 0) return;
        const auto t0 = Clock::now();
        const block::Encoded e = block::encode(b, t.codec, t.level);
        c.seconds += since(t0);
        c.bytes += e.data.size() + e.seqs.size();
        b.clear();
      };
      for (size_t i = 0; i < samples.size(); ++i) {
        b.add(samples.seq[i], samples.source_ns[i], samples.reception_ns[i], samples.cdr(i),
              samples.cdr_size(i));
        if (b.size() >= t.block_samples || b.bytes.size() >= cap) flush();
      }
      flush();
    }
  }
  std::printf("codecs: %-18s %6s %6s %6s %10s %10s\n", "topic", "codec", "block", "level",
              "stored MB", "encode s");
  for (const auto& [topic, cells] : table)
    for (const auto& [k, c] : cells)
      std::printf("codecs: %-18s %6d %6zu %6d %10.3f %10.2f\n", topic.c_str(), std::get<0>(k),
                  std::get<1>(k), std::get<2>(k), static_cast<double>(c.bytes) / 1e6, c.seconds);
}

}  // namespace

int main(int argc, char** argv) {
  std::string path, out;
  bool no_write = false;
  int seeks = 200;
  CLI::App app{"recording size, read and write speed"};
  app.add_option("LOG", path, "recording")->required();
  app.add_option("--out", out, "where the copy is written (default: a temporary file, removed)");
  app.add_flag("--no-write", no_write, "skip the write benchmark");
  app.add_option("--seeks", seeks, "random fetches by rowid")->check(CLI::Range(0, 100000));
  bool codecs = false;
  app.add_flag("--codecs", codecs,
               "code every stream again by each codec, block size and zstd level (sizes)");
  bool json = false;
  app.add_flag("--json", json, qs::util::kJsonFlagHelp);
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "recording_bench")) return *rc;
  const qs::util::JsonStdout json_out(json);
  nlohmann::json fig = {{"benchmark", "recording"}, {"recording", path}};
  try {
    const LogReader log(path);
    const Totals t = print_sizes(log, fig);
    if (codecs) {
      bench_codecs(log);
      return 0;
    }
    bench_read(log, t, fig);
    bench_seeks(path, t.samples, seeks, fig);
    if (!no_write) {
      const bool temporary = out.empty();
      if (temporary) out = "/tmp/qs-recording-bench-" + std::to_string(getpid()) + ".db";
      bench_write(log, t, out, fig);
      if (temporary) std::filesystem::remove(out);
    }
  } catch (const LogError& e) {
    std::cerr << "recording_bench: " << e.what() << "\n";
    return 2;
  }
  return json_out.print(fig) ? 0 : 1;
}
