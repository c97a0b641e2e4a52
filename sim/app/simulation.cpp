#include "sim/app/simulation.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "common/util/stats.hpp"
#include "sim/bridge/sim_bridge.hpp"
#include "sim/core/sim_world.hpp"

namespace qs::sim {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

constexpr uint32_t kRealTimeCommandWindow = 25;  // ticks a real-time command may lag the simulator

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

const char* event_name(EventKind k) {
  static const char* names[] = {"goal",       "ball touched", "robot fallen",    "robot reset",
                                "robot lost", "robot joined", "ball reset",      "kick-off",
                                "half-time",  "match end",    "command rejected"};
  return k <= EventKind::kCommandRejected ? names[static_cast<int>(k)] : "?";
}

std::string hex64(uint64_t v) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(v));
  return text;
}

}  // namespace

struct Simulation::Impl {
  explicit Impl(const SimulationOptions& o)
      : opt(o),
        field(model::load_field_model(o.match.field)),
        robot_model(model::load_robot_model(o.match.robot_model)),
        keys(o.match.robots()),
        world(o.match, o.match.referee_rules(), field, robot_model),
        // the frames a monitor keeping monitor.camera_every records go to it alone
        bridge(o.domain, robot_model, keys, o.match.mode == config::ClockMode::kLockstep,
               o.match.camera_every) {}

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
      bridge.publish_game_state(world.game(), GamePhase::kInitial, rtf);
      size_t connected = 0;
      for (size_t i = 0; i < keys.size(); ++i) connected += bridge.robot_connected(i);
      const bool monitor_ok = !opt.wait_monitor || bridge.monitor_matched();
      if (connected == keys.size() && monitor_ok) break;
      if (Clock::now() > deadline && strict)
        throw StartTimeout(missing_participants(wait_s, monitor_ok));
      if (Clock::now() > deadline) {
        spdlog::warn("sim: join timeout: {} of {} robots connected{}; starting anyway", connected,
                     keys.size(), monitor_ok ? "" : ", no monitor");
        break;
      }
      if (Clock::now() - last_report > 5s) {
        spdlog::info("sim: waiting for robots: {} of {} connected{}", connected, keys.size(),
                     monitor_ok ? "" : ", waiting for the monitor");
        last_report = Clock::now();
      }
      if (bridge.sleep_or_shutdown(50ms)) return;
    }
    spdlog::debug("sim: every robot{} matched; tick 0 in 200 ms",
                  opt.wait_monitor ? " and the monitor" : "");
    // let the robots' readers settle before tick 0 is published
    bridge.sleep_or_shutdown(200ms);
    start_wall = Clock::now();
    for (size_t i = 0; i < keys.size(); ++i) bridge.reset_command_tick(i, 0);
    world.request_start();
  }

  std::string missing_participants(double wait_s, bool monitor_ok) const {
    std::string missing;
    for (size_t i = 0; i < keys.size(); ++i)
      if (!bridge.robot_connected(i))
        missing +=
            (missing.empty() ? "" : "; ") + keys[i].name() + " (" + bridge.robot_missing(i) + ")";
    if (!monitor_ok)
      missing += std::string(missing.empty() ? "" : "; ") + "monitor (no ground-truth reader)";
    char head[96];
    std::snprintf(head, sizeof head, "start timeout: not ready after %.0f s: ", wait_s);
    return head + missing;
  }

  void publish_sensors() {
    // the body sensors first: the robots without a frame this tick act while it renders
    const auto t0 = Clock::now();
    const Sensing& s = world.sense_body();
    const auto sensed = Clock::now();
    for (size_t i = 0; i < keys.size(); ++i) bridge.publish_body(i, s);
    const auto body_sent = Clock::now();
    world.render_due();
    const auto rendered = Clock::now();
    for (size_t i = 0; i < keys.size(); ++i) bridge.publish_frame(i, s, world.robots()[i].pixels);
    render_us.add(us_between(t0, sensed) + us_between(body_sent, rendered));
    sensor_writes_us.add(us_between(sensed, body_sent) + us_between(rendered, Clock::now()));
  }

  static double us_between(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count() * 1e6;
  }

  void collect_commands(uint32_t k) {
    if (lockstep()) {
      std::vector<bool> need(keys.size());
      for (size_t i = 0; i < keys.size(); ++i) need[i] = !world.robots()[i].lost;
      const auto answered =
          bridge.wait_commands(k, need, Clock::now() + seconds(opt.match.tick_deadline));
      for (size_t i = 0; i < keys.size(); ++i) {
        if (!need[i] || answered[i]) continue;
        // a live process that missed the deadline made the course depend on timing
        if (bridge.command_writer_alive(i) && deadline_misses++ == 0)
          spdlog::warn(
              "sim: warning: {} missed tick {} while its process is alive (tick_deadline {:g} s): "
              "this lockstep match no longer follows from its seed alone",
              keys[i].name(), k, opt.match.tick_deadline);
      }
    } else {
      // real time: a robot answers sensors already a tick or two old; older ones are gone
      bridge.poll_commands(k, kRealTimeCommandWindow);
    }
    for (const auto& [i, verdict] : bridge.take_rejections()) {
      ++rejections;
      if (rejections <= 20 || rejections % 1000 == 0) {
        referee::RefereeEvent e;
        e.kind = EventKind::kCommandRejected;
        e.tick = k;
        e.team = keys[i].team;
        e.robot = keys[i];
        e.detail = std::string("command ") + verdict_name(verdict);
        rejected_events.push_back(e);
      }
    }
  }

  // What the core needs of the commands: the targets and how old the last one is.
  TickInputs inputs() const {
    TickInputs in;
    const auto now = Clock::now();
    for (size_t i = 0; i < keys.size(); ++i) {
      RobotInput r;
      r.targets = bridge.targets(i);
      r.last_command_tick = bridge.last_command_tick(i);
      if (!lockstep())
        r.wall_command_age_s =
            std::chrono::duration<double>(
                now - (r.last_command_tick < 0 ? start_wall : bridge.last_command_time(i)))
                .count();
      in.robots.push_back(r);
    }
    return in;
  }

  // The tick's referee events, then the commands rejected in it, the game state of the
  // next tick and the ground truth of this one.
  void publish_outputs(const TickOutputs& out) {
    for (const auto& e : out.events) {
      bridge.publish_event(e);
      if (e.kind != EventKind::kBallTouched)
        spdlog::info("sim: t {:g} s: {} {} {}", e.time, event_name(e.kind),
                     e.robot ? e.robot->name() : "", e.detail);
    }
    for (auto& e : rejected_events) {
      e.match_time = out.truth.match_time;
      bridge.publish_event(e);
    }
    rejected_events.clear();
    const GameView g = world.game();
    bridge.publish_game_state(g, g.phase, rtf);
    bridge.publish_truth(out.truth);
  }

  // One tick: sensors out, commands in, the core's step, its results out. True when the
  // match is over.
  bool run_tick() {
    const uint32_t k = world.tick();
    const auto tick_start = Clock::now();
    publish_sensors();
    const auto sensors_done = Clock::now();
    collect_commands(k);
    const auto commands_done = Clock::now();
    const TickOutputs out = world.step(inputs());
    const auto stepped = Clock::now();
    publish_outputs(out);
    if (out.finished) return true;
    // the simulator's own work this tick (rendering, physics, referee, publishing), not
    // the wait for the robots' commands
    const auto now = Clock::now();
    wait_us.add(us_between(sensors_done, commands_done));
    step_us.add(us_between(commands_done, stepped));
    output_writes_us.add(us_between(stepped, now));
    tick_work_us.add(us_between(tick_start, sensors_done) + us_between(commands_done, now));
    return false;
  }

  SimulationSummary run() {
    spdlog::info(
        "sim: {} robots, {}, tick {:g} ms ({} physics steps), camera {:g} frames/s, seed {}",
        keys.size(), config::clock_mode_name(opt.match.mode), opt.match.tick * 1000,
        world.steps_per_tick(), opt.match.camera_rate, opt.match.seed);
    wait_for_participants();
    const auto t0 = Clock::now();
    auto rtf_mark = t0;
    uint32_t rtf_tick = 0;
    while (!dds::Shutdown::requested()) {
      if (run_tick()) break;
      // real time: keep pace with the wall clock
      const auto now = Clock::now();
      const uint32_t tick = world.tick();
      if (!lockstep() && now - t0 > seconds((tick + 1) * opt.match.tick)) ++late_ticks;
      if (now - rtf_mark >= 1s) {
        rtf = (tick - rtf_tick) * opt.match.tick /
              std::chrono::duration<double>(now - rtf_mark).count();
        rtf_mark = now;
        rtf_tick = tick;
      }
      if (!lockstep()) {
        const auto due = t0 + seconds(tick * opt.match.tick);
        if (due > now && bridge.sleep_or_shutdown(due - now)) break;
      }
    }
    const SimulationSummary sum = summary(std::chrono::duration<double>(Clock::now() - t0).count());
    rtf = sum.real_time_factor;
    // the last state is published for a while so every robot and the monitor see the end
    for (int i = 0; i < 5; ++i) {
      bridge.publish_game_state(world.game(), GamePhase::kFinished, rtf);
      if (bridge.sleep_or_shutdown(100ms)) break;
    }
    // the recording gets the last tick too: every reliable reader acknowledged every sample
    if (!bridge.flush(3s))
      spdlog::warn("sim: warning: not every reader acknowledged the last samples within 3 s");
    report(sum);
    return sum;
  }

  SimulationSummary summary(double wall) const {
    SimulationSummary s;
    s.ticks = world.tick();
    s.simulated_s = world.tick() * opt.match.tick;
    s.wall_s = wall;
    s.real_time_factor = wall > 0 ? s.simulated_s / wall : 0;
    s.final_hash = world.world_hash();
    s.trail_digest = world.trail_digest();
    s.score_red = world.referee_state().score_red;
    s.score_blue = world.referee_state().score_blue;
    s.deadline_misses = deadline_misses;
    for (size_t i = 0; i < keys.size(); ++i)
      s.robots.push_back({keys[i], bridge.missed_ticks(i), bridge.command_counters(i),
                          world.robots()[i].walked_m, world.robots()[i].lost});
    const std::pair<const char*, const Samples*> stages[] = {{"render", &render_us},
                                                             {"sensor_writes", &sensor_writes_us},
                                                             {"wait_commands", &wait_us},
                                                             {"step", &step_us},
                                                             {"output_writes", &output_writes_us}};
    for (const auto& [name, v] : stages)
      s.stages.push_back({name, v->quantile(0.5), v->quantile(0.99), v->mean()});
    const physics::PhysicsTiming& t = world.physics().timing();
    const double steps = static_cast<double>(std::max<uint64_t>(t.steps, 1));
    s.physics_collision_us = t.collision_ns / 1e3 / steps;
    s.physics_solver_us = t.solver_ns / 1e3 / steps;
    s.physics_other_us = t.other_ns / 1e3 / steps;
    s.physics_steps_per_tick = world.steps_per_tick();
    return s;
  }

  void report(const SimulationSummary& s) const {
    const physics::PhysicsTiming& t = world.physics().timing();
    std::printf("sim: finished: %llu ticks, %.1f s simulated in %.1f s wall (%.2fx real time)\n",
                static_cast<unsigned long long>(s.ticks), s.simulated_s, s.wall_s,
                s.simulated_s / std::max(s.wall_s, 1e-9));
    std::printf("sim: score red %d : %d blue\n", s.score_red, s.score_blue);
    std::printf(
        "sim: work per tick p50 %.0f us, p99 %.0f us, max %.0f us (of it sensors and cameras p50 "
        "%.0f us, "
        "p99 %.0f us, max %.0f us)%s\n",
        tick_work_us.quantile(0.5), tick_work_us.quantile(0.99), tick_work_us.max(),
        render_us.quantile(0.5), render_us.quantile(0.99), render_us.max(),
        lockstep()
            ? ""
            : (", " + std::to_string(late_ticks) + " ticks more than a tick behind the wall clock")
                  .c_str());
    std::printf("sim: physics per step: collision %.1f us, solver %.1f us, other %.1f us\n",
                t.collision_ns / 1e3 / std::max<uint64_t>(t.steps, 1),
                t.solver_ns / 1e3 / std::max<uint64_t>(t.steps, 1),
                t.other_ns / 1e3 / std::max<uint64_t>(t.steps, 1));
    for (const RobotRunSummary& r : s.robots) {
      const CommandCounters& c = r.commands;
      using ull = unsigned long long;
      std::printf(
          "sim: %s: missed ticks %llu, commands accepted %llu, clamped %llu, rejected %llu (stale "
          "%llu, "
          "future %llu, non-finite %llu, foreign %llu), walked %.2f m%s\n",
          r.robot.name().c_str(), static_cast<ull>(r.missed_ticks), static_cast<ull>(c.accepted),
          static_cast<ull>(c.clamped),
          static_cast<ull>(c.non_finite + c.stale + c.wrong_robot + c.future),
          static_cast<ull>(c.stale), static_cast<ull>(c.future), static_cast<ull>(c.non_finite),
          static_cast<ull>(c.wrong_robot), r.walked_m, r.lost ? ", lost" : "");
    }
    if (lockstep())
      std::printf("sim: lockstep deadline misses %llu%s\n",
                  static_cast<unsigned long long>(deadline_misses),
                  deadline_misses ? " (the course depended on timing)"
                                  : " (the course follows from the seed)");
    std::printf("sim: final world hash %s\n", hex64(s.final_hash).c_str());
    // one number for the whole per-tick hash trail: equal digests, equal trails
    std::printf("sim: hash trail digest %s over %llu ticks\n", hex64(s.trail_digest).c_str(),
                static_cast<unsigned long long>(s.ticks));
    std::fflush(stdout);
  }

  SimulationOptions opt;
  model::FieldModel field;
  model::RobotModel robot_model;
  std::vector<RobotKey> keys;
  SimWorld world;
  SimBridge bridge;
  Samples tick_work_us, render_us, sensor_writes_us, wait_us, step_us,
      output_writes_us;     // per tick
  uint64_t late_ticks = 0;  // real time: ticks that ended more than a tick late
  std::vector<referee::RefereeEvent> rejected_events;  // this tick's, published after the referee's
  uint64_t rejections = 0;
  uint64_t deadline_misses = 0;  // lockstep: ticks a live robot did not answer in time
  double rtf = 0;
  Clock::time_point start_wall = Clock::now();
};

nlohmann::json summary_json(const SimulationSummary& s, int exit_code) {
  nlohmann::json robots = nlohmann::json::array(), lost = nlohmann::json::array();
  nlohmann::json stages = nlohmann::json::object();
  for (const StageCost& c : s.stages)
    stages[c.name] = {{"p50", c.p50_us}, {"p99", c.p99_us}, {"mean", c.mean_us}};
  for (const RobotRunSummary& r : s.robots) {
    const CommandCounters& c = r.commands;
    robots.push_back({{"robot", r.robot.name()},
                      {"missed_ticks", r.missed_ticks},
                      {"accepted", c.accepted},
                      {"clamped", c.clamped},
                      {"rejected",
                       {{"stale", c.stale},
                        {"future", c.future},
                        {"non_finite", c.non_finite},
                        {"foreign", c.wrong_robot}}},
                      {"walked_m", r.walked_m},
                      {"lost", r.lost}});
    if (r.lost) lost.push_back(r.robot.name());
  }
  return {{"program", "quadsoccer-sim"},
          {"exit_code", exit_code},
          {"ticks", s.ticks},
          {"simulated_s", s.simulated_s},
          {"wall_s", s.wall_s},
          {"real_time_factor", s.real_time_factor},
          {"hash_trail_digest", hex64(s.trail_digest)},
          {"final_world_hash", hex64(s.final_hash)},
          {"score", {{"red", s.score_red}, {"blue", s.score_blue}}},
          {"lockstep_deadline_misses", s.deadline_misses},
          {"robots_lost", lost},
          {"robots", robots},
          {"stages_us_per_tick", stages},
          {"physics_us_per_step",
           {{"collision", s.physics_collision_us},
            {"solver", s.physics_solver_us},
            {"other", s.physics_other_us},
            {"steps_per_tick", s.physics_steps_per_tick}}}};
}

Simulation::Simulation(const SimulationOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Simulation::~Simulation() = default;
SimulationSummary Simulation::run() { return impl_->run(); }

}  // namespace qs::sim
