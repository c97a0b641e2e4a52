// The stateful crawl generator: paw targets every tick, gait transitions at the
// shared-foothold instants, odometry.
//
// Reads: the wanted gait (GaitSpec, any time), the tick length dt (s).
// Uses from the previous tick: every paw's position. A support paw keeps its ground point
// (it moves through the trunk frame with the nominal body motion); the paw in the air flies
// from where it lifted to the current gait's touchdown foothold.
// Provides: paw-centre targets (trunk frame, m) including the body's lateral sway, which
// paws are in the air, the phase, the current gait, the pending transition and the delays
// it waited, the nominal body motion since the last read (odometry).
//
// Transitions (all at quarter-cycle instants, when one paw lands as another lifts):
//   forward <-> turn right (any radius) at T/4, forward <-> turn left at 3T/4: all four
//   footholds are shared there; forward <-> backward at 0 and T/2; straight <-> rotation at
//   T/4 or 3T/4; turn <-> rotation at the turn's instant; rotation cw <-> ccw at once
//   (the phase runs on mirrored); speed, radius or rate changes at the gait's own instants.
//   Turn left <-> turn right and backward <-> turns pass through the forward gait.
//   Stop: the body halts at the next class-1 instant (0 or T/2) and the paws step in place
//   onto the stand footholds during one cycle; the stand follows at the class-1 instant.
//   From the stand any gait starts at once at phase 0.
// A direct switch therefore waits less than one cycle; a change through the forward gait
// less than one and a half.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "services/robot/locomotion/gait_limits.hpp"
#include "services/robot/locomotion/gait_pattern.hpp"

namespace qs::locomotion {

struct GaitSwitch {
  double time = 0.0;   // s, generator time of the switch
  double phase = 0.0;  // phase at the switch (after any phase mirroring)
  GaitSpec from;
  GaitSpec to;
};

class GaitGenerator {
 public:
  // With kinematics, requests are also slowed to the joints' speed limits.
  GaitGenerator(const GaitGeometry& geometry, const GaitParameters& params,
                const LegKinematics* kinematics = nullptr);

  // Queues the gait, made feasible by normalise_spec(); it starts at once from the stand,
  // otherwise at the next allowed instant. quick_stand: a stop (the stand) whose halt leaves
  // every paw within quick_stand_within of its stand foothold stands there at once, without
  // the cycle of stepping in place (a stop for a kick); else it steps in place first.
  void request(const GaitSpec& spec, bool quick_stand = false);
  // Advances by dt seconds (dt > 0).
  void step(double dt);
  // Drops the gait: all paws at the stand footholds, stand requested (after a fall or a
  // scripted motion that ended in the stand).
  void reset_to_stand();

  // The request as request() would queue it (normalise_spec, with this generator's
  // JointSpeedLimits).
  GaitSpec normalise(const GaitSpec& spec) const;

  const std::array<Eigen::Vector3d, model::kLegs>& paws() const { return paws_; }
  bool in_swing(int leg) const { return legs_[leg].swing; }
  double phase() const { return phase_; }
  double time() const { return time_; }
  const GaitPattern& pattern() const { return current_; }
  const GaitSpec& requested() const { return desired_; }
  bool pending() const { return !(current_.spec() == desired_); }
  double pending_wait() const { return pending() ? time_ - request_time_ : 0.0; }
  double last_switch_delay() const { return last_switch_delay_; }
  double last_transition_delay() const { return last_transition_delay_; }
  int transitions() const { return transitions_; }
  // stops that stood at once on the footholds of a halted creep (quick_stand_within)
  int quick_stands() const { return quick_stands_; }
  const std::vector<GaitSwitch>& switches() const { return switches_; }  // the latest 64
  double sway_amplitude() const { return sway_amplitude_; }              // m, signed, in effect now
  double sway_offset() const;  // m, body's lateral offset now
  // Nominal motion of the trunk frame since the last take, in the frame at that take.
  const Eigen::Isometry2d& odometry() const { return odometry_; }
  Eigen::Isometry2d take_odometry();

 private:
  struct LegState {
    Eigen::Vector2d pos = Eigen::Vector2d::Zero();   // m, unswayed trunk frame
    Eigen::Vector2d from = Eigen::Vector2d::Zero();  // where the current swing (re)started
    double from_progress = 0.0;                      // swing progress at that start
    double z = 0.0;
    bool swing = false;
  };
  struct Route {
    GaitSpec next;
    unsigned quarters = 0;  // bit k: the switch may happen at phase k / 4
  };

  void advance(double dt, double phase_end);
  void on_quarter(int quarter);
  Route route(const GaitSpec& cur, const GaitSpec& want) const;
  void switch_to(const GaitSpec& next);
  bool paws_near_stand(double within) const;
  void remap_legs(double new_phase);
  void begin_swings(int quarter);
  void update_paws();

  GaitGeometry geometry_;
  GaitParameters params_;
  const LegKinematics* kinematics_;
  mutable JointSpeedLimits limits_;  // the joints' limits found so far (normalise())
  GaitSpec last_raw_;                // the last request as asked (normalising is not free)
  GaitPattern current_;
  GaitSpec desired_;
  double phase_ = 0.0;
  double time_ = 0.0;
  std::array<LegState, model::kLegs> legs_;
  std::array<Eigen::Vector3d, model::kLegs> paws_;
  double sway_amplitude_ = 0.0;
  int still_quarters_ = 0;  // quarter instants passed while stepping in place
  double request_time_ = 0.0;
  bool switched_since_request_ = true;
  double last_switch_delay_ = 0.0;
  double last_transition_delay_ = 0.0;
  int transitions_ = 0;
  int quick_stands_ = 0;
  bool quick_stand_ = false;  // the latest request allows a quick stand
  std::vector<GaitSwitch> switches_;
  Eigen::Isometry2d odometry_ = Eigen::Isometry2d::Identity();
};

}  // namespace qs::locomotion
