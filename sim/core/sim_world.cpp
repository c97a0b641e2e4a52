#include "sim/core/sim_world.hpp"

#include <algorithm>
#include <cmath>

#include "common/util/check.hpp"

namespace qs::sim {

namespace {

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

// What the cameras see of a robot: its links from the physics, its team's uniform.
render::SceneRobot scene_robot(const physics::RobotLinkPoses& p, const RobotKey& key) {
  render::SceneRobot r;
  r.team = key.team;
  r.X_FieldTrunk = p.trunk.isometry();
  r.X_FieldHead = p.head.isometry();
  for (int leg = 0; leg < model::kLegs; ++leg) {
    r.X_FieldThigh[leg] = p.thigh[leg].isometry();
    r.X_FieldShin[leg] = p.shin[leg].isometry();
    r.paw[leg] = p.paw[leg];
  }
  return r;
}

render::RenderOptions render_options(const config::MatchConfig& m) {
  render::RenderOptions o;
  o.width = m.camera_width;
  o.height = m.camera_height;
  o.layout = render::PixelLayout::kYuyv;
  return o;
}

physics::PhysicsOptions physics_options(const config::MatchConfig& m) {
  physics::PhysicsOptions p;
  p.step = m.physics_step;
  p.island_threads = m.physics_threads;
  return p;
}

}  // namespace

SimWorld::SimWorld(const config::MatchConfig& match, const referee::RefereeConfig& rules,
                   const model::FieldModel& field, const model::RobotModel& robot_model)
    : match_(match),
      field_(field),
      robot_model_(robot_model),
      physics_(field_, robot_model_, physics_options(match)),
      referee_(rules, field_),
      renderer_(field_, robot_model_, render_options(match)),
      steps_per_tick_(static_cast<int>(std::lround(match.tick / match.physics_step))),
      placement_rng_(match.seed) {
  const std::vector<RobotKey> keys = match.robots();
  const int n = static_cast<int>(keys.size());
  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<size_t>(i);
    const double side = keys[u].team == Team::kRed ? -1.0 : 1.0;
    const int body = physics_.add_robot(keys[u], {side * 0.3 * (1 + static_cast<double>(u / 2)),
                                                  0.3 * (u % 3) - 0.3, side > 0 ? M_PI : 0.0});
    robots_.emplace_back(keys[u], body,
                         CameraSchedule(match.camera_rate, match.tick,
                                        CameraSchedule::staggered_phase(match.camera_rate, i, n)),
                         match.seed * 1000 + u);
    QS_CHECK(body == i);  // robots_[i] is physics body i
  }
  sensing_.camera_width = match.camera_width;
  sensing_.noise_sigma = renderer_.noise_sigma();
  sensing_.camera_height = match.camera_height;
  sensing_.robots.resize(robots_.size());
}

// The scene every camera of this tick sees: the ball and every robot on the field.
void SimWorld::build_scene() {
  scene_.has_ball = true;
  scene_.ball = physics_.ball_state().position;
  scene_.robots.clear();
  for (const SimRobot& r : robots_)
    if (physics_.is_enabled(r.body))
      scene_.robots.push_back(scene_robot(physics_.link_poses(r.body), r.key));
}

const Sensing& SimWorld::sense() {
  sense_body();
  render_due();
  return sensing_;
}

const Sensing& SimWorld::sense_body() {
  const uint32_t k = tick_;
  sensing_.tick = k;
  sensing_.sim_ns = static_cast<uint64_t>(std::llround(k * match_.tick * 1e9));
  for (size_t i = 0; i < robots_.size(); ++i) {
    // a lost robot still gets its body sensors (not its camera): a restarted process
    // answers them, the referee sees its commands again and revives the body; every
    // schedule advances every tick, lost robots' too, so a rejoining robot keeps its turn
    SimRobot& r = robots_[i];
    RobotSensing& s = sensing_.robots[i];
    s.body = physics_.robot_sensors(r.body);
    s.ball_touch = referee_.take_ball_touch(r.key);
    s.camera_frame = 0;
    s.noise_key = 0;
    if (r.camera.due(k) && !r.lost) s.camera_frame = ++r.frame;
  }
  rendered_tick_ = false;
  return sensing_;
}

void SimWorld::render_due() {
  if (rendered_tick_) return;
  rendered_tick_ = true;
  bool any = false;
  for (const RobotSensing& s : sensing_.robots) any |= s.camera_frame != 0;
  if (!any) return;
  build_scene();
  for (size_t i = 0; i < robots_.size(); ++i)
    if (sensing_.robots[i].camera_frame != 0) {
      renderer_.render(scene_, physics_.camera_pose(robots_[i].body).isometry(), robots_[i].noise,
                       robots_[i].pixels);
      sensing_.robots[i].noise_key = renderer_.stats().noise_key;
    }
}

referee::WorldSnapshot SimWorld::snapshot(const TickInputs& in) const {
  const uint32_t k = tick_;
  referee::WorldSnapshot w;
  w.tick = k;
  w.time = (k + 1) * match_.tick;
  const physics::BallState b = physics_.ball_state();
  w.ball_position = b.position;
  w.ball_velocity = b.velocity;
  for (size_t i = 0; i < robots_.size(); ++i) {
    const SimRobot& sr = robots_[i];
    const physics::TrunkState t = physics_.trunk_state(sr.body);
    referee::RobotSnapshot r;
    r.robot = sr.key;
    r.trunk_position = t.X_FieldTrunk.position;
    r.yaw = yaw_of(t.X_FieldTrunk.orientation);
    r.fallen = physics_.is_fallen(sr.body);
    r.touched_ball = std::find(touches_.begin(), touches_.end(), sr.body) != touches_.end();
    if (lockstep()) {
      // lockstep: the age counts ticks, so no wall-clock reading changes a seeded match
      const int64_t last = in.robots[i].last_command_tick;
      const int64_t ticks = last < 0 ? static_cast<int64_t>(k) + 1 : static_cast<int64_t>(k) - last;
      r.command_age_s = static_cast<double>(std::max<int64_t>(ticks, 0)) * match_.tick;
    } else {
      r.command_age_s = in.robots[i].wall_command_age_s;
    }
    w.robots.push_back(r);
  }
  return w;
}

void SimWorld::apply(const referee::RefereeActions& a) {
  if (a.ball) physics_.set_ball(a.ball->position, Eigen::Vector3d::Zero());
  for (const auto& [key, pose] : a.robot_placements) {
    const int r = physics_.find_robot(key);
    // robots are never put down exactly: a seeded placement error of a few mm and degrees
    std::uniform_real_distribution<double> dxy(-0.005, 0.005), dth(-0.02, 0.02);
    const double ex = dxy(placement_rng_), ey = dxy(placement_rng_), et = dth(placement_rng_);
    if (r >= 0) physics_.reset_robot(r, {pose.x + ex, pose.y + ey, pose.theta + et});
  }
  for (const auto& key : a.make_limp) {
    const int r = physics_.find_robot(key);
    if (r < 0) continue;
    physics_.set_limp(r, true);
    robots_[static_cast<size_t>(r)].lost = true;
  }
  for (const auto& key : a.revive) {
    const int r = physics_.find_robot(key);
    if (r < 0) continue;
    physics_.set_limp(r, false);
    robots_[static_cast<size_t>(r)].lost = false;
  }
}

// Distance each trunk travelled on the carpet; referee placements are not walking.
void SimWorld::track_walked(bool after_placement) {
  for (SimRobot& r : robots_) {
    const Eigen::Vector2d p = physics_.trunk_state(r.body).X_FieldTrunk.position.head<2>();
    if (!after_placement && have_last_xy_) r.walked_m += (p - r.last_xy).norm();
    r.last_xy = p;
  }
  have_last_xy_ = true;
}

TickOutputs SimWorld::step(const TickInputs& in) {
  QS_CHECK(in.robots.size() == robots_.size());
  for (size_t i = 0; i < robots_.size(); ++i) {
    const ServoTargets& t = in.robots[i].targets;
    if (!robots_[i].lost)
      physics_.set_joint_targets(robots_[i].body, t.leg.data(), t.head_pan, t.head_tilt);
  }
  touches_.clear();
  for (int s = 0; s < steps_per_tick_; ++s) {
    physics_.step();
    for (int r : physics_.ball_touches())
      if (std::find(touches_.begin(), touches_.end(), r) == touches_.end()) touches_.push_back(r);
  }
  track_walked(/*after_placement=*/false);
  TickOutputs out;
  referee::RefereeActions actions = referee_.step(snapshot(in));
  apply(actions);
  track_walked(/*after_placement=*/true);
  out.events = std::move(actions.events);
  out.truth = truth();
  ++tick_;
  out.finished = referee_.state().phase == GamePhase::kFinished;
  trail_digest_ = fnv_mix(trail_digest_, out.truth.world_hash);
  return out;
}

uint64_t SimWorld::world_hash() const {
  uint64_t h = physics_.state_hash();
  h = fnv_mix(h, static_cast<uint64_t>(referee_.state().score_red));
  h = fnv_mix(h, static_cast<uint64_t>(referee_.state().score_blue));
  return h;
}

WorldTruth SimWorld::truth() const {
  WorldTruth t;
  t.tick = tick_;
  t.match_time = referee_.state().match_time;
  t.world_hash = world_hash();
  t.ball = physics_.ball_state();
  for (const SimRobot& r : robots_)
    t.robots.push_back({r.key, physics_.trunk_state(r.body), physics_.is_fallen(r.body), r.lost});
  return t;
}

GameView SimWorld::game() const {
  const referee::RefereeState& r = referee_.state();
  GameView g;
  g.phase = r.phase;
  g.tick = tick_;
  g.match_time = r.match_time;
  g.duration = match_.duration;
  g.half = r.half;
  g.score_red = r.score_red;
  g.score_blue = r.score_blue;
  g.kickoff = r.kickoff;
  g.robots_alive = static_cast<int>(
      std::count_if(robots_.begin(), robots_.end(), [](const SimRobot& s) { return !s.lost; }));
  g.robots_total = static_cast<int>(robots_.size());
  g.world_hash = world_hash();
  g.seed = match_.seed;
  return g;
}

}  // namespace qs::sim
