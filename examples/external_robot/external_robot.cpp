// external_robot: a minimal robot program of its own that joins a quadsoccer match as
// robot/<team>/<number> (docs/your-team.md, step c): it takes its body sensors and camera
// frames, finds the ball with the onboard vision, turns toward it and walks at it with the
// crawl gait, and sends its joint command every tick (and its vision report per frame).
// Lockstep matches only (it looks at the frame each tick's sensors announce).
//   external_robot --team red --number 3 --domain D [--match FILE]
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <string>

#include "common/config/match_config.hpp"
#include "common/dds/convert.hpp"
#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "common/util/cli.hpp"
#include "services/robot/app/robot_msg.hpp"
#include "services/robot/app/robot_node.hpp"
#include "services/robot/locomotion/locomotion.hpp"
#include "services/robot/vision/calibration.hpp"
#include "services/robot/vision/pipeline.hpp"

using namespace qs;
using namespace std::chrono_literals;
using Motion = locomotion::MotionRequest::Motion;

namespace {

struct Ball {
  bool seen = false;
  double bearing = 0;  // rad, body frame (camera azimuth + head pan)
};

// The ball in one camera frame, through the onboard vision.
Ball look(vision::VisionPipeline& vision, const model::RobotModel& model,
          const robot::CameraImage& image, qs_msg_VisionReport& report,
          std::vector<qs_msg_VisionObject>& objects) {
  vision::ImageView view{image.width,
                         image.height,
                         image.layout == qs_msg_PIXEL_YUV444 ? vision::PixelLayout::kYuv444
                                                             : vision::PixelLayout::kYuyv,
                         image.data.data(),
                         image.data.size(),
                         0};
  const Eigen::Isometry3d X_TrunkCamera = model.camera_in_trunk(image.head_pan, image.head_tilt);
  vision::CameraGeometry camera;
  camera.height = 0.125 + X_TrunkCamera.translation().z();  // the crawl's body height
  camera.tilt = std::asin((X_TrunkCamera.linear() * Eigen::Vector3d::UnitX()).z());
  Ball ball;
  objects.clear();
  for (const vision::ObjectPercept& o : vision.process(view, camera).objects) {
    objects.push_back(robot::to_msg(o));
    if (o.label == vision::ObjectLabel::kBall && !ball.seen)
      ball = {true, o.azimuth + image.head_pan};
  }
  report.frame = image.frame;
  report.capture_ns = image.capture_ns;
  qs_borrow(report.objects, objects.data(), static_cast<uint32_t>(objects.size()));
  return ball;
}

// Walk at a ball ahead, turn toward one aside, rotate to find a lost one; look down ahead.
locomotion::MotionRequest steer(const Ball& ball, int ticks_since_seen) {
  locomotion::MotionRequest r;
  r.head_tilt = -0.4;
  if (ticks_since_seen > 100) {
    r.motion = Motion::kRotateCcw;
    r.rotation_rate = 0.5;
  } else if (std::abs(ball.bearing) > 0.35) {
    r.motion = ball.bearing > 0 ? Motion::kRotateCcw : Motion::kRotateCw;
    r.rotation_rate = 0.5;
  } else {
    r.motion = Motion::kWalk;
    r.speed = 0.07;
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string team = "red", match_file;
  int number = 3;
  dds::DomainConfig domain;
  CLI::App app{"external_robot: a robot program of its own (docs/your-team.md, step c)"};
  app.add_option("--team", team, "red or blue");
  app.add_option("--number", number, "its number in the team");
  app.add_option("--domain", domain.domain_id, "the match's DDS domain id");
  app.add_option("--match", match_file, "the match file (its robot, field and calibration)");
  if (const auto rc = util::parse_flags(app, argc, argv, "external_robot")) return *rc;
  dds::Shutdown::install();
  const RobotKey key = make_robot_key(team, number);
  const config::MatchConfig match =
      match_file.empty() ? config::MatchConfig{} : config::load_match_config(match_file);
  const model::RobotModel model = model::load_robot_model(match.robot_model);
  vision::VisionPipeline vision(
      vision::load_calibration(match.calibration.empty()
                                   ? config::calibration_for_field(match.field)
                                   : match.calibration),
      vision::beacon_table_from(model::load_field_model(match.field)));
  locomotion::Locomotion legs(model);
  robot::RobotNode node(domain, key);
  const auto game = node.wait_for_game();
  if (!game) return 1;
  const bool lockstep = game->clock == qs_msg_CLOCK_MODE_LOCKSTEP;
  node.open_streams(lockstep);
  std::cout << key.partition() << ": external robot joined" << std::endl;

  qs_msg_BodySensors s;
  robot::CameraImage image;
  qs_msg_VisionReport report{};
  report.robot = dds::to_msg(key);
  std::vector<qs_msg_VisionObject> objects;
  Ball ball;
  int since_seen = 1000, frames_with_ball = 0;
  Motion motion = Motion::kKick;  // none yet
  while (!dds::Shutdown::requested() && node.game().phase != qs_msg_PHASE_FINISHED) {
    if (!node.next_sensors(s, 500ms)) {
      node.refresh_game();
      continue;
    }
    if (lockstep) node.sync_game(s.tick, 10s, [](const qs_msg_RefereeEvent&) {});
    ++since_seen;
    if (s.camera_frame != 0 && lockstep && node.wait_frame(s.camera_frame, image, 10s)) {
      const Ball b = look(vision, model, image, report, objects);
      node.send(report);
      if (b.seen) ball = b, since_seen = 0, ++frames_with_ball;
    }
    // a new request only when the motion changes: each change waits for a foothold instant
    const auto request = node.game().phase == qs_msg_PHASE_PLAYING ? steer(ball, since_seen)
                                                                   : locomotion::MotionRequest{};
    if (request.motion != motion) legs.set_request(request);
    motion = request.motion;
    const Eigen::Vector3d accel(s.accelerometer[0], s.accelerometer[1], s.accelerometer[2]);
    const locomotion::JointCommand& jc = legs.tick(match.tick, accel);
    qs_msg_JointCommand c;
    std::memset(&c, 0, sizeof c);
    c.robot = dds::to_msg(key);
    c.tick = s.tick;
    for (int i = 0; i < model::kLegJoints; ++i) c.leg_target[i] = static_cast<float>(jc.legs[i]);
    c.head_pan = static_cast<float>(jc.head_pan);
    c.head_tilt = static_cast<float>(jc.head_tilt);
    node.send(c);
  }
  node.flush(2000ms);
  std::cout << key.partition() << ": saw the ball in " << frames_with_ball << " frames"
            << std::endl;
  return 0;
}
