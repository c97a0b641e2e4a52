// Camera-topic latency between processes on loopback, at the real frame size and rate for
// 6 robots: one publisher process (the simulator's role) writes a YUYV frame per robot
// partition at the camera rate; one subscriber process per robot reads its own partition.
// Prints median and p99 latency (publish to receive, CLOCK_REALTIME) and samples lost.
//
//   dds_latency_bench [--robots 6] [--rate 15] [--seconds 20] [--width 176 --height 144]
//                     [--reliable] [--domain N]
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <iostream>
#include <thread>
#include <vector>

#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"
#include "common/util/cli.hpp"
#include "common/util/clock.hpp"
#include "common/util/robot_id.hpp"

using namespace qs;
using namespace std::chrono_literals;

namespace {

struct Options {
  int robots = 6;
  double rate = 15;
  double seconds = 20;
  int width = 176, height = 144;
  bool reliable = false;
  dds::DomainConfig domain;
};

RobotKey robot_key(int i) { return RobotKey{i % 2 ? Team::kBlue : Team::kRed, i / 2 + 1}; }

// One robot's reader: writes "latency_ns..." and the highest frame seen to `out_path`.
int run_subscriber(const Options& o, int index, const std::string& out_path) {
  const RobotKey key = robot_key(index);
  dds::Participant p(o.domain, key.partition());
  dds::Topic<qs_msg_CameraFrame> topic(p, topics::kCameraFrame);
  dds::Subscriber sub(p, {key.partition()});
  dds::Reader<qs_msg_CameraFrame> reader(sub, topic, dds::Qos::sensor_stream(2, o.reliable));
  dds::ReadCondition ready(reader.handle());
  dds::WaitSet ws(p);
  ws.attach(ready, 1);
  std::vector<int64_t> lat;
  uint32_t received = 0, last_frame = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds + 8);
  while (std::chrono::steady_clock::now() < end) {
    ws.wait(100ms);
    bool done = false;
    reader.take_each([&](const qs_msg_CameraFrame& f, const dds_sample_info_t&) {
      if (f.frame == 0) {
        done = true;  // end marker
        return;
      }
      lat.push_back(static_cast<int64_t>(wall_ns() - f.wall_ns));
      ++received;
      last_frame = std::max(last_frame, f.frame);
    });
    if (done) break;
  }
  std::ofstream out(out_path);
  out << received << " " << last_frame << "\n";
  for (auto l : lat) out << l << "\n";
  return 0;
}

int run_publisher(const Options& o) {
  dds::Participant p(o.domain, "sim");
  dds::Topic<qs_msg_CameraFrame> topic(p, topics::kCameraFrame);
  std::vector<std::unique_ptr<dds::Publisher>> pubs;
  std::vector<std::unique_ptr<dds::Writer<qs_msg_CameraFrame>>> writers;
  for (int i = 0; i < o.robots; ++i) {
    pubs.push_back(
        std::make_unique<dds::Publisher>(p, std::vector<std::string>{robot_key(i).partition()}));
    writers.push_back(std::make_unique<dds::Writer<qs_msg_CameraFrame>>(
        *pubs.back(), topic, dds::Qos::sensor_stream(2, o.reliable)));
  }
  for (auto& w : writers)
    if (!w->wait_for_readers(1, 20s)) {
      std::cerr << "a subscriber did not match within 20 s\n";
      return 1;
    }
  std::this_thread::sleep_for(500ms);
  std::vector<uint8_t> pixels(static_cast<size_t>(o.width) * o.height * 2, 128);
  qs_msg_CameraFrame f;
  std::memset(&f, 0, sizeof f);
  f.layout = qs_msg_PIXEL_YUYV;
  f.width = static_cast<uint16_t>(o.width);
  f.height = static_cast<uint16_t>(o.height);
  qs_borrow(f.data, pixels.data(), static_cast<uint32_t>(pixels.size()));
  const int frames = static_cast<int>(o.seconds * o.rate);
  const auto period = std::chrono::duration<double>(1.0 / o.rate);
  auto next = std::chrono::steady_clock::now();
  for (int n = 1; n <= frames; ++n) {
    for (int i = 0; i < o.robots; ++i) {
      f.robot = dds::to_msg(robot_key(i));
      f.frame = static_cast<uint32_t>(n);
      f.wall_ns = wall_ns();
      writers[i]->write(f);
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(300ms);
  for (int i = 0; i < o.robots; ++i) {
    f.robot = dds::to_msg(robot_key(i));
    f.frame = 0;
    for (int k = 0; k < 5; ++k) writers[i]->write(f);
  }
  std::this_thread::sleep_for(300ms);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"camera-topic latency between processes on loopback"};
  app.add_option("--robots", o.robots)->check(CLI::Range(1, 22));
  app.add_option("--rate", o.rate)->check(CLI::Range(1.0, 200.0));
  app.add_option("--seconds", o.seconds)->check(CLI::Range(1.0, 600.0));
  app.add_option("--width", o.width)->check(CLI::Range(16, 640));
  app.add_option("--height", o.height)->check(CLI::Range(16, 480));
  app.add_flag("--reliable", o.reliable, "reliable stream (as in lockstep) instead of best effort");
  app.add_option("--domain", o.domain.domain_id, "DDS domain id")->check(CLI::Range(0, 230));
  if (!app.get_option("--domain")->count()) o.domain.domain_id = 200;
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "dds_latency_bench")) return *rc;

  const std::string dir = "/tmp/qs-latency-" + std::to_string(getpid());
  std::vector<pid_t> kids;
  for (int i = 0; i < o.robots; ++i) {
    const pid_t pid = fork();
    if (pid == 0) _exit(run_subscriber(o, i, dir + "-" + std::to_string(i)));
    kids.push_back(pid);
  }
  int rc = 0;
  {
    const pid_t pub = fork();
    if (pub == 0) _exit(run_publisher(o));
    int st = 0;
    waitpid(pub, &st, 0);
    rc = WIFEXITED(st) ? WEXITSTATUS(st) : 1;
  }
  std::vector<int64_t> all;
  uint64_t received = 0, expected = 0;
  for (int i = 0; i < o.robots; ++i) {
    int st = 0;
    waitpid(kids[i], &st, 0);
    std::ifstream in(dir + "-" + std::to_string(i));
    uint64_t got = 0, last = 0;
    in >> got >> last;
    received += got;
    expected += static_cast<uint64_t>(o.seconds * o.rate);
    int64_t v;
    while (in >> v) all.push_back(v);
    std::remove((dir + "-" + std::to_string(i)).c_str());
  }
  std::sort(all.begin(), all.end());
  auto pct = [&](double q) {
    return all.empty() ? 0.0
                       : static_cast<double>(
                             all[std::min(all.size() - 1, static_cast<size_t>(q * all.size()))]) /
                             1000.0;
  };
  std::printf(
      "camera topic, %d robots x %.0f frames/s, %d x %d YUYV (%d B), %s, %.0f s, loopback\n",
      o.robots, o.rate, o.width, o.height, o.width * o.height * 2,
      o.reliable ? "reliable" : "best effort", o.seconds);
  std::printf("  samples sent %llu, received %llu, lost %llu\n",
              static_cast<unsigned long long>(expected), static_cast<unsigned long long>(received),
              static_cast<unsigned long long>(expected - std::min(expected, received)));
  std::printf("  latency us: median %.1f  p90 %.1f  p99 %.1f  max %.1f\n", pct(0.5), pct(0.9),
              pct(0.99), pct(1.0));
  return rc;
}
