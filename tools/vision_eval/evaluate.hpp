// The vision's percepts of a labelled frame against its ground truth (dataset.hpp): which
// percept shows which real object, and the accuracy figures over a data set.
//
// Reads:  a LabelledFrame and the VisionPercept the pipeline made of it.
// Writes: per percept a PerceptMatch; over many frames an AccuracyReport.
// Matching: a percept shows a real object when at least kMatchShare of its area in pixels
//         lies inside its bounding box on label-image pixels of that object (ball: the ball;
//         beacon: the bands of one beacon, the one with most pixels; goal: either goal, the
//         one with most pixels; player: uniforms of either team). A percept that shows no
//         real object of its kind is a false object. A beacon (goal) percept that shows
//         another beacon (goal) than it names is matched but has a wrong identity.
// Figures: ball precision and recall by visible-pixel bin; azimuth error (deg, |vision -
//         truth| against the object's centre; goals also against the visible part's
//         centroid) and relative distance error |d - d_true| / d_true (median, p95) of the
//         ball, beacons and goals, all matched and whole ones; beacon and goal identity
//         accuracy; false objects per frame. Definitions of truth in dataset.hpp.
#pragma once

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "services/robot/vision/pipeline.hpp"
#include "tools/vision_eval/dataset.hpp"

namespace qs::vision::eval {

constexpr double kMatchShare = 0.3;

struct PerceptMatch {
  enum Kind : uint8_t { kNone, kBall, kBeacon, kGoal, kPlayer } kind = kNone;
  int index = -1;            // beacon index into FrameTruth::beacons, goal 0 / 1
  bool identity_ok = false;  // beacon id / goal colour / (ball, player: true when matched)
  const ObjectTruth* truth = nullptr;  // the matched object's truth (ball, beacon, goal)
};

// One entry per percept of `p`, same order.
std::vector<PerceptMatch> match_percepts(const LabelledFrame& frame, const VisionPercept& p);

// Median and 95th percentile of a sample; {0, 0, 0} if empty.
struct Spread {
  size_t n = 0;
  double median = 0;
  double p95 = 0;
};
Spread spread_of(std::vector<double> v);

// Accumulates figures over frames.
class AccuracyReport {
 public:
  // Visible-pixel bins of the ball: [lower, next lower).
  static constexpr std::array<int, 8> kBallBins = {1, 10, 20, 50, 100, 300, 1000, 1 << 30};

  // Adds a frame; returns what went wrong in it ("" if nothing): false objects, a missed
  // ball of >= 20 visible px, a wrong beacon or goal identity.
  std::string add(const LabelledFrame& frame, const VisionPercept& percept);

  int frames() const { return frames_; }
  // Ball recall over frames whose ball shows at least `min_px` pixels.
  double ball_recall(int min_px) const;
  double ball_precision() const;  // correct ball percepts / ball percepts
  Spread ball_azimuth_deg(bool whole_only) const;
  Spread ball_distance_rel(bool whole_only) const;
  Spread beacon_azimuth_deg(bool whole_only) const;
  Spread beacon_distance_rel(bool whole_only) const;
  Spread goal_azimuth_deg(bool visible_part) const;
  Spread goal_distance_rel() const;
  double beacon_identity() const;  // correct ids / matched beacon percepts
  double goal_identity() const;
  double false_objects_per_frame() const;

  // Markdown tables of every figure, titled `title`.
  void print(std::FILE* out, const std::string& title) const;
  // The same figures as one JSON object (shares 0..1, errors in deg and as fractions).
  nlohmann::json to_json() const;

 private:
  struct Errors {
    std::vector<double> azimuth_deg, distance_rel;
  };
  struct BallBin {
    int frames = 0;      // frames with the ball's visible px in the bin
    int detections = 0;  // ball percepts in those frames
    int correct = 0;     // of them showing the ball
  };
  int frames_ = 0;
  std::array<BallBin, kBallBins.size()> ball_bins_{};
  int ball_invisible_frames_ = 0, ball_invisible_detections_ = 0;
  int ball_detections_ = 0, ball_correct_ = 0;
  Errors ball_all_, ball_whole_;
  int beacon_percepts_ = 0, beacon_matched_ = 0, beacon_id_ok_ = 0;
  int beacons_whole_ = 0, beacons_whole_found_ = 0;  // recall of whole beacons
  Errors beacon_all_, beacon_whole_;
  int goal_percepts_ = 0, goal_matched_ = 0, goal_id_ok_ = 0;
  int goals_big_ = 0, goals_big_found_ = 0;  // recall of goals with >= 100 visible px
  Errors goal_;
  std::vector<double> goal_azimuth_visible_deg_;
  std::array<int, 5> false_by_kind_{};  // indexed by PerceptMatch::Kind of the percept's label
  int player_percepts_ = 0;
};

}  // namespace qs::vision::eval
