// The viewer in a real browser (headless Chromium through the DevTools protocol): on a
// recording of a 10 s match the page draws the six robots and the ball where the recording
// has them at a chosen tick (within 1 cm), a seek moves them to another tick's positions,
// clicking a robot shows its camera image (not blank) with one box per object of its vision
// report; live, a game-state change shows within 1 s and states arrive at 20/s or more.
// Screenshots of each view go to <build>/tests/viewer/screenshots.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <thread>

#include "common/dds/cdr.hpp"
#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"
#include "common/recording/log_reader.hpp"
#include "common/testing/child_process.hpp"
#include "common/testing/test_domain.hpp"
#include "tests/viewer/cdp_client.hpp"

namespace qs::test_support {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

std::string screenshot_path(const std::string& name) {
  const auto dir = std::filesystem::path(binary_dir()) / "tests/viewer/screenshots";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Starts quadsoccer-view with `args` on a free port; waits until it serves.
std::unique_ptr<ChildProcess> start_viewer(std::vector<std::string> args, std::string& url) {
  const int port = free_port();
  args.insert(args.begin(), bin("quadsoccer-view"));
  args.insert(args.end(), {"--port", std::to_string(port), "--duration", "120"});
  auto v = std::make_unique<ChildProcess>("viewer", args);
  url = "http://127.0.0.1:" + std::to_string(port) + "/";
  EXPECT_TRUE(eventually([&] { return v->output().find(url) != std::string::npos; }, 30s))
      << v->output();
  return v;
}

// What the recording holds, read with the recording's own reader (not the viewer's index).
struct Recorded {
  std::map<int64_t, json> truth;  // tick -> {robot -> [x, y]}, "ball" -> [x, y]
  struct Frame {
    std::string robot;
    uint32_t frame = 0, tick = 0;
  };
  std::vector<Frame> frames;
  std::map<std::pair<std::string, uint32_t>, size_t> objects;  // (robot, frame) -> count
};

Recorded read_recording(const std::string& path) {
  Recorded r;
  const recording::LogReader log(path);
  std::map<int64_t, std::string> topic;
  for (const auto& s : log.streams()) topic[s.id] = s.topic;
  log.for_each_of(
      {topics::kGroundTruth, topics::kCameraFrame, topics::kVisionReport},
      [&](const recording::LoggedSample& s) {
        const std::string& t = topic[s.stream];
        if (t == topics::kGroundTruth) {
          dds::Decoded<qs_msg_GroundTruth> d;
          if (!d.decode(s.cdr, s.size)) return true;
          json& at = r.truth[d->tick];
          at["ball"] = {d->ball.position.x, d->ball.position.y};
          for (uint32_t i = 0; i < d->robots._length; ++i) {
            const auto& rt = d->robots._buffer[i];
            at[dds::from_msg(rt.robot).name()] = {rt.trunk.position.x, rt.trunk.position.y};
          }
        } else if (t == topics::kCameraFrame) {
          dds::Decoded<qs_msg_CameraFrame> d;
          if (d.decode(s.cdr, s.size))
            r.frames.push_back({dds::from_msg(d->robot).name(), d->frame, d->tick});
        } else {
          dds::Decoded<qs_msg_VisionReport> d;
          if (d.decode(s.cdr, s.size))
            r.objects[{dds::from_msg(d->robot).name(), d->frame}] = d->objects._length;
        }
        return true;
      });
  return r;
}

// A browser with the viewer's page open.
class ViewerPage : public ::testing::Test {
 protected:
  // Opens the page and waits until it drew its first state.
  void open(const std::string& url) {
    browser_.navigate(url);
    ASSERT_TRUE(
        browser_.wait_for("window.qsViewerState && qsViewerState.ready && "
                          "qsViewerState.robots.length > 0",
                          30s));
  }
  Browser browser_{1400, 900};
};

// The page on a recording of a 10 s match made once for the suite.
class ViewerRecording : public ViewerPage {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    log_ = dir_->file("match.db");
    const auto r =
        run({bin("quadsoccer-launch"), "--config", source_path("deploy/matches/default.yaml"),
             "--duration", "10", "--seed", "5", "--domain", std::to_string(test_domain()), "--log",
             log_, "--weights-dir", ""},
            240s);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    recorded_ = new Recorded(read_recording(log_));
  }
  static void TearDownTestSuite() {
    delete recorded_;
    delete dir_;
  }

  // The drawn positions, turned back from canvas pixels into field metres.
  json drawn() {
    return browser_.eval(R"(
      (() => { const s = qsViewerState, v = s.view, out = {};
        for (const r of s.robots) out[r.robot] = [(r.px - v.ox) / v.scale, (v.oy - r.py) / v.scale];
        out.ball = [(s.ball.px - v.ox) / v.scale, (v.oy - s.ball.py) / v.scale];
        out.tick = s.tick; return out; })())");
  }

  void expect_drawn_at(int64_t tick) {
    const json d = drawn();
    ASSERT_EQ(d["tick"], tick);
    const json& want = recorded_->truth.at(tick);
    EXPECT_EQ(want.size(), 7u);  // 6 robots and the ball
    for (const auto& [name, p] : want.items()) {
      ASSERT_TRUE(d.contains(name)) << name << " not drawn at tick " << tick;
      EXPECT_NEAR(d[name][0].get<double>(), p[0].get<double>(), 0.01) << name;
      EXPECT_NEAR(d[name][1].get<double>(), p[1].get<double>(), 0.01) << name;
    }
  }

  static TempDir* dir_;
  static std::string log_;
  static Recorded* recorded_;
  void seek_and_compare();
  void select_and_check_camera();
};
TempDir* ViewerRecording::dir_ = nullptr;
std::string ViewerRecording::log_;
Recorded* ViewerRecording::recorded_ = nullptr;

// One test on one recording (each test of a suite is a process of its own under CTest, and
// the match is the costly part): the positions at a tick, a seek, then the camera.
TEST_F(ViewerRecording, DrawsTheTickSeeksAndShowsTheSelectedCamera) {
  std::string url;
  const auto viewer = start_viewer({log_}, url);
  open(url);
  seek_and_compare();
  select_and_check_camera();
}

void ViewerRecording::seek_and_compare() {
  browser_.eval("qsViewerSeek(300)");
  expect_drawn_at(300);
  browser_.screenshot(screenshot_path("viewer-recording.png"));
  // a seek moves everything to the other tick's positions
  browser_.eval("document.getElementById('trails').click(); qsViewerSeek(850)");
  expect_drawn_at(850);
  const json& a = recorded_->truth.at(300);
  const json& b = recorded_->truth.at(850);
  double moved = 0;
  for (const auto& [name, p] : a.items())
    moved = std::max(moved, std::hypot(p[0].get<double>() - b[name][0].get<double>(),
                                       p[1].get<double>() - b[name][1].get<double>()));
  EXPECT_GT(moved, 0.05) << "nothing moved between the two ticks: the seek proves nothing";
  browser_.screenshot(screenshot_path("viewer-trails.png"));
}

void ViewerRecording::select_and_check_camera() {
  // a recorded frame whose report found several objects
  const Recorded::Frame* pick = nullptr;
  for (const auto& f : recorded_->frames) {
    const auto n = recorded_->objects.find({f.robot, f.frame});
    if (n != recorded_->objects.end() && n->second >= 2 &&
        (!pick || n->second > recorded_->objects.at({pick->robot, pick->frame})))
      pick = &f;
  }
  ASSERT_NE(pick, nullptr) << "no recorded frame with two or more vision objects";
  const size_t objects = recorded_->objects.at({pick->robot, pick->frame});
  browser_.eval("document.getElementById('trails').click()");  // trails off again
  browser_.eval("qsViewerSeek(" + std::to_string(pick->tick) + ")");
  // a real click on the robot where the page drew it
  const json at = browser_.eval(R"(
    (() => { const c = document.getElementById('field').getBoundingClientRect();
      const f = document.getElementById('field');
      const r = qsViewerState.robots.find((r) => r.robot === ')" +
                                pick->robot + R"(');
      return [c.left + r.px * c.width / f.width, c.top + r.py * c.height / f.height]; })())");
  browser_.click(at[0].get<double>(), at[1].get<double>());
  ASSERT_TRUE(browser_.wait_for("qsViewerState.camera", 20s));
  const json cam = browser_.eval("qsViewerState.camera");
  EXPECT_EQ(cam["robot"], pick->robot);
  EXPECT_EQ(cam["frame"], pick->frame);
  EXPECT_EQ(cam["objects"], objects);
  EXPECT_EQ(cam["boxes"], objects);
  // not blank: many distinct colours in the image
  const json colours = browser_.eval(R"(
    (() => { const c = document.getElementById('camera'), g = c.getContext('2d');
      const d = g.getImageData(0, 0, c.width, c.height).data, seen = new Set();
      for (let i = 0; i < d.length; i += 4 * 7) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      return seen.size; })())");
  EXPECT_GT(colours.get<int>(), 50);
  browser_.screenshot(screenshot_path("viewer-camera.png"));
}

// A fake simulator for the live test: game state and ground truth, as the real one writes.
class FakeSim {
 public:
  explicit FakeSim(uint32_t domain)
      : participant_(config(domain), "sim"),
        game_topic_(participant_, topics::kGameState),
        truth_topic_(participant_, topics::kGroundTruth),
        game_pub_(participant_, {topics::kGamePartition}),
        truth_pub_(participant_, {topics::kTruthPartition}),
        game_(game_pub_, game_topic_, dds::Qos::state(1)),
        truth_(truth_pub_, truth_topic_, dds::Qos::sensor_stream(4, true)) {}
  void game(uint16_t score_red) {
    qs_msg_GameState g{};
    g.phase = qs_msg_PHASE_PLAYING;
    g.tick = tick_;
    g.half = 1;
    g.duration = 120;
    g.match_time = tick_ * 0.01;
    g.score_red = score_red;
    game_.write(g);
  }
  void truth() {
    qs_msg_RobotTruth robots[6] = {};
    for (int i = 0; i < 6; ++i) {
      robots[i].robot = dds::to_msg(RobotKey{i < 3 ? Team::kRed : Team::kBlue, i % 3 + 1});
      robots[i].trunk.position = {(i < 3 ? -0.5 : 0.5) + 0.001 * tick_, 0.5 * (i % 3) - 0.5, 0};
      robots[i].trunk.orientation = {i < 3 ? 1.0 : 0.0, 0, 0, i < 3 ? 0.0 : 1.0};
    }
    qs_msg_GroundTruth t{};
    t.tick = ++tick_;
    t.ball.position = {0.002 * tick_, 0.1, 0.04};
    qs_borrow(t.robots, robots, 6);
    truth_.write(t);
  }

 private:
  static dds::DomainConfig config(uint32_t domain) {
    dds::DomainConfig c;
    c.domain_id = domain;
    return c;
  }
  dds::Participant participant_;
  dds::Topic<qs_msg_GameState> game_topic_;
  dds::Topic<qs_msg_GroundTruth> truth_topic_;
  dds::Publisher game_pub_, truth_pub_;
  dds::Writer<qs_msg_GameState> game_;
  dds::Writer<qs_msg_GroundTruth> truth_;
  uint32_t tick_ = 0;
};

TEST_F(ViewerPage, LiveShowsAGameStateChangeWithinOneSecond) {
  const uint32_t domain = another_test_domain();
  FakeSim sim(domain);
  std::atomic<bool> stop{false};
  std::thread feed([&] {
    while (!stop) {
      sim.truth();
      std::this_thread::sleep_for(20ms);  // 50 states per second
    }
  });
  sim.game(0);
  std::string url;
  const auto viewer = start_viewer({"--domain", std::to_string(domain)}, url);
  open(url);
  ASSERT_TRUE(browser_.wait_for("qsViewerState.game && qsViewerState.game.score.red === 0", 10s));
  // states arrive at 20 per second or more
  const int before = browser_.eval("qsViewerState.updates").get<int>();
  std::this_thread::sleep_for(2s);
  const int updates = browser_.eval("qsViewerState.updates").get<int>() - before;
  EXPECT_GE(updates, 40) << "states per 2 s";
  // a goal: the page shows the new score within 1 s
  const auto t0 = std::chrono::steady_clock::now();
  sim.game(1);
  ASSERT_TRUE(
      browser_.wait_for("qsViewerState.game.score.red === 1 && "
                        "document.getElementById('score-red').textContent === '1'",
                        1s));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "live: a game-state change showed after " << ms << " ms; " << updates / 2.0
            << " states per second\n";
  EXPECT_EQ(browser_.eval("qsViewerState.robots.length").get<int>(), 6);
  browser_.screenshot(screenshot_path("viewer-live.png"));
  stop = true;
  feed.join();
}

}  // namespace
}  // namespace qs::test_support
