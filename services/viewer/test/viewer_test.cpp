// The viewer's parts without a browser: the conversions to the page's JSON, a recording's
// index answering states, cameras and jumps at exact ticks (a hand-built recording), and the
// process refusing bad input with one line and exit 2.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstring>

#include "common/dds/cdr.hpp"
#include "common/dds/convert.hpp"
#include "common/recording/log_writer.hpp"
#include "common/testing/child_process.hpp"
#include "services/viewer/recording_source.hpp"

namespace qs::viewer {
namespace {

using recording::Record;
using recording::Stream;

template <class T>
T zeroed() {
  T t;
  std::memset(&t, 0, sizeof t);
  return t;
}

std::shared_ptr<Stream> stream(int64_t id, const char* topic, const std::string& partition) {
  auto s = std::make_shared<Stream>();
  s->id = id;
  s->topic = topic;
  s->partition = partition;
  s->writer = "test";
  return s;
}

const RobotKey kRed1{Team::kRed, 1}, kBlue2{Team::kBlue, 2};

// 100 ticks: the red robot walks along x 1 cm per tick, the blue one stands; a status every
// 20 ticks, camera frames (with their vision reports) at ticks 15 and 45, a touch at tick
// 30 and a goal at tick 60.
void write_recording(const std::string& path) {
  recording::LogWriter log(path, {{"seed", "5"}});
  const auto truth = stream(1, topics::kGroundTruth, topics::kTruthPartition);
  const auto game = stream(2, topics::kGameState, topics::kGamePartition);
  const auto status = stream(3, topics::kRobotStatus, kRed1.partition());
  const auto camera = stream(4, topics::kCameraFrame, kRed1.partition());
  const auto vision = stream(5, topics::kVisionReport, kRed1.partition());
  const auto events = stream(6, topics::kRefereeEvent, topics::kGamePartition);
  const auto belief = stream(7, topics::kRobotBelief, kRed1.partition());
  int64_t ns = 1;
  const auto push = [&](const std::shared_ptr<Stream>& s, std::vector<uint8_t> cdr) {
    ++ns;
    log.push(Record{s, ns, ns, std::move(cdr)});
  };
  qs_msg_RobotTruth robots[2] = {};
  robots[0].robot = dds::to_msg(kRed1);
  robots[1].robot = dds::to_msg(kBlue2);
  std::vector<uint8_t> pixels(176 * 144 * 2);
  for (uint32_t tick = 0; tick < 100; ++tick) {
    auto gs = zeroed<qs_msg_GameState>();
    gs.tick = tick;
    gs.score_red = tick >= 60 ? 1 : 0;
    gs.phase = qs_msg_PHASE_PLAYING;
    push(game, dds::cdr_encode(gs));
    if (tick == 15 || tick == 45) {
      for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<uint8_t>(i * 7 + tick);
      auto f = zeroed<qs_msg_CameraFrame>();
      f.robot = dds::to_msg(kRed1);
      f.frame = tick;
      f.tick = tick;
      f.width = 176;
      f.height = 144;
      qs_borrow(f.data, pixels.data(), static_cast<uint32_t>(pixels.size()));
      push(camera, dds::cdr_encode(f));
      qs_msg_VisionObject objects[3] = {};
      for (auto& o : objects) o.bbox = {10, 20, 30, 40};
      auto v = zeroed<qs_msg_VisionReport>();
      v.robot = dds::to_msg(kRed1);
      v.frame = tick;
      qs_borrow(v.objects, objects, tick == 15 ? 3u : 1u);
      push(vision, dds::cdr_encode(v));
    }
    if (tick == 30 || tick == 60) {
      auto e = zeroed<qs_msg_RefereeEvent>();
      e.seq = tick / 30;
      e.tick = tick;
      e.kind = tick == 30 ? qs_msg_EVENT_BALL_TOUCHED : qs_msg_EVENT_GOAL;
      push(events, dds::cdr_encode(e));
    }
    if (tick % 20 == 0) {
      auto s = zeroed<qs_msg_RobotStatus>();
      s.robot = dds::to_msg(kRed1);
      s.tick = tick;
      s.role = qs_msg_ROLE_KICKER;
      s.pose_sigma = tick == 0 ? -1.0f : 0.1f;
      s.pose_estimate.x = 0.01 * tick + 0.05;
      s.touches = tick / 20;
      push(status, dds::cdr_encode(s));
      // its belief: the ball known from tick 40, one opponent perceived
      auto b = zeroed<qs_msg_RobotBelief>();
      b.robot = s.robot;
      b.tick = tick;
      b.ball.known = tick >= 40;
      b.ball.x = -0.02 * tick + 0.03;
      b.ball.sigma = 0.07f;
      qs_msg_PerceivedPlayer seen[1] = {};
      seen[0].side = qs_msg_PLAYER_OPPONENT;
      seen[0].y = -0.45;
      qs_borrow(b.players, seen, 1);
      push(belief, dds::cdr_encode(b));
    }
    robots[0].trunk.position.x = 0.01 * tick;
    robots[0].trunk.orientation.w = 1;
    robots[1].trunk.position.y = -0.5;
    robots[1].trunk.orientation = {std::cos(0.75), 0, 0, std::sin(0.75)};  // 1.5 rad
    auto gt = zeroed<qs_msg_GroundTruth>();
    gt.tick = tick;
    gt.ball.position.x = -0.02 * tick;
    qs_borrow(gt.robots, robots, 2);
    push(truth, dds::cdr_encode(gt));
  }
  log.close();
}

class RecordingSourceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test_support::TempDir;
    write_recording(dir_->file("r.db"));
  }
  static void TearDownTestSuite() { delete dir_; }
  static test_support::TempDir* dir_;
  RecordingSource src_{dir_->file("r.db")};
};
test_support::TempDir* RecordingSourceTest::dir_ = nullptr;

TEST_F(RecordingSourceTest, AnswersTheStateOfTheExactTick) {
  EXPECT_EQ(src_.first_tick(), 0);
  EXPECT_EQ(src_.last_tick(), 99);
  const json s = src_.state_at(42, 0);
  ASSERT_FALSE(s["truth"].is_null());
  EXPECT_EQ(s["truth"]["tick"], 42);
  EXPECT_NEAR(s["truth"]["robots"][0]["x"].get<double>(), 0.42, 1e-9);
  EXPECT_NEAR(s["truth"]["robots"][1]["theta"].get<double>(), 1.5, 1e-9);
  EXPECT_NEAR(s["truth"]["ball"]["x"].get<double>(), -0.84, 1e-9);
  // the game state carrying tick 43 is the one after tick 42
  EXPECT_EQ(s["game"]["tick"], 43);
  // the status of tick 40, not the later one
  EXPECT_EQ(s["status"]["red/1"]["tick"], 40);
  EXPECT_EQ(s["status"]["red/1"]["role"], "kicker");
  EXPECT_NEAR(s["status"]["red/1"]["belief"]["x"].get<double>(), 0.45, 1e-9);
  ASSERT_EQ(s["events"].size(), 1u);  // the touch of tick 30; the goal comes later
  EXPECT_EQ(s["events"][0]["kind"], "ball_touched");
  EXPECT_EQ(src_.state_at(60, 0)["game"]["score"]["red"], 1);
  // out of range: clamped
  EXPECT_EQ(src_.state_at(5000, 0)["truth"]["tick"], 99);
  EXPECT_TRUE(src_.state_at(0, 0)["status"]["red/1"]["belief"].is_null());  // not localised
}

TEST_F(RecordingSourceTest, BeliefsStandBesideTheStatusOfTheirTick) {
  const json early = src_.state_at(25, 0)["status"]["red/1"];
  EXPECT_TRUE(early["ball"].is_null()) << early;  // not yet known at tick 20
  const json s = src_.state_at(45, 0)["status"]["red/1"];
  ASSERT_TRUE(s["ball"].is_object()) << s;
  EXPECT_NEAR(s["ball"]["x"].get<double>(), -0.02 * 40 + 0.03, 1e-9);
  EXPECT_NEAR(s["ball"]["sigma"].get<double>(), 0.07, 1e-6);
  ASSERT_EQ(s["players"].size(), 1u);
  EXPECT_EQ(s["players"][0]["side"], "opponent");
  EXPECT_NEAR(s["players"][0]["y"].get<double>(), -0.45, 1e-9);
}

TEST_F(RecordingSourceTest, TrailsHoldOnePointPerTenthOfASecond) {
  const json s = src_.state_at(50, 0.3);
  const json& red = s["trail"]["robots"]["red/1"];
  ASSERT_EQ(red.size(), 4u);  // ticks 20, 30, 40, 50
  EXPECT_NEAR(red[0][0].get<double>(), 0.20, 1e-9);
  EXPECT_NEAR(red[3][0].get<double>(), 0.50, 1e-9);
}

TEST_F(RecordingSourceTest, CameraIsTheLatestFrameWithItsOwnVisionObjects) {
  EXPECT_TRUE(src_.camera_at("red/1", 10).is_null());  // no frame yet
  const json early = src_.camera_at("red/1", 44);
  EXPECT_EQ(early["frame"], 15);
  EXPECT_EQ(early["objects"].size(), 3u);
  const json late = src_.camera_at("red/1", 99);
  EXPECT_EQ(late["frame"], 45);
  EXPECT_EQ(late["objects"].size(), 1u);
  EXPECT_GT(late["bmp"].get<std::string>().size(), 1000u);
  EXPECT_TRUE(src_.camera_at("blue/2", 99).is_null());
}

TEST_F(RecordingSourceTest, JumpsToTheNextEventOfAKind) {
  EXPECT_EQ(src_.next_event("goal", 0), 60);
  EXPECT_EQ(src_.next_event("ball_touched", 0), 30);
  EXPECT_EQ(src_.next_event("ball_touched", 30), std::nullopt);
  EXPECT_EQ(src_.next_event("robot_fallen", 0), std::nullopt);
}

TEST(ViewJson, CameraImageIsTheFrameAsBmp) {
  // 2 x 2: the top row grey, the bottom row RGB (200, 50, 50) and (50, 50, 200) as the
  // renderer turns RGB into YUV (Y = 0.299 R + 0.587 G + 0.114 B, U = 128 + 0.492 (B - Y),
  // V = 128 + 0.877 (R - Y)), rounded
  std::vector<uint8_t> yuv = {128, 128, 128, 128, 128, 128,   // grey, grey
                              95,  106, 220, 67,  193, 113};  // reddish, bluish
  auto f = zeroed<qs_msg_CameraFrame>();
  f.width = 2;
  f.height = 2;
  f.layout = qs_msg_PIXEL_YUV444;
  qs_borrow(f.data, yuv.data(), static_cast<uint32_t>(yuv.size()));
  const auto bmp = camera_bmp(f);
  ASSERT_EQ(bmp.size(), 54u + 2 * 8);  // rows of 6 bytes padded to 8
  EXPECT_EQ(bmp[0], 'B');
  EXPECT_EQ(bmp[1], 'M');
  EXPECT_EQ(bmp[22], 2);  // height: bottom-up
  // the file's first row is the image's bottom one, as B, G, R: within the rounding of YUV
  const auto near = [](int a, int b) { return std::abs(a - b) <= 1; };
  EXPECT_TRUE(near(bmp[54], 50) && near(bmp[55], 50) && near(bmp[56], 200))
      << int(bmp[54]) << " " << int(bmp[55]) << " " << int(bmp[56]);
  EXPECT_TRUE(near(bmp[57], 200) && near(bmp[58], 50) && near(bmp[59], 50))
      << int(bmp[57]) << " " << int(bmp[58]) << " " << int(bmp[59]);
  EXPECT_EQ(bmp[62], 128);                    // the grey row above
  std::vector<uint8_t> yuyv(4 * 2 * 2, 128);  // 4 x 2 grey, YUYV
  f.width = 4;
  f.layout = qs_msg_PIXEL_YUYV;
  qs_borrow(f.data, yuyv.data(), static_cast<uint32_t>(yuyv.size()));
  EXPECT_EQ(camera_bmp(f).size(), 54u + 2 * 12);
  f.width = 400;  // more pixels than bytes: refused
  EXPECT_TRUE(camera_bmp(f).empty());
  EXPECT_EQ(base64({'a', 'b', 'c', 'd'}), "YWJjZA==");
}

// A port this test holds, for the busy-port case.
int hold_port(int& fd) {
  fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(fd, 1) != 0) return -1;
  socklen_t n = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  return ntohs(a.sin_port);
}

TEST_F(RecordingSourceTest, BadInputIsOneLineAndExit2) {
  const std::string view = test_support::bin("quadsoccer-view");
  const std::string log = dir_->file("r.db");
  int fd = -1;
  const int port = hold_port(fd);
  ASSERT_GT(port, 0);
  const struct {
    std::vector<std::string> argv;
    std::string says;
  } cases[] = {
      {{view, log, "--port", std::to_string(port)}, "the port is busy"},
      {{view, log, "--bind", "300.1.2.3"}, "not an IPv4 or IPv6 address"},
      {{view, log, "--port", "70000"}, "not in 1..65535"},
      {{view, dir_->file("none.db")}, "none.db"},
      {{view}, "either a recording or --domain"},
  };
  for (const auto& c : cases) {
    const auto r = test_support::run(c.argv, std::chrono::seconds(20));
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find(c.says), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
  close(fd);
}

}  // namespace
}  // namespace qs::viewer
