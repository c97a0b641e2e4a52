// Camera-topic latency between processes on loopback, at the real frame size and rate for
// 6 robots: one publisher process (the simulator's role) writes a YUYV frame per robot
// partition at the camera rate; one subscriber process per robot reads its own partition.
// Then, in the same run, the same pattern as raw UDP: one sender process sends a datagram
// of the frame's size to each of the robots' receiver processes (blocking recv on
// 127.0.0.1). Prints median and p99 latency (send to receive, CLOCK_REALTIME) and samples
// lost of both, and their ratio.
//
//   dds_latency_bench [--robots 6] [--rate 15] [--seconds 20] [--width 176 --height 144]
//                     [--reliable] [--listener] [--domain N] [--dds-config FILE] [--no-udp]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstring>
#include <fstream>
#include <iostream>
#include <thread>
#include <vector>

#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"
#include "common/util/cli.hpp"
#include "common/util/clock.hpp"
#include "common/util/json_stdout.hpp"
#include "common/util/robot_id.hpp"
#include "common/util/stats.hpp"

using namespace qs;
using namespace std::chrono_literals;

namespace {

struct Options {
  int robots = 6;
  double rate = 15;
  double seconds = 20;
  int width = 176, height = 144;
  bool reliable = false;
  bool udp = true;
  bool listener = false;
  dds::DomainConfig domain;
};

// Latencies and counts of one run, gathered from the subscriber processes' files.
struct Result {
  qs::Samples latency_us;
  uint64_t expected = 0, received = 0;
  double pct(double q) const { return latency_us.quantile(q); }
};

RobotKey robot_key(int i) { return RobotKey{i % 2 ? Team::kBlue : Team::kRed, i / 2 + 1}; }

// What a subscriber gathered; filled by its own thread (waitset) or Cyclone's (listener).
struct Gathered {
  const dds::Reader<qs_msg_CameraFrame>* reader = nullptr;
  std::vector<int64_t> lat;
  uint32_t received = 0, last_frame = 0;
  std::atomic<bool> done{false};
  void take() {
    reader->take_each([&](const qs_msg_CameraFrame& f, const dds_sample_info_t&) {
      if (f.frame == 0) {
        done = true;  // end marker
        return;
      }
      lat.push_back(static_cast<int64_t>(wall_ns() - f.wall_ns));
      ++received;
      last_frame = std::max(last_frame, f.frame);
    });
  }
};

void on_data_available(dds_entity_t, void* arg) { static_cast<Gathered*>(arg)->take(); }

// One robot's reader: writes "received last_frame" and the latencies (ns) to `out_path`.
// Wakes on a waitset (its own thread, as the robots do) or, with --listener, takes the
// samples in Cyclone's receive thread.
int run_subscriber(const Options& o, int index, const std::string& out_path) {
  const RobotKey key = robot_key(index);
  dds::Participant p(o.domain, key.partition());
  dds::Topic<qs_msg_CameraFrame> topic(p, topics::kCameraFrame);
  dds::Subscriber sub(p, {key.partition()});
  dds::Reader<qs_msg_CameraFrame> reader(sub, topic, dds::Qos::sensor_stream(2, o.reliable));
  Gathered g;
  g.reader = &reader;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds + 8);
  if (o.listener) {
    dds_listener_t* l = dds_create_listener(&g);
    dds_lset_data_available(l, on_data_available);
    dds_set_listener(reader.handle(), l);
    while (!g.done && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(50ms);
    dds_set_listener(reader.handle(), nullptr);
    dds_delete_listener(l);
  } else {
    dds::ReadCondition ready(reader.handle());
    dds::WaitSet ws(p);
    ws.attach(ready, 1);
    while (!g.done && std::chrono::steady_clock::now() < end) {
      ws.wait(100ms);
      g.take();
    }
  }
  std::ofstream out(out_path);
  out << g.received << " " << g.last_frame << "\n";
  for (auto l : g.lat) out << l << "\n";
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
      spdlog::error("dds_latency_bench: a subscriber did not match within 20 s");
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

// Raw UDP: receiver `index` on port base + index writes the same file as run_subscriber.
int run_udp_receiver(const Options& o, int index, uint16_t port, const std::string& out_path) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  int buf = 8 << 20;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
  timeval tv{0, 100000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port + index));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    std::perror("udp bind");
    return 1;
  }
  std::vector<uint8_t> datagram(static_cast<size_t>(o.width) * o.height * 2 + 64);
  std::vector<int64_t> lat;
  uint32_t received = 0, last_frame = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds + 8);
  while (std::chrono::steady_clock::now() < end) {
    const ssize_t n = recv(fd, datagram.data(), datagram.size(), 0);
    if (n < 16) continue;
    const uint64_t now = wall_ns();
    uint32_t frame = 0;
    uint64_t sent = 0;
    std::memcpy(&frame, datagram.data(), 4);
    std::memcpy(&sent, datagram.data() + 8, 8);
    if (frame == 0) break;  // end marker
    lat.push_back(static_cast<int64_t>(now - sent));
    ++received;
    last_frame = std::max(last_frame, frame);
  }
  close(fd);
  std::ofstream out(out_path);
  out << received << " " << last_frame << "\n";
  for (auto l : lat) out << l << "\n";
  return 0;
}

int run_udp_sender(const Options& o, uint16_t port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  int buf = 8 << 20;
  setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &buf, sizeof buf);
  std::vector<uint8_t> datagram(static_cast<size_t>(o.width) * o.height * 2, 128);
  std::vector<sockaddr_in> to(static_cast<size_t>(o.robots));
  for (int i = 0; i < o.robots; ++i) {
    to[i].sin_family = AF_INET;
    to[i].sin_port = htons(static_cast<uint16_t>(port + i));
    to[i].sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  std::this_thread::sleep_for(500ms);  // the receivers bind meanwhile
  auto send = [&](int i, uint32_t frame) {
    const uint64_t now = wall_ns();
    std::memcpy(datagram.data(), &frame, 4);
    std::memcpy(datagram.data() + 8, &now, 8);
    sendto(fd, datagram.data(), datagram.size(), 0, reinterpret_cast<sockaddr*>(&to[i]),
           sizeof to[i]);
  };
  const int frames = static_cast<int>(o.seconds * o.rate);
  const auto period = std::chrono::duration<double>(1.0 / o.rate);
  auto next = std::chrono::steady_clock::now();
  for (int n = 1; n <= frames; ++n) {
    for (int i = 0; i < o.robots; ++i) send(i, static_cast<uint32_t>(n));
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(300ms);
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < o.robots; ++i) send(i, 0);
  close(fd);
  return 0;
}

// Forks the receivers, then runs the sender in a process of its own, and gathers the files.
template <class Receiver, class Sender>
Result run_pattern(const Options& o, const std::string& dir, Receiver receiver, Sender sender,
                   int& rc) {
  std::vector<pid_t> kids;
  for (int i = 0; i < o.robots; ++i) {
    const pid_t pid = fork();
    if (pid == 0) _exit(receiver(i, dir + "-" + std::to_string(i)));
    kids.push_back(pid);
  }
  {
    const pid_t pub = fork();
    if (pub == 0) _exit(sender());
    int st = 0;
    waitpid(pub, &st, 0);
    rc = std::max(rc, WIFEXITED(st) ? WEXITSTATUS(st) : 1);
  }
  Result r;
  for (int i = 0; i < o.robots; ++i) {
    int st = 0;
    waitpid(kids[i], &st, 0);
    std::ifstream in(dir + "-" + std::to_string(i));
    uint64_t got = 0, last = 0;
    in >> got >> last;
    r.received += got;
    r.expected += static_cast<uint64_t>(o.seconds * o.rate);
    int64_t v;
    while (in >> v) r.latency_us.add(static_cast<double>(v) / 1000.0);
    std::remove((dir + "-" + std::to_string(i)).c_str());
  }
  return r;
}

// Prints one line and returns its figures as JSON.
nlohmann::json print_result(const char* what, const Result& r) {
  std::printf(
      "  %-5s samples sent %llu, received %llu, lost %llu; latency us: median %.1f  p90 %.1f"
      "  p99 %.1f  max %.1f\n",
      what, static_cast<unsigned long long>(r.expected),
      static_cast<unsigned long long>(r.received),
      static_cast<unsigned long long>(r.expected - std::min(r.expected, r.received)), r.pct(0.5),
      r.pct(0.9), r.pct(0.99), r.pct(1.0));
  return {
      {"transport", what},
      {"sent", r.expected},
      {"received", r.received},
      {"lost", r.expected - std::min(r.expected, r.received)},
      {"latency_us",
       {{"median", r.pct(0.5)}, {"p90", r.pct(0.9)}, {"p99", r.pct(0.99)}, {"max", r.pct(1.0)}}}};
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
  app.add_option("--dds-config", o.domain.config_file,
                 "Cyclone XML to use instead of the project's loopback configuration")
      ->check(CLI::ExistingFile);
  app.add_flag("!--no-udp", o.udp, "skip the raw UDP comparison");
  app.add_flag("--listener", o.listener,
               "subscribers take samples in a data-available listener instead of a waitset");
  bool json = false;
  app.add_flag("--json", json, qs::util::kJsonFlagHelp);
  if (!app.get_option("--domain")->count()) o.domain.domain_id = 200;
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "dds_latency_bench")) return *rc;

  const std::string dir = "/tmp/qs-latency-" + std::to_string(getpid());
  int rc = 0;
  const Result dds = run_pattern(
      o, dir, [&](int i, const std::string& f) { return run_subscriber(o, i, f); },
      [&] { return run_publisher(o); }, rc);
  // UDP ports above Cyclone's range for this domain (7400 + 250 x domain + ...)
  const auto port = static_cast<uint16_t>(7400 + 250 * o.domain.domain_id + 200);
  Result udp;
  if (o.udp)
    udp = run_pattern(
        o, dir, [&](int i, const std::string& f) { return run_udp_receiver(o, i, port, f); },
        [&] { return run_udp_sender(o, port); }, rc);
  const qs::util::JsonStdout out(json);  // after the runs: the forked children are gone
  nlohmann::json figures = {
      {"benchmark", "dds"},     {"robots", o.robots},    {"rate_hz", o.rate},
      {"width_px", o.width},    {"height_px", o.height}, {"reliable", o.reliable},
      {"listener", o.listener}, {"seconds", o.seconds},  {"dds_config", o.domain.config_file}};
  std::printf(
      "camera topic, %d robots x %.0f frames/s, %d x %d YUYV (%d B), %s, %s, %.0f s, loopback%s\n",
      o.robots, o.rate, o.width, o.height, o.width * o.height * 2,
      o.reliable ? "reliable" : "best effort", o.listener ? "listener" : "waitset", o.seconds,
      o.domain.config_file.empty() ? "" : (", DDS config " + o.domain.config_file).c_str());
  figures["results"] = {print_result("DDS", dds)};
  if (o.udp) {
    figures["results"].push_back(print_result("UDP", udp));
    std::printf("  DDS / raw UDP: median %.2fx, p99 %.2fx\n",
                udp.pct(0.5) > 0 ? dds.pct(0.5) / udp.pct(0.5) : 0.0,
                udp.pct(0.99) > 0 ? dds.pct(0.99) / udp.pct(0.99) : 0.0);
  }
  if (!out.print(figures)) return 1;
  return rc;
}
