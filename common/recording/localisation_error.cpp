#include "common/recording/localisation_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "common/dds/cdr.hpp"
#include "common/dds/convert.hpp"
#include "common/util/stats.hpp"

namespace qs::recording {

namespace {

struct TruthPose {
  RobotKey robot;
  double x = 0, y = 0, yaw = 0;
};

double yaw_of(const qs_msg_Quaternion& q) {
  return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

double angle_diff(double a, double b) {
  double d = std::fmod(a - b, 2 * std::numbers::pi);
  if (d > std::numbers::pi) d -= 2 * std::numbers::pi;
  if (d < -std::numbers::pi) d += 2 * std::numbers::pi;
  return std::abs(d);
}

struct Status {
  RobotKey robot;
  uint32_t tick = 0;
  double x = 0, y = 0, theta = 0, sigma = -1;
};

}  // namespace

PoseErrorStats pose_error_stats(const std::string& name,
                                const std::vector<PoseErrorSample>& pairs) {
  PoseErrorStats s;
  s.robot = name;
  s.samples = pairs.size();
  std::vector<double> err, head;
  double sigma_sum = 0;
  size_t within = 0;
  for (const auto& p : pairs) {
    err.push_back(p.error_m);
    head.push_back(p.heading_error_rad);
    if (p.sigma_m >= 0) {
      ++s.localised;
      sigma_sum += p.sigma_m;
      within += p.error_m <= 2 * p.sigma_m;
    }
  }
  std::sort(err.begin(), err.end());
  std::sort(head.begin(), head.end());
  s.median_m = quantile(err, 0.5);
  s.p90_m = quantile(err, 0.9);
  s.p95_m = quantile(err, 0.95);
  s.max_m = err.empty() ? 0 : err.back();
  s.heading_median_rad = quantile(head, 0.5);
  s.heading_p90_rad = quantile(head, 0.9);
  if (s.localised) {
    s.within_2sigma = static_cast<double>(within) / static_cast<double>(s.localised);
    s.mean_sigma_m = sigma_sum / static_cast<double>(s.localised);
  }
  return s;
}

LocalisationReport localisation_error(const LogReader& log, double skip_after_kickoff_s,
                                      std::vector<PoseErrorSample>* pairs_out) {
  LocalisationReport report;
  std::map<uint32_t, std::vector<TruthPose>> truth;  // by tick
  std::map<uint32_t, qs_msg_GamePhase> phases;       // game state ticks
  std::map<uint32_t, double> truth_time;             // tick -> match time, for the tick period
  std::vector<Status> statuses;
  std::map<int64_t, std::string> topic_of;
  for (const auto& s : log.streams()) topic_of[s.id] = s.topic;

  dds::Decoded<qs_msg_RobotStatus> status;
  dds::Decoded<qs_msg_GroundTruth> gt;
  dds::Decoded<qs_msg_GameState> game;
  log.for_each_of({topics::kRobotStatus, topics::kGroundTruth, topics::kGameState},
                  [&](const LoggedSample& s) {
                    const std::string& topic = topic_of[s.stream];
                    if (topic == topics::kRobotStatus) {
                      if (!status.decode(s.cdr, s.size)) {
                        ++report.undecodable;
                        return true;
                      }
                      statuses.push_back({dds::from_msg(status->robot), status->tick,
                                          status->pose_estimate.x, status->pose_estimate.y,
                                          status->pose_estimate.theta, status->pose_sigma});
                    } else if (topic == topics::kGroundTruth) {
                      if (!gt.decode(s.cdr, s.size)) {
                        ++report.undecodable;
                        return true;
                      }
                      auto& poses = truth[gt->tick];
                      poses.clear();
                      truth_time[gt->tick] = gt->match_time;
                      for (uint32_t i = 0; i < gt->robots._length; ++i) {
                        const auto& r = gt->robots._buffer[i];
                        poses.push_back({dds::from_msg(r.robot), r.trunk.position.x,
                                         r.trunk.position.y, yaw_of(r.trunk.orientation)});
                      }
                    } else if (topic == topics::kGameState) {
                      if (!game.decode(s.cdr, s.size)) {
                        ++report.undecodable;
                        return true;
                      }
                      phases[game->tick] = game->phase;
                    }
                    return true;
                  });

  // tick period: the common step of match time between consecutive truth ticks
  std::vector<double> steps;
  for (auto it = truth_time.begin(); it != truth_time.end(); ++it) {
    const auto next = std::next(it);
    if (next == truth_time.end()) break;
    const double dt = next->second - it->second;
    if (dt > 0) steps.push_back(dt / static_cast<double>(next->first - it->first));
  }
  std::sort(steps.begin(), steps.end());
  const double tick_s = steps.empty() ? 0.01 : quantile(steps, 0.5);

  // the ticks at which play (re)starts
  std::vector<uint32_t> play_starts;
  bool was_playing = false;
  for (const auto& [tick, phase] : phases) {
    const bool playing = phase == qs_msg_PHASE_PLAYING;
    if (playing && !was_playing) play_starts.push_back(tick);
    was_playing = playing;
  }

  std::map<RobotKey, std::vector<PoseErrorSample>> per_robot;
  std::vector<PoseErrorSample> all;
  for (const auto& st : statuses) {
    // the phase of the status's tick: that of the latest game state at or before it
    auto ph = phases.upper_bound(st.tick);
    if (ph == phases.begin() || std::prev(ph)->second != qs_msg_PHASE_PLAYING) {
      ++report.not_playing;
      continue;
    }
    auto start = std::upper_bound(play_starts.begin(), play_starts.end(), st.tick);
    if (start != play_starts.begin() &&
        static_cast<double>(st.tick - *std::prev(start)) * tick_s < skip_after_kickoff_s) {
      ++report.not_playing;
      continue;
    }
    const auto t = truth.find(st.tick);
    const TruthPose* tp = nullptr;
    if (t != truth.end())
      for (const auto& p : t->second)
        if (p.robot == st.robot) tp = &p;
    if (!tp) {
      ++report.unmatched;
      continue;
    }
    PoseErrorSample e;
    e.robot = st.robot;
    e.tick = st.tick;
    e.error_m = std::hypot(st.x - tp->x, st.y - tp->y);
    e.heading_error_rad = angle_diff(st.theta, tp->yaw);
    e.sigma_m = st.sigma;
    per_robot[st.robot].push_back(e);
    all.push_back(e);
  }
  for (const auto& [key, pairs] : per_robot)
    report.robots.push_back(pose_error_stats(key.name(), pairs));
  report.all = pose_error_stats("all", all);
  if (pairs_out) *pairs_out = std::move(all);
  return report;
}

std::string format_localisation_report(const LocalisationReport& r) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-8s %8s %10s %9s %9s %9s %9s %11s %11s %10s %10s\n", "robot",
                "samples", "localised", "err p50", "err p90", "err p95", "err max", "head p50",
                "head p90", "in 2 sigma", "mean sigma");
  out += line;
  auto row = [&](const PoseErrorStats& s) {
    const double loc =
        s.samples ? 100.0 * static_cast<double>(s.localised) / static_cast<double>(s.samples) : 0;
    std::snprintf(
        line, sizeof line,
        "%-8s %8zu %9.0f%% %8.3fm %8.3fm %8.3fm %8.3fm %8.1fdeg %8.1fdeg %9.0f%% %9.3fm\n",
        s.robot.c_str(), s.samples, loc, s.median_m, s.p90_m, s.p95_m, s.max_m,
        s.heading_median_rad * 180 / std::numbers::pi, s.heading_p90_rad * 180 / std::numbers::pi,
        100 * s.within_2sigma, s.mean_sigma_m);
    out += line;
  };
  for (const auto& s : r.robots) row(s);
  row(r.all);
  std::snprintf(
      line, sizeof line,
      "(statuses in play matched with ground truth of their tick; %zu outside play or just after a "
      "kick-off, %zu without truth, %zu undecodable)\n",
      r.not_playing, r.unmatched, r.undecodable);
  out += line;
  return out;
}

}  // namespace qs::recording
