// The monitor's faults: killed at random moments, a full disk, and a replay as
// fast as possible into a second monitor. Each runs real processes on this test's own DDS
// domain against a synthetic match (synthetic_match.hpp) and stops every process it started.
#include <gtest/gtest.h>
#include <sys/statvfs.h>

#include <filesystem>
#include <map>
#include <random>
#include <regex>
#include <thread>

#include "common/recording/log_reader.hpp"
#include "common/recording/sqlite.hpp"
#include "common/testing/test_domain.hpp"
#include "services/monitor/recorded_topics.hpp"
#include "tests/faults/synthetic_match.hpp"
#include "tests/integration/harness.hpp"

using namespace qs;
using namespace std::chrono_literals;
using qs::itest::bin;
using qs::itest::ChildProcess;
using qs::itest::eventually;

namespace {

namespace fs = std::filesystem;

dds::DomainConfig domain() {
  dds::DomainConfig c;
  c.domain_id = test_support::test_domain();
  return c;
}

// A fresh directory for this test, removed at the end.
struct Dir {
  Dir() : path(fs::temp_directory_path() / ("qs-faults-" + std::to_string(getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  fs::path path;
};

std::vector<std::string> monitor_args(const std::string& log) {
  return {bin("quadsoccer-monitor"),
          "--log",
          log,
          "--domain",
          std::to_string(domain().domain_id),
          "--stats-every",
          "0",
          "--camera-every",
          "1"};
}

std::string integrity(const std::string& path) {
  recording::sql::Db db(path, recording::sql::Db::Mode::kReadOnly);
  recording::sql::Stmt q(db, "PRAGMA integrity_check");
  return q.step() ? q.text_at(0) : "no answer";
}

// `replay --info` of a log: its exit code and output.
std::pair<int, std::string> info(const std::string& path) {
  ChildProcess p("replay-info", {bin("quadsoccer-replay"), "--info", path});
  const int rc = p.wait(30s);
  return {rc, p.output()};
}

// The highest tick any sample of the log names (decoded from the samples themselves).
int64_t highest_tick(const recording::LogReader& log) {
  std::map<int64_t, const monitor::RecordedTopic*> topic_of;
  for (const auto& s : log.streams()) topic_of[s.id] = monitor::find_recorded_topic(s.topic);
  int64_t highest = -1;
  log.for_each([&](const recording::LoggedSample& s) {
    const auto n = monitor::sample_numbers(*topic_of.at(s.stream), s.cdr, s.size);
    if (n.tick) highest = std::max(highest, static_cast<int64_t>(*n.tick));
    return true;
  });
  return highest;
}

bool is_recording(const ChildProcess& p) {
  return p.output().find("monitor: recording ") != std::string::npos;
}

}  // namespace

TEST(MonitorFaults, KilledAtRandomMomentsTheLogIsIntactAndSaysWhereItEnds) {
  Dir dir;
  faults::SyntheticMatch match(domain(), 1);
  match.start(5ms);
  std::mt19937 rng(10);
  std::uniform_int_distribution<int> delay_ms(100, 1500);
  for (int i = 0; i < 10; ++i) {
    SCOPED_TRACE("kill " + std::to_string(i));
    const std::string path = dir.file("killed-" + std::to_string(i) + ".db");
    ChildProcess monitor("monitor-kill", monitor_args(path));
    ASSERT_TRUE(eventually([&] { return is_recording(monitor); }, 10s)) << monitor.output();
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    monitor.kill_hard();
    ASSERT_EQ(monitor.wait(5s), -1);  // killed, no exit code
    EXPECT_EQ(integrity(path), "ok");
    const auto [rc, out] = info(path);
    ASSERT_EQ(rc, 0) << out;
    std::smatch m;
    ASSERT_TRUE(
        std::regex_search(out, m,
                          std::regex("truncated: recording ends at tick (\\d+) without a clean end "
                                     "\\(ticks (\\d+)\\.\\.(\\d+) recorded\\)")))
        << out;
    // the tick it names is the last one the log holds, and the range is the log's own
    const recording::LogReader log(path);
    EXPECT_EQ(std::stoll(m[1]), highest_tick(log)) << out;
    EXPECT_EQ(m[1], m[3]);
    EXPECT_LE(std::stoll(m[2]), std::stoll(m[3]));
    EXPECT_LE(std::stoll(m[3]), match.tick());
  }
}

TEST(MonitorFaults, FullDiskIsAnnouncedAtOnceExitsThreeAndTheLogSaysWhatWasLost) {
  if (std::system("unshare -m true 2>/dev/null") != 0)
    GTEST_SKIP() << "no private mount namespace here (needs root): the full-disk test cannot run";
  Dir dir;
  const std::string mnt = dir.file("disk");
  const std::string out = dir.file("copy");
  fs::create_directories(mnt);
  fs::create_directories(out);
  faults::SyntheticMatch match(domain(), 1, 3);  // 2 robots x 33 frames/s x 50 KB: 3 MB in ~1 s
  const std::string log = mnt + "/log.db";
  std::string command = "mount -t tmpfs -o size=3m tmpfs " + mnt + " || exit 90; ";
  for (const auto& a : monitor_args(log)) command += "'" + a + "' ";
  command += "& echo \"monitor pid $!\"; wait $!; echo \"monitor exit $?\"; cp " + mnt +
             "/log.db* " + out + "/";
  ChildProcess shell("disk-full", {"/usr/bin/unshare", "-m", "/bin/bash", "-c", command});
  ASSERT_TRUE(eventually([&] { return is_recording(shell); }, 10s)) << shell.output();
  std::smatch pid;
  const std::string started = shell.output();
  ASSERT_TRUE(std::regex_search(started, pid, std::regex("monitor pid (\\d+)"))) << started;
  ASSERT_TRUE(match.wait_for_monitor(10s));
  match.start(10ms);

  // the monitor's view of its file system. It holds a space reserve there from the start and
  // frees it on the failed write: free space jumping up by the reserve marks the failure
  const std::string its_disk = "/proc/" + pid[1].str() + "/root" + mnt;
  using clock = std::chrono::steady_clock;
  std::optional<clock::time_point> failed, announced;
  std::optional<uint64_t> last_free;
  const auto deadline = clock::now() + 30s;
  while (clock::now() < deadline && !announced) {
    struct statvfs st;
    if (!failed && statvfs(its_disk.c_str(), &st) == 0) {
      const uint64_t free = uint64_t{st.f_bavail} * st.f_bsize;
      if (last_free && free > *last_free + recording::LogWriter::kReserveBytes * 3 / 4)
        failed = clock::now();
      last_free = free;
    }
    if (shell.output().find("failed:") != std::string::npos) announced = clock::now();
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(announced) << shell.output();
  ASSERT_EQ(shell.wait(10s), 0) << shell.output();
  match.stop();
  const std::string text = shell.output();
  // (the jump and the line often come between two polls: then there is nothing to measure)
  if (failed) {
    const double delay_ms = std::chrono::duration<double, std::milli>(*announced - *failed).count();
    std::cout << "failed write to announcement: " << delay_ms << " ms\n";
    EXPECT_LT(delay_ms, 1000) << text;
  }
  EXPECT_NE(text.find("monitor exit 3"), std::string::npos) << text;
  // one line naming the file, the error and the last tick that is safe
  EXPECT_TRUE(
      std::regex_search(text, std::regex("quadsoccer-monitor: writing log '" + log +
                                         "' failed: database or disk is full; recording stopped, "
                                         "last tick safely recorded: \\d+")))
      << text;
  EXPECT_EQ(text.find("queue_full"), std::string::npos) << text;  // disk losses are not the queue's

  const std::string copy = out + "/log.db";
  EXPECT_EQ(integrity(copy), "ok");
  const auto [rc, summary] = info(copy);
  ASSERT_EQ(rc, 0) << summary;
  EXPECT_NE(summary.find("truncated: recording ends at tick"), std::string::npos) << summary;
  EXPECT_NE(summary.find("log failed: database or disk is full"), std::string::npos) << summary;
  EXPECT_TRUE(std::regex_search(summary, std::regex("losses: [1-9]\\d* lost \\([^)]*disk [1-9]")))
      << summary;
  const recording::LogReader reader(copy);
  EXPECT_EQ(reader.match().at("complete"), "0");
  EXPECT_EQ(reader.match().at("last_tick"), std::to_string(highest_tick(reader)));
}

TEST(MonitorFaults, ReplayAsFastAsPossibleDeliversEverySampleByteForByte) {
  Dir dir;
  const std::string original = dir.file("original.db");
  const std::string copy = dir.file("copy.db");
  {
    faults::SyntheticMatch match(domain(), 2);
    ChildProcess monitor("monitor-a", monitor_args(original));
    ASSERT_TRUE(eventually([&] { return is_recording(monitor); }, 10s)) << monitor.output();
    ASSERT_TRUE(match.wait_for_monitor(10s));
    std::this_thread::sleep_for(300ms);
    match.start(2ms);
    ASSERT_TRUE(eventually([&] { return match.tick() >= 1500; }, 30s));
    match.stop();
    std::this_thread::sleep_for(300ms);
    ASSERT_EQ(monitor.terminate(10s), 0) << monitor.output();
  }
  ChildProcess second("monitor-b", monitor_args(copy));
  ASSERT_TRUE(eventually([&] { return is_recording(second); }, 10s)) << second.output();
  ChildProcess replay("replay", {bin("quadsoccer-replay"), original, "--rate", "0", "--domain",
                                 std::to_string(domain().domain_id)});
  ASSERT_EQ(replay.wait(60s), 0) << replay.output();
  EXPECT_NE(replay.output().find("every reliable reader acknowledged every sample"),
            std::string::npos)
      << replay.output();
  std::this_thread::sleep_for(200ms);
  ASSERT_EQ(second.terminate(10s), 0) << second.output();

  // per topic and partition, the same samples in the same order, byte for byte
  using Blobs = std::map<std::pair<std::string, std::string>, std::vector<std::vector<uint8_t>>>;
  auto blobs = [](const std::string& path) {
    const recording::LogReader log(path);
    std::map<int64_t, std::pair<std::string, std::string>> key;
    for (const auto& s : log.streams()) key[s.id] = {s.topic, s.partition};
    Blobs out;
    log.for_each([&](const recording::LoggedSample& s) {
      out[key.at(s.stream)].emplace_back(s.cdr, s.cdr + s.size);
      return true;
    });
    return out;
  };
  const Blobs a = blobs(original), b = blobs(copy);
  size_t total = 0;
  for (const auto& [k, samples] : a) {
    total += samples.size();
    const auto it = b.find(k);
    ASSERT_NE(it, b.end()) << k.first << " [" << k.second
                           << "] missing from the replay's recording";
    EXPECT_EQ(it->second.size(), samples.size())
        << k.first << " [" << k.second << "]: first numbers "
        << monitor::test::u32_at_12(samples.front().data(), samples.front().size()) << " and "
        << monitor::test::u32_at_12(it->second.front().data(), it->second.front().size())
        << ", last " << monitor::test::u32_at_12(samples.back().data(), samples.back().size())
        << " and " << monitor::test::u32_at_12(it->second.back().data(), it->second.back().size());
    EXPECT_TRUE(it->second == samples) << k.first << " [" << k.second << "] differs";
  }
  EXPECT_EQ(a.size(), b.size());
  EXPECT_GT(total, 15000u);  // 1500 ticks of 2 v 2
  std::cout << "replay --rate 0: " << total
            << " samples recorded, the second monitor's copy identical\n";
  const auto [rc, out] = info(copy);
  EXPECT_NE(out.find("losses: 0 lost"), std::string::npos) << out;
}
