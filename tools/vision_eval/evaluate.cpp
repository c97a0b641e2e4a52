#include "tools/vision_eval/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/util/stats.hpp"

namespace qs::vision::eval {

using render::Label;

namespace {

// Label pixels inside a box, by what they show.
struct BoxCounts {
  int ball = 0;
  std::array<int, 6> beacon{};  // by beacon id - 1
  std::array<int, 2> goal{};    // yellow, blue
  int uniform = 0;              // either team
};

BoxCounts count_in_box(const LabelledFrame& f, const BoundingBox& b) {
  BoxCounts c;
  const int x0 = std::max(0, b.x0), x1 = std::min(f.width - 1, b.x1);
  const int y0 = std::max(0, b.y0), y1 = std::min(f.height - 1, b.y1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Label l = f.label(x, y);
      if (l == Label::kBall)
        ++c.ball;
      else if (l == Label::kGoalYellow)
        ++c.goal[0];
      else if (l == Label::kGoalBlue)
        ++c.goal[1];
      else if (l == Label::kRobotRed || l == Label::kRobotBlue)
        ++c.uniform;
      else if (render::is_beacon(l)) {
        const int id = render::beacon_id(l);
        if (id >= 1 && id <= 6) ++c.beacon[static_cast<size_t>(id - 1)];
      }
    }
  return c;
}

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

double angle_error_deg(double a, double b) {
  return std::abs(deg(std::remainder(a - b, 2 * std::numbers::pi)));
}

}  // namespace

std::vector<PerceptMatch> match_percepts(const LabelledFrame& f, const VisionPercept& p) {
  std::vector<PerceptMatch> out;
  out.reserve(p.objects.size());
  for (const ObjectPercept& o : p.objects) {
    PerceptMatch m;
    const double need = kMatchShare * o.area;
    if (o.label == ObjectLabel::kEdge) {
      out.push_back(m);
      continue;
    }
    const BoxCounts c = count_in_box(f, o.bbox);
    switch (o.label) {
      case ObjectLabel::kBall:
        if (c.ball > 0 && c.ball >= need) m = {PerceptMatch::kBall, 0, true, &f.truth.ball};
        break;
      case ObjectLabel::kBeacon: {
        const auto best = std::max_element(c.beacon.begin(), c.beacon.end());
        if (*best > 0 && *best >= need) {
          const int id = static_cast<int>(best - c.beacon.begin()) + 1;
          for (size_t i = 0; i < f.truth.beacons.size(); ++i)
            if (f.truth.beacons[i].id == id)
              m = {PerceptMatch::kBeacon, static_cast<int>(i), id == o.beacon_id,
                   &f.truth.beacons[i]};
        }
        break;
      }
      case ObjectLabel::kGoalYellow:
      case ObjectLabel::kGoalBlue: {
        const int g = c.goal[1] > c.goal[0] ? 1 : 0;
        if (c.goal[static_cast<size_t>(g)] > 0 && c.goal[static_cast<size_t>(g)] >= need)
          m = {PerceptMatch::kGoal, g, (o.label == ObjectLabel::kGoalBlue) == (g == 1),
               &f.truth.goals[static_cast<size_t>(g)]};
        break;
      }
      case ObjectLabel::kPlayerRed:
      case ObjectLabel::kPlayerBlue:
        if (c.uniform > 0 && c.uniform >= need) m = {PerceptMatch::kPlayer, 0, true, nullptr};
        break;
      case ObjectLabel::kEdge:
        break;
    }
    out.push_back(m);
  }
  return out;
}

Spread spread_of(std::vector<double> v) {
  Spread s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return quantile(v, q); };
  s.median = at(0.5);
  s.p95 = at(0.95);
  return s;
}

std::string AccuracyReport::add(const LabelledFrame& f, const VisionPercept& p) {
  ++frames_;
  std::string failures;
  auto fail = [&](const std::string& what) { failures += (failures.empty() ? "" : "; ") + what; };
  const std::vector<PerceptMatch> matches = match_percepts(f, p);
  const FrameTruth& t = f.truth;

  // which real objects were found (each counted once)
  bool ball_found = false;
  std::array<bool, 6> beacon_found{};
  std::array<bool, 2> goal_found{};
  for (size_t i = 0; i < p.objects.size(); ++i) {
    const ObjectPercept& o = p.objects[i];
    const PerceptMatch& m = matches[i];
    switch (o.label) {
      case ObjectLabel::kBall: {
        ++ball_detections_;
        if (m.kind != PerceptMatch::kBall) {
          ++false_by_kind_[PerceptMatch::kBall];
          fail("false ball");
          break;
        }
        ++ball_correct_;
        ball_found = true;
        const double az = angle_error_deg(o.azimuth, t.ball.azimuth);
        const double dr = std::abs(o.distance - t.ball.distance) / t.ball.distance;
        ball_all_.azimuth_deg.push_back(az);
        ball_all_.distance_rel.push_back(dr);
        if (t.ball.whole) {
          ball_whole_.azimuth_deg.push_back(az);
          ball_whole_.distance_rel.push_back(dr);
        }
        break;
      }
      case ObjectLabel::kBeacon: {
        ++beacon_percepts_;
        if (m.kind != PerceptMatch::kBeacon) {
          ++false_by_kind_[PerceptMatch::kBeacon];
          fail("false beacon " + std::to_string(o.beacon_id));
          break;
        }
        ++beacon_matched_;
        beacon_found[static_cast<size_t>(m.index)] = true;
        if (!m.identity_ok) {
          fail("beacon " + std::to_string(t.beacons[static_cast<size_t>(m.index)].id) +
               " seen as " + std::to_string(o.beacon_id));
          break;
        }
        ++beacon_id_ok_;
        const double az = angle_error_deg(o.azimuth, m.truth->azimuth);
        const double dr = std::abs(o.distance - m.truth->distance) / m.truth->distance;
        beacon_all_.azimuth_deg.push_back(az);
        beacon_all_.distance_rel.push_back(dr);
        if (m.truth->whole) {
          beacon_whole_.azimuth_deg.push_back(az);
          beacon_whole_.distance_rel.push_back(dr);
        }
        break;
      }
      case ObjectLabel::kGoalYellow:
      case ObjectLabel::kGoalBlue: {
        ++goal_percepts_;
        if (m.kind != PerceptMatch::kGoal) {
          ++false_by_kind_[PerceptMatch::kGoal];
          fail(std::string("false ") + label_name(o.label));
          break;
        }
        ++goal_matched_;
        goal_found[static_cast<size_t>(m.index)] = true;
        if (!m.identity_ok) {
          fail(std::string("wrong goal ") + label_name(o.label));
          break;
        }
        ++goal_id_ok_;
        goal_.azimuth_deg.push_back(angle_error_deg(o.azimuth, m.truth->azimuth));
        goal_.distance_rel.push_back(std::abs(o.distance - m.truth->distance) / m.truth->distance);
        goal_azimuth_visible_deg_.push_back(angle_error_deg(o.azimuth, m.truth->visible_azimuth));
        break;
      }
      case ObjectLabel::kPlayerRed:
      case ObjectLabel::kPlayerBlue:
        ++player_percepts_;
        if (m.kind != PerceptMatch::kPlayer) {
          ++false_by_kind_[PerceptMatch::kPlayer];
          fail(std::string("false ") + label_name(o.label));
        }
        break;
      case ObjectLabel::kEdge:
        break;
    }
  }

  // ball recall and precision by visible pixels
  const int v = t.ball.present ? t.ball.visible_px : 0;
  const int detections = static_cast<int>(
      std::count_if(p.objects.begin(), p.objects.end(),
                    [](const ObjectPercept& o) { return o.label == ObjectLabel::kBall; }));
  if (v == 0) {
    ++ball_invisible_frames_;
    ball_invisible_detections_ += detections;
  } else {
    size_t b = 0;
    while (b + 1 < kBallBins.size() && v >= kBallBins[b + 1]) ++b;
    ++ball_bins_[b].frames;
    ball_bins_[b].detections += detections;
    ball_bins_[b].correct += ball_found ? 1 : 0;
    if (!ball_found && v >= 20) fail("missed ball of " + std::to_string(v) + " px");
  }
  for (size_t i = 0; i < t.beacons.size(); ++i)
    if (t.beacons[i].whole && t.beacons[i].top_px >= 20 && t.beacons[i].bottom_px >= 20) {
      ++beacons_whole_;
      beacons_whole_found_ += beacon_found[i] ? 1 : 0;
    }
  for (size_t g = 0; g < 2; ++g)
    if (t.goals[g].visible_px >= 100) {
      ++goals_big_;
      goals_big_found_ += goal_found[g] ? 1 : 0;
    }
  return failures;
}

double AccuracyReport::ball_recall(int min_px) const {
  int n = 0, found = 0;
  for (size_t b = 0; b < kBallBins.size(); ++b)
    if (kBallBins[b] >= min_px) {
      n += ball_bins_[b].frames;
      found += ball_bins_[b].correct;
    }
  return n ? static_cast<double>(found) / n : 0.0;
}

double AccuracyReport::ball_precision() const {
  return ball_detections_ ? static_cast<double>(ball_correct_) / ball_detections_ : 1.0;
}
Spread AccuracyReport::ball_azimuth_deg(bool whole) const {
  return spread_of(whole ? ball_whole_.azimuth_deg : ball_all_.azimuth_deg);
}
Spread AccuracyReport::ball_distance_rel(bool whole) const {
  return spread_of(whole ? ball_whole_.distance_rel : ball_all_.distance_rel);
}
Spread AccuracyReport::beacon_azimuth_deg(bool whole) const {
  return spread_of(whole ? beacon_whole_.azimuth_deg : beacon_all_.azimuth_deg);
}
Spread AccuracyReport::beacon_distance_rel(bool whole) const {
  return spread_of(whole ? beacon_whole_.distance_rel : beacon_all_.distance_rel);
}
Spread AccuracyReport::goal_azimuth_deg(bool visible_part) const {
  return spread_of(visible_part ? goal_azimuth_visible_deg_ : goal_.azimuth_deg);
}
Spread AccuracyReport::goal_distance_rel() const { return spread_of(goal_.distance_rel); }
double AccuracyReport::beacon_identity() const {
  return beacon_matched_ ? static_cast<double>(beacon_id_ok_) / beacon_matched_ : 1.0;
}
double AccuracyReport::goal_identity() const {
  return goal_matched_ ? static_cast<double>(goal_id_ok_) / goal_matched_ : 1.0;
}
double AccuracyReport::false_objects_per_frame() const {
  int n = 0;
  for (int k : false_by_kind_) n += k;
  return frames_ ? static_cast<double>(n) / frames_ : 0.0;
}

void AccuracyReport::print(std::FILE* out, const std::string& title) const {
  auto pct = [](int a, int b) { return b ? 100.0 * a / b : 0.0; };
  std::fprintf(out, "\n### %s: %d frames\n\n", title.c_str(), frames_);
  std::fprintf(out, "Ball by visible pixels:\n\n");
  std::fprintf(out,
               "| visible px | frames | ball percepts | correct | recall %% | precision %% |\n");
  std::fprintf(out, "|---|---:|---:|---:|---:|---:|\n");
  std::fprintf(out, "| 0 (absent or hidden) | %d | %d | - | - | - |\n", ball_invisible_frames_,
               ball_invisible_detections_);
  for (size_t b = 0; b + 1 < kBallBins.size(); ++b) {
    const BallBin& k = ball_bins_[b];
    const std::string range = b + 2 < kBallBins.size() ? std::to_string(kBallBins[b]) + "-" +
                                                             std::to_string(kBallBins[b + 1] - 1)
                                                       : ">= " + std::to_string(kBallBins[b]);
    char precision[16] = "-";
    if (k.detections)
      std::snprintf(precision, sizeof precision, "%.1f", pct(k.correct, k.detections));
    std::fprintf(out, "| %s | %d | %d | %d | %.1f | %s |\n", range.c_str(), k.frames, k.detections,
                 k.correct, pct(k.correct, k.frames), precision);
  }
  std::fprintf(out,
               "\nBall recall at >= 20 visible px: %.1f %%; precision (all frames): %.2f %% "
               "(%d of %d ball percepts show the ball)\n\n",
               100 * ball_recall(20), 100 * ball_precision(), ball_correct_, ball_detections_);

  std::fprintf(out,
               "| object | subset | n | azimuth err median deg | p95 deg | distance err median %% "
               "| p95 %% |\n");
  std::fprintf(out, "|---|---|---:|---:|---:|---:|---:|\n");
  auto row = [&](const char* what, const char* subset, const Spread& a, const Spread& d) {
    std::fprintf(out, "| %s | %s | %zu | %.2f | %.2f | %.1f | %.1f |\n", what, subset, a.n,
                 a.median, a.p95, 100 * d.median, 100 * d.p95);
  };
  row("ball", "all found", ball_azimuth_deg(false), ball_distance_rel(false));
  row("ball", "whole", ball_azimuth_deg(true), ball_distance_rel(true));
  row("beacon", "all found, right id", beacon_azimuth_deg(false), beacon_distance_rel(false));
  row("beacon", "whole", beacon_azimuth_deg(true), beacon_distance_rel(true));
  row("goal", "vs mouth centre", goal_azimuth_deg(false), goal_distance_rel());
  const Spread gv = goal_azimuth_deg(true);
  std::fprintf(out, "| goal | azimuth vs visible part | %zu | %.2f | %.2f | - | - |\n", gv.n,
               gv.median, gv.p95);

  std::fprintf(out, "\n| identity and detection | value |\n|---|---:|\n");
  std::fprintf(out, "| beacon percepts (matched to a beacon) | %d (%d) |\n", beacon_percepts_,
               beacon_matched_);
  std::fprintf(out, "| beacon identity accuracy | %.1f %% |\n", 100 * beacon_identity());
  std::fprintf(out, "| beacon recall (whole, both bands >= 20 px) | %.1f %% of %d |\n",
               pct(beacons_whole_found_, beacons_whole_), beacons_whole_);
  std::fprintf(out, "| goal percepts (matched to a goal) | %d (%d) |\n", goal_percepts_,
               goal_matched_);
  std::fprintf(out, "| goal identity accuracy | %.1f %% |\n", 100 * goal_identity());
  std::fprintf(out, "| goal recall (>= 100 visible px) | %.1f %% of %d |\n",
               pct(goals_big_found_, goals_big_), goals_big_);
  std::fprintf(
      out,
      "| false objects per frame (ball / beacon / goal / player) | %.3f (%d / %d / %d / %d) |\n",
      false_objects_per_frame(), false_by_kind_[PerceptMatch::kBall],
      false_by_kind_[PerceptMatch::kBeacon], false_by_kind_[PerceptMatch::kGoal],
      false_by_kind_[PerceptMatch::kPlayer]);
}

namespace {
nlohmann::json spread_json(const Spread& s) {
  return {{"n", s.n}, {"median", s.median}, {"p95", s.p95}};
}
}  // namespace

nlohmann::json AccuracyReport::to_json() const {
  nlohmann::json bins = nlohmann::json::array();
  bins.push_back({{"min_px", 0},
                  {"max_px", 0},
                  {"frames", ball_invisible_frames_},
                  {"ball_percepts", ball_invisible_detections_}});
  for (size_t b = 0; b + 1 < kBallBins.size(); ++b) {
    const BallBin& k = ball_bins_[b];
    bins.push_back({{"min_px", kBallBins[b]},
                    {"max_px", b + 2 < kBallBins.size() ? nlohmann::json(kBallBins[b + 1] - 1)
                                                        : nlohmann::json(nullptr)},
                    {"frames", k.frames},
                    {"ball_percepts", k.detections},
                    {"correct", k.correct}});
  }
  const auto errors = [](const Spread& azimuth, const Spread& distance) {
    return nlohmann::json{{"azimuth_deg", spread_json(azimuth)},
                          {"distance_rel", spread_json(distance)}};
  };
  return {
      {"frames", frames_},
      {"ball_bins", bins},
      {"ball_recall_20px", ball_recall(20)},
      {"ball_precision", ball_precision()},
      {"ball_all", errors(ball_azimuth_deg(false), ball_distance_rel(false))},
      {"ball_whole", errors(ball_azimuth_deg(true), ball_distance_rel(true))},
      {"beacon_all", errors(beacon_azimuth_deg(false), beacon_distance_rel(false))},
      {"beacon_whole", errors(beacon_azimuth_deg(true), beacon_distance_rel(true))},
      {"goal", errors(goal_azimuth_deg(false), goal_distance_rel())},
      {"goal_azimuth_visible_deg", spread_json(goal_azimuth_deg(true))},
      {"beacon_percepts", beacon_percepts_},
      {"beacon_matched", beacon_matched_},
      {"beacon_identity", beacon_identity()},
      {"beacon_recall_whole", beacons_whole_ ? 1.0 * beacons_whole_found_ / beacons_whole_ : 0.0},
      {"goal_percepts", goal_percepts_},
      {"goal_matched", goal_matched_},
      {"goal_identity", goal_identity()},
      {"goal_recall_100px", goals_big_ ? 1.0 * goals_big_found_ / goals_big_ : 0.0},
      {"false_objects_per_frame", false_objects_per_frame()},
      {"false_objects",
       {{"ball", false_by_kind_[PerceptMatch::kBall]},
        {"beacon", false_by_kind_[PerceptMatch::kBeacon]},
        {"goal", false_by_kind_[PerceptMatch::kGoal]},
        {"player", false_by_kind_[PerceptMatch::kPlayer]}}}};
}

}  // namespace qs::vision::eval
