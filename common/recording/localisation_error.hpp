// How well the robots knew where they were: each robot status's pose estimate (its own
// self-localisation, from its own camera) against the simulator's ground truth for the
// same tick, both read from a recording. Only ticks in play count (kick-off placement
// carries robots: their estimate restarts from the prior there), and a robot lying on its
// side counts too (it is still playing).
//
// Reads:   a recording's qs_robot_status, qs_ground_truth and qs_game_state samples
//          (typed through common/dds/cdr.hpp; undecodable samples are counted, not used).
// Provides: per robot and for all robots: position error (m) median / p90 / p95 / max,
//          heading error (rad) median / p90, the share of statuses that claimed to be
//          localised (pose_sigma >= 0), and of those the share whose error was within
//          2 pose_sigma (whether the claimed uncertainty is honest).
// Frames:  field frame; the body's position is the trunk centre projected on the carpet
//          and its heading the trunk's forward (+x) axis, as the localiser estimates it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/recording/log_reader.hpp"
#include "common/util/robot_id.hpp"

namespace qs::recording {

struct PoseErrorStats {
  std::string robot;     // "red/2", or "all"
  size_t samples = 0;    // statuses in play matched with ground truth of their tick
  size_t localised = 0;  // of them with pose_sigma >= 0
  double median_m = 0, p90_m = 0, p95_m = 0, max_m = 0;  // position error
  double heading_median_rad = 0, heading_p90_rad = 0;
  double within_2sigma = 0;  // 0..1 of the localised ones
  double mean_sigma_m = 0;   // mean claimed pose_sigma of the localised ones
};

struct LocalisationReport {
  std::vector<PoseErrorStats> robots;  // by team, then number
  PoseErrorStats all;
  size_t unmatched = 0;    // statuses whose tick has no ground truth (truth decimated or lost)
  size_t not_playing = 0;  // statuses outside play (kick-off, half time), not counted
  size_t undecodable = 0;  // samples that were no valid instance of their type
};

// One matched pair, for callers that want their own statistics.
struct PoseErrorSample {
  RobotKey robot;
  uint32_t tick = 0;
  double error_m = 0;
  double heading_error_rad = 0;
  double sigma_m = -1;
};

// Reads the recording and matches statuses with ground truth. `skip_after_kickoff_s`
// leaves out the statuses of the first seconds after each kick-off (the estimate
// converging from the prior), in seconds of simulated time.
LocalisationReport localisation_error(const LogReader& log, double skip_after_kickoff_s = 0,
                                      std::vector<PoseErrorSample>* pairs = nullptr);

// Statistics of matched pairs (the part of localisation_error after reading).
PoseErrorStats pose_error_stats(const std::string& name, const std::vector<PoseErrorSample>& pairs);

// A fixed-width table of the report, one line per robot and one for all.
std::string format_localisation_report(const LocalisationReport& r);

}  // namespace qs::recording
