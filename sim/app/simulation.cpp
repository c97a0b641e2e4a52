#include "sim/app/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>

#include "common/dds/convert.hpp"
#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "common/util/hash.hpp"
#include "common/util/clock.hpp"
#include "common/util/stats.hpp"
#include "sim/app/camera_schedule.hpp"
#include "sim/bridge/sim_bridge.hpp"
#include "sim/physics/physics_world.hpp"
#include "sim/referee/referee.hpp"
#include "sim/render/camera_renderer.hpp"

namespace qs::sim {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

constexpr uint32_t kRealTimeCommandWindow = 25;  // ticks a real-time command may lag the simulator

qs_msg_Vector3 v3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
qs_msg_Quaternion q4(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

// What the cameras see of robot i: its links from the physics, its team's uniform.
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

}  // namespace

struct Simulation::Impl {
  explicit Impl(const SimulationOptions& o)
      : opt(o),
        field(model::load_field_model(o.match.field)),
        robot_model(model::load_robot_model(o.match.robot_model)),
        keys(o.match.robots()),
        physics(field, robot_model, physics_options(o.match)),
        referee(o.match.referee_rules(), field),
        bridge(o.domain, robot_model, keys, o.match.mode == config::ClockMode::kLockstep),
        steps_per_tick(static_cast<int>(std::lround(o.match.tick / o.match.physics_step))),
        renderer(field, robot_model, render_options(o.match)) {
    // robots start at the centre line until the referee's kick-off formation places them
    for (size_t i = 0; i < keys.size(); ++i) {
      const double side = keys[i].team == Team::kRed ? -1.0 : 1.0;
      physics.add_robot(keys[i], {side * 0.3 * (1 + static_cast<double>(i / 2)), 0.3 * (i % 3) - 0.3,
                                  side > 0 ? M_PI : 0.0});
      camera_noise.emplace_back(o.match.seed * 1000 + i);
      schedules.emplace_back(o.match.camera_rate, o.match.tick,
                             CameraSchedule::staggered_phase(o.match.camera_rate, static_cast<int>(i),
                                                             static_cast<int>(keys.size())));
      frame_numbers.push_back(0);
      frame_due.push_back(0);
      missed.push_back(0);
      lost.push_back(false);
    }
  }

  static physics::PhysicsOptions physics_options(const config::MatchConfig& m) {
    physics::PhysicsOptions p;
    p.step = m.physics_step;
    return p;
  }

  bool lockstep() const { return opt.match.mode == config::ClockMode::kLockstep; }

  // Waits for every robot (and the monitor if asked) to be discovered, publishing the
  // INITIAL game state so robots learn the clock mode. With a start timeout, throws
  // StartTimeout when it passes; else starts anyway after the join timeout.
  void wait_for_participants() {
    const bool strict = opt.start_timeout > 0;
    const double wait_s = strict ? opt.start_timeout : opt.match.join_timeout;
    const auto deadline = Clock::now() + seconds(wait_s);
    auto last_report = Clock::now();
    for (;;) {
      publish_game_state(qs_msg_PHASE_INITIAL);
      size_t connected = 0;
      for (size_t i = 0; i < keys.size(); ++i) connected += bridge.robot_connected(i);
      const bool monitor_ok = !opt.wait_monitor || bridge.truth_readers() > 0;
      if (connected == keys.size() && monitor_ok) break;
      if (Clock::now() > deadline && strict) {
        std::string missing;
        for (size_t i = 0; i < keys.size(); ++i)
          if (!bridge.robot_connected(i))
            missing += (missing.empty() ? "" : "; ") + keys[i].name() + " (" +
                       bridge.robot_missing(i) + ")";
        if (!monitor_ok)
          missing += std::string(missing.empty() ? "" : "; ") + "monitor (no ground-truth reader)";
        char head[96];
        std::snprintf(head, sizeof head, "start timeout: not ready after %.0f s: ", wait_s);
        throw StartTimeout(head + missing);
      }
      if (Clock::now() > deadline) {
        std::cout << "sim: join timeout: " << connected << " of " << keys.size() << " robots connected"
                  << (monitor_ok ? "" : ", no monitor") << "; starting anyway" << std::endl;
        break;
      }
      if (Clock::now() - last_report > 5s) {
        std::cout << "sim: waiting for robots: " << connected << " of " << keys.size() << " connected"
                  << (monitor_ok ? "" : ", waiting for the monitor") << std::endl;
        last_report = Clock::now();
      }
      if (bridge.sleep_or_shutdown(50ms)) return;
    }
    // let the robots' readers settle before tick 0 is published
    bridge.sleep_or_shutdown(200ms);
    start_wall = Clock::now();
    for (size_t i = 0; i < keys.size(); ++i) bridge.reset_command_tick(i, 0);
    referee.request_start();
  }

  // The scene every camera of this tick sees: the ball and every robot on the field.
  void build_scene() {
    scene.has_ball = true;
    scene.ball = physics.ball_state().position;
    scene.robots.clear();
    for (size_t i = 0; i < keys.size(); ++i)
      if (physics.is_enabled(static_cast<int>(i)))
        scene.robots.push_back(scene_robot(physics.link_poses(static_cast<int>(i)), keys[i]));
  }

  void publish_sensors(uint32_t k) {
    // every schedule advances every tick, lost robots' too, so a rejoining robot keeps its turn
    bool any_due = false;
    for (size_t i = 0; i < keys.size(); ++i) any_due |= (frame_due[i] = schedules[i].due(k));
    if (any_due) build_scene();
    const uint64_t sim_ns = static_cast<uint64_t>(std::llround(k * opt.match.tick * 1e9));
    for (size_t i = 0; i < keys.size(); ++i) {
      // a lost robot still gets its body sensors (not its camera): a restarted process
      // answers them, the referee sees its commands again and revives the body
      const int r = static_cast<int>(i);
      qs_msg_BodySensors s;
      std::memset(&s, 0, sizeof s);
      s.robot = dds::to_msg(keys[i]);
      s.tick = k;
      s.sim_ns = sim_ns;
      const physics::RobotSensorData d = physics.robot_sensors(r);
      for (int j = 0; j < model::kLegJoints; ++j) {
        s.joint_angle[j] = static_cast<float>(d.joint_angle[j]);
        s.joint_velocity[j] = static_cast<float>(d.joint_velocity[j]);
      }
      s.head_pan = static_cast<float>(d.head_pan);
      s.head_tilt = static_cast<float>(d.head_tilt);
      for (int a = 0; a < 3; ++a) s.accelerometer[a] = static_cast<float>(d.accelerometer[a]);
      for (int l = 0; l < model::kLegs; ++l) s.paw_contact[l] = d.paw_contact[l];
      s.ball_touch = referee.take_ball_touch(keys[i]);
      if (frame_due[i] && !lost[i]) {
        qs_msg_CameraFrame f;
        std::memset(&f, 0, sizeof f);
        f.robot = s.robot;
        f.frame = ++frame_numbers[i];
        f.tick = k;
        f.capture_ns = sim_ns;
        f.layout = qs_msg_PIXEL_YUYV;
        f.width = static_cast<uint16_t>(opt.match.camera_width);
        f.height = static_cast<uint16_t>(opt.match.camera_height);
        renderer.render(scene, physics.camera_pose(r).isometry(), camera_noise[i], pixels);
        qs_borrow(f.data, pixels.data(), static_cast<uint32_t>(pixels.size()));
        f.wall_ns = wall_ns();
        bridge.publish_frame(i, f);
        s.camera_frame = f.frame;
      }
      s.wall_ns = wall_ns();
      bridge.publish_sensors(i, s);
    }
  }

  void collect_commands(uint32_t k) {
    if (lockstep()) {
      std::vector<bool> need(keys.size());
      for (size_t i = 0; i < keys.size(); ++i) need[i] = !lost[i];
      const auto answered =
          bridge.wait_commands(k, need, Clock::now() + seconds(opt.match.tick_deadline));
      for (size_t i = 0; i < keys.size(); ++i) {
        if (!need[i] || answered[i]) continue;
        ++missed[i];
        // a live process that missed the deadline made the course depend on timing
        if (bridge.command_writer_alive(i) && deadline_misses++ == 0)
          std::cout << "sim: warning: " << keys[i].name() << " missed tick " << k << " while its process is alive (tick_deadline "
                    << opt.match.tick_deadline << " s): this lockstep match no longer follows from its seed alone"
                    << std::endl;
      }
    } else {
      // real time: a robot answers sensors already a tick or two old; older ones are gone
      bridge.poll_commands(k, kRealTimeCommandWindow);
    }
    for (const auto& [i, verdict] : bridge.take_rejections()) {
      ++rejections;
      if (rejections <= 20 || rejections % 1000 == 0)
        pending_events.push_back({qs_msg_EVENT_COMMAND_REJECTED, keys[i],
                                  std::string("command ") + verdict_name(verdict)});
    }
  }

  referee::WorldSnapshot snapshot(uint32_t k) {
    referee::WorldSnapshot w;
    w.tick = k;
    w.time = (k + 1) * opt.match.tick;
    const physics::BallState b = physics.ball_state();
    w.ball_position = b.position;
    w.ball_velocity = b.velocity;
    std::vector<bool> touched(keys.size(), false);
    for (int r : touches_this_tick) touched[static_cast<size_t>(r)] = true;
    const auto now = Clock::now();
    for (size_t i = 0; i < keys.size(); ++i) {
      const physics::TrunkState t = physics.trunk_state(static_cast<int>(i));
      referee::RobotSnapshot r;
      r.robot = keys[i];
      r.trunk_position = t.X_FieldTrunk.position;
      r.yaw = yaw_of(t.X_FieldTrunk.orientation);
      r.fallen = physics.is_fallen(static_cast<int>(i));
      r.touched_ball = touched[i];
      if (lockstep()) {
        // lockstep: the age counts ticks, so no wall-clock reading changes a seeded match
        const int64_t last = bridge.last_command_tick(i);
        const int64_t ticks = last < 0 ? static_cast<int64_t>(k) + 1 : static_cast<int64_t>(k) - last;
        r.command_age_s = static_cast<double>(std::max<int64_t>(ticks, 0)) * opt.match.tick;
      } else {
        const auto last = bridge.last_command_time(i);
        r.command_age_s = bridge.last_command_tick(i) < 0 ? std::chrono::duration<double>(now - start_wall).count()
                                                           : std::chrono::duration<double>(now - last).count();
      }
      w.robots.push_back(r);
    }
    return w;
  }

  void apply(const referee::RefereeActions& a) {
    if (a.ball) physics.set_ball(a.ball->position, Eigen::Vector3d::Zero());
    for (const auto& [key, pose] : a.robot_placements) {
      const int r = physics.find_robot(key);
      // robots are never put down exactly: a seeded placement error of a few mm and degrees
      std::uniform_real_distribution<double> dxy(-0.005, 0.005), dth(-0.02, 0.02);
      const double ex = dxy(placement_rng), ey = dxy(placement_rng), et = dth(placement_rng);
      if (r >= 0) physics.reset_robot(r, {pose.x + ex, pose.y + ey, pose.theta + et});
    }
    for (const auto& key : a.make_limp) {
      const int r = physics.find_robot(key);
      if (r < 0) continue;
      physics.set_limp(r, true);
      lost[static_cast<size_t>(r)] = true;
    }
    for (const auto& key : a.revive) {
      const int r = physics.find_robot(key);
      if (r < 0) continue;
      physics.set_limp(r, false);
      lost[static_cast<size_t>(r)] = false;
    }
    for (const auto& e : a.events) {
      qs_msg_RefereeEvent m;
      std::memset(&m, 0, sizeof m);
      m.seq = ++event_seq;
      m.kind = dds::to_msg(e.kind);
      m.tick = e.tick;
      m.match_time = e.match_time;
      m.team = dds::to_msg(e.team);
      m.has_robot = e.robot.has_value();
      if (e.robot) m.robot = dds::to_msg(*e.robot);
      std::strncpy(m.detail, e.detail.c_str(), sizeof m.detail - 1);
      bridge.publish_event(m);
      if (e.kind != EventKind::kBallTouched)
        std::cout << "sim: t " << e.time << " s: " << event_name(dds::to_msg(e.kind)) << " " << (e.robot ? e.robot->name() : "")
                  << " " << e.detail << std::endl;
    }
  }

  void publish_pending_events(uint32_t k) {
    for (const auto& p : pending_events) {
      qs_msg_RefereeEvent m;
      std::memset(&m, 0, sizeof m);
      m.seq = ++event_seq;
      m.kind = p.kind;
      m.tick = k;
      m.match_time = referee.state().match_time;
      m.team = dds::to_msg(p.robot.team);
      m.has_robot = true;
      m.robot = dds::to_msg(p.robot);
      std::strncpy(m.detail, p.detail.c_str(), sizeof m.detail - 1);
      bridge.publish_event(m);
    }
    pending_events.clear();
  }

  static const char* event_name(qs_msg_RefereeEventKind k) {
    static const char* names[] = {"goal",   "ball touched", "robot fallen", "robot reset",  "robot lost", "robot joined",
                                  "ball reset", "kick-off", "half-time", "match end", "command rejected"};
    return k <= qs_msg_EVENT_COMMAND_REJECTED ? names[k] : "?";
  }

  uint64_t world_hash() const {
    uint64_t h = physics.state_hash();
    h = fnv_mix(h, static_cast<uint64_t>(referee.state().score_red));
    h = fnv_mix(h, static_cast<uint64_t>(referee.state().score_blue));
    return h;
  }

  void publish_game_state(qs_msg_GamePhase phase) {
    const referee::RefereeState& r = referee.state();
    qs_msg_GameState g;
    std::memset(&g, 0, sizeof g);
    g.phase = phase;
    g.clock = lockstep() ? qs_msg_CLOCK_LOCKSTEP : qs_msg_CLOCK_REALTIME;
    g.tick = tick;
    g.match_time = r.match_time;
    g.duration = opt.match.duration;
    g.half = static_cast<uint8_t>(r.half);
    g.score_red = static_cast<uint16_t>(r.score_red);
    g.score_blue = static_cast<uint16_t>(r.score_blue);
    g.kickoff = dds::to_msg(r.kickoff);
    size_t alive = 0;
    for (bool l : lost) alive += !l;
    g.robots_alive = static_cast<uint16_t>(alive);
    g.robots_total = static_cast<uint16_t>(keys.size());
    g.real_time_factor = rtf;
    g.world_hash = world_hash();
    g.seed = opt.match.seed;
    g.event_seq = event_seq;
    bridge.publish_game_state(g);
  }

  void publish_truth(uint32_t k) {
    qs_msg_GroundTruth t;
    std::memset(&t, 0, sizeof t);
    t.tick = k;
    t.match_time = referee.state().match_time;
    t.world_hash = world_hash();
    const physics::BallState b = physics.ball_state();
    t.ball.position = v3(b.position);
    t.ball.orientation = {1, 0, 0, 0};
    t.ball.linear_velocity = v3(b.velocity);
    t.ball.angular_velocity = v3(b.angular_velocity);
    truth_robots.resize(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) {
      const physics::TrunkState s = physics.trunk_state(static_cast<int>(i));
      qs_msg_RobotTruth& r = truth_robots[i];
      r.robot = dds::to_msg(keys[i]);
      r.trunk.position = v3(s.X_FieldTrunk.position);
      r.trunk.orientation = q4(s.X_FieldTrunk.orientation);
      r.trunk.linear_velocity = v3(s.velocity);
      r.trunk.angular_velocity = v3(s.angular_velocity);
      r.fallen = physics.is_fallen(static_cast<int>(i));
      r.lost = lost[i];
    }
    qs_borrow(t.robots, truth_robots.data(), static_cast<uint32_t>(truth_robots.size()));
    bridge.publish_truth(t);
  }

  // Distance each trunk travelled on the carpet; referee placements are not walking.
  void track_walked(bool after_placement = false) {
    walked.resize(keys.size(), 0.0);
    last_xy.resize(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) {
      const Eigen::Vector2d p = physics.trunk_state(static_cast<int>(i)).X_FieldTrunk.position.head<2>();
      if (!after_placement && have_last_xy) walked[i] += (p - last_xy[i]).norm();
      last_xy[i] = p;
    }
    have_last_xy = true;
  }

  SimulationSummary run() {
    SimulationSummary sum;
    std::cout << "sim: " << keys.size() << " robots, " << config::clock_mode_name(opt.match.mode) << ", tick "
              << opt.match.tick * 1000 << " ms (" << steps_per_tick << " physics steps), camera "
              << opt.match.camera_rate << " frames/s, seed " << opt.match.seed << std::endl;
    wait_for_participants();
    const auto t0 = Clock::now();
    auto rtf_mark = t0;
    uint32_t rtf_tick = 0;
    while (!dds::Shutdown::requested()) {
      const uint32_t k = tick;
      const auto tick_start = Clock::now();
      publish_sensors(k);
      const auto sensors_done = Clock::now();
      collect_commands(k);
      const auto commands_done = Clock::now();
      for (size_t i = 0; i < keys.size(); ++i) {
        const ServoTargets& t = bridge.targets(i);
        if (!lost[i]) physics.set_joint_targets(static_cast<int>(i), t.leg.data(), t.head_pan, t.head_tilt);
      }
      touches_this_tick.clear();
      for (int s = 0; s < steps_per_tick; ++s) {
        physics.step();
        for (int r : physics.ball_touches())
          if (std::find(touches_this_tick.begin(), touches_this_tick.end(), r) == touches_this_tick.end())
            touches_this_tick.push_back(r);
      }
      track_walked();
      const referee::RefereeActions actions = referee.step(snapshot(k));
      apply(actions);
      track_walked(/*after_placement=*/true);
      publish_pending_events(k);
      ++tick;
      const bool finished = referee.state().phase == GamePhase::kFinished;
      publish_game_state(dds::to_msg(referee.state().phase));
      publish_truth(k);
      trail_digest = fnv_mix(trail_digest, world_hash());
      if (finished) break;
      // real time: keep pace with the wall clock
      const auto now = Clock::now();
      // the simulator's own work this tick (rendering, physics, referee, publishing), not
      // the wait for the robots' commands
      const double work = std::chrono::duration<double>((sensors_done - tick_start) + (now - commands_done)).count();
      tick_work_us.add(work * 1e6);
      render_us.add(std::chrono::duration<double>(sensors_done - tick_start).count() * 1e6);
      if (!lockstep() && now - t0 > seconds((tick + 1) * opt.match.tick)) ++late_ticks;
      if (now - rtf_mark >= 1s) {
        rtf = (tick - rtf_tick) * opt.match.tick / std::chrono::duration<double>(now - rtf_mark).count();
        rtf_mark = now;
        rtf_tick = tick;
      }
      if (!lockstep()) {
        const auto due = t0 + seconds(tick * opt.match.tick);
        if (due > now && bridge.sleep_or_shutdown(due - now)) break;
      }
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    sum.ticks = tick;
    sum.simulated_s = tick * opt.match.tick;
    sum.wall_s = wall;
    sum.final_hash = world_hash();
    sum.score_red = referee.state().score_red;
    sum.score_blue = referee.state().score_blue;
    rtf = wall > 0 ? sum.simulated_s / wall : 0;
    // the last state is published for a while so every robot and the monitor see the end
    for (int i = 0; i < 5; ++i) {
      publish_game_state(qs_msg_PHASE_FINISHED);
      if (bridge.sleep_or_shutdown(100ms)) break;
    }
    // the recording gets the last tick too: every reliable reader acknowledged every sample
    if (!bridge.flush(3s))
      std::cout << "sim: warning: not every reader acknowledged the last samples within 3 s" << std::endl;
    report(sum);
    return sum;
  }

  void report(const SimulationSummary& s) {
    const physics::PhysicsTiming& t = physics.timing();
    std::printf("sim: finished: %llu ticks, %.1f s simulated in %.1f s wall (%.2fx real time)\n",
                static_cast<unsigned long long>(s.ticks), s.simulated_s, s.wall_s, s.simulated_s / std::max(s.wall_s, 1e-9));
    std::printf("sim: score red %d : %d blue\n", s.score_red, s.score_blue);
    std::printf("sim: work per tick p50 %.0f us, p99 %.0f us, max %.0f us (of it sensors and cameras p50 %.0f us, "
                "p99 %.0f us, max %.0f us)%s\n",
                tick_work_us.quantile(0.5), tick_work_us.quantile(0.99), tick_work_us.max(), render_us.quantile(0.5),
                render_us.quantile(0.99), render_us.max(),
                lockstep() ? "" : (", " + std::to_string(late_ticks) + " ticks more than a tick behind the wall clock").c_str());
    std::printf("sim: physics per step: collision %.1f us, solver %.1f us, other %.1f us\n",
                t.collision_ns / 1e3 / std::max<uint64_t>(t.steps, 1), t.solver_ns / 1e3 / std::max<uint64_t>(t.steps, 1),
                t.other_ns / 1e3 / std::max<uint64_t>(t.steps, 1));
    for (size_t i = 0; i < keys.size(); ++i) {
      const CommandCounters& c = bridge.command_counters(i);
      using ull = unsigned long long;
      std::printf("sim: %s: missed ticks %llu, commands accepted %llu, clamped %llu, rejected %llu (stale %llu, "
                  "future %llu, non-finite %llu, foreign %llu), walked %.2f m%s\n",
                  keys[i].name().c_str(), static_cast<ull>(missed[i]), static_cast<ull>(c.accepted),
                  static_cast<ull>(c.clamped), static_cast<ull>(c.non_finite + c.stale + c.wrong_robot + c.future),
                  static_cast<ull>(c.stale), static_cast<ull>(c.future), static_cast<ull>(c.non_finite),
                  static_cast<ull>(c.wrong_robot), walked[i], lost[i] ? ", lost" : "");
    }
    if (lockstep())
      std::printf("sim: lockstep deadline misses %llu%s\n", static_cast<unsigned long long>(deadline_misses),
                  deadline_misses ? " (the course depended on timing)" : " (the course follows from the seed)");
    std::printf("sim: final world hash 0x%016llx\n", static_cast<unsigned long long>(s.final_hash));
    // one number for the whole per-tick hash trail: equal digests, equal trails
    std::printf("sim: hash trail digest 0x%016llx over %llu ticks\n", static_cast<unsigned long long>(trail_digest),
                static_cast<unsigned long long>(s.ticks));
    std::fflush(stdout);
  }

  struct PendingEvent {
    qs_msg_RefereeEventKind kind;
    RobotKey robot;
    std::string detail;
  };

  SimulationOptions opt;
  model::FieldModel field;
  model::RobotModel robot_model;
  std::vector<RobotKey> keys;
  physics::PhysicsWorld physics;
  referee::Referee referee;
  SimBridge bridge;
  Samples tick_work_us, render_us;  // per tick
  uint64_t late_ticks = 0;          // real time: ticks that ended more than a tick late
  std::vector<CameraSchedule> schedules;  // per robot, staggered
  std::vector<char> frame_due;            // per robot, this tick
  int steps_per_tick;
  render::CameraRenderer renderer;
  std::vector<render::CameraNoise> camera_noise;  // per robot, seeded from the match seed
  render::Scene scene;
  std::vector<uint32_t> frame_numbers;
  std::vector<uint64_t> missed;
  std::vector<bool> lost;
  std::vector<double> walked;          // m, per robot
  std::vector<Eigen::Vector2d> last_xy;
  bool have_last_xy = false;
  std::vector<int> touches_this_tick;
  std::vector<uint8_t> pixels;
  std::vector<qs_msg_RobotTruth> truth_robots;
  std::vector<PendingEvent> pending_events;
  uint64_t rejections = 0;
  uint64_t deadline_misses = 0;  // lockstep: ticks a live robot did not answer in time
  std::mt19937_64 placement_rng{opt.match.seed};
  uint64_t event_seq = 0;
  uint64_t trail_digest = kFnvOffsetBasis;  // mixed with each tick's world hash (replay --trail --digest)
  uint32_t tick = 0;
  double rtf = 0;
  Clock::time_point start_wall = Clock::now();
};

Simulation::Simulation(const SimulationOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Simulation::~Simulation() = default;
SimulationSummary Simulation::run() { return impl_->run(); }

}  // namespace qs::sim
