// Self-localisation on the field from the robot's own sightings of beacons and goals:
// a particle filter over the pose (x, y, theta) of the body in the field frame, with
// odometry as the motion model, bearing + rough range of known landmarks as the
// measurement, and sensor resetting (Lenser and Veloso's answer for the 1999-2000 legged
// league) when the sightings stop agreeing with the particles.
//
// Reads:    Odometry (body frame of the previous call), LandmarkSighting per landmark
//           identified in a frame.
// Provides: the pose estimate (weighted mean, field frame) and its 1-sigma uncertainty.
// Parameters: LocalisationParams. Deterministic for a seed.
#pragma once

#include <cstdio>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "common/model/field_model.hpp"
#include "services/robot/strategy/geometry.hpp"
#include "services/robot/strategy/strategy_io.hpp"

namespace qs::strategy {

// One landmark as the camera saw it.
struct LandmarkSighting {
  Eigen::Vector2d p_FieldLandmark;  // m, the landmark's known position (a beacon's axis, a
                                    // goal's mouth centre), field frame
  Eigen::Vector2d p_BodyCamera;     // m, where the camera was, body frame
  double bearing = 0;               // rad, body-frame direction from the camera to it
  double range = -1;                // m, rough, from the camera; < 0 if not estimated
  double half_width = 0;            // m, half the landmark's width across the line of sight
                                    // (a goal's mouth: its blob's centre may lie anywhere on it)
  double log_range_sigma = 0;       // 1, core noise of ln(range) of this sighting; 0: the
                                    // params' (a caller may give a beacon cut by the image
                                    // edge or a partly hidden one more)
};

struct LocalisationParams {
  int particles = 1000;
  double bearing_sigma = 0.05;  // rad, bearing noise of a point landmark
  // range: ln(seen / true range) has a narrow core on both sides and, for a share of the
  // sightings (blobs cut by the image edge or hidden in part), a long tail toward too long
  // a range, longer for goals (a blob's height)
  double log_range_sigma = 0.25;           // 1, the core
  double log_range_sigma_long = 0.6;       // 1, beacons' tail (too long only)
  double goal_log_range_sigma_long = 1.2;  // 1, goals' tail
  double long_range_share = 0.5;           // 0..1
  double outlier_weight = 0.05;  // 0..1, likelihood floor of one sighting (misidentifications)
  // odometry noise: variances growing with the motion, so that splitting a motion into
  // many small calls adds the same noise as one large call
  double xy_var_per_m = 0.004;      // m^2 of translation noise per m travelled
  double theta_var_per_rad = 0.02;  // rad^2 per rad turned
  double theta_var_per_m = 0.02;    // rad^2 per m travelled
  // odometry is the gait's commanded motion: a robot pushing against a wall, the ball or
  // another robot walks in odometry but not on the carpet. Each particle carries a scale,
  // the share of the commanded translation it assumes was made: a share blocked_share of
  // the particles assume a blocked robot (scale uniform in [0, blocked_max_scale]), the
  // others a free one (scale normal about 1, free_scale_sigma, which also absorbs a
  // systematic odometry error); a particle draws its scale anew with probability
  // 1 - exp(-scale_switch_per_m * path), so either hypothesis is always at hand and the
  // sightings pick the one that holds. The estimate moves by the scale of the hypothesis
  // holding most of the weight (that weight decaying toward its prior along a blind path).
  double blocked_share = 0.15;
  double blocked_max_scale = 0.4;
  double free_scale_mean = 1.0;  // the gait's odometry may be a little short or long
  double free_scale_sigma = 0.1;
  double scale_switch_per_m = 2.0;
  // per corrected frame, whatever the odometry: robots get pushed, and a still robot's
  // particles must still be able to move toward the truth
  double frame_noise_xy = 0.005;     // m
  double frame_noise_theta = 0.005;  // rad
  // likelihood floor of one sighting's range alone: a wrong range (a beacon cut by the
  // image edge, a goal seen in part) must not outweigh a right bearing
  double range_outlier_weight = 0.3;
  // after resampling: a little jitter, so that copies of one particle spread
  double jitter_xy = 0.004;     // m
  double jitter_theta = 0.004;  // rad
  // sensor resetting: particles are redrawn from a beacon sighting when the sightings
  // stop agreeing with them: a share 1 - w / reset_below, with w the frame's mean
  // likelihood per sighting (0..1), or 1 - w_fast / (drop_ratio w_slow), with w_fast and
  // w_slow short- and long-term averages of w (a sudden drop: the robot was moved),
  // whichever is larger; at most max_reset_fraction of them per frame
  double reset_below = 0.5;
  double drop_ratio = 0.5;
  double alpha_slow = 0.02;
  double alpha_fast = 0.3;
  double max_reset_fraction = 0.2;
  // the estimate: the mean of the main cluster, particles within this of its centre
  double cluster_radius = 0.25;  // m

  // Throws std::invalid_argument naming the field, its value and the broken constraint.
  void validate() const;
};

struct Particle {
  double x = 0, y = 0, theta = 0;  // m, m, rad: body pose in the field frame
  double weight = 1;               // normalised to sum 1
  double scale = 1;  // share of the odometry's translation made (1: free, ~0: blocked)
};

class SelfLocaliser {
 public:
  SelfLocaliser(const model::FieldModel& field, const LocalisationParams& params, uint64_t seed);

  // Particles spread uniformly over a rectangle of the field frame, with headings uniform
  // in theta_centre +- theta_spread (rad; the default: any heading).
  void reset_uniform(double x_min, double x_max, double y_min, double y_max,
                     double theta_centre = 0, double theta_spread = 3.141592653589793);
  // Particles spread normally about a pose.
  void reset_around(const Pose2& X_FieldBody, double sigma_xy, double sigma_theta);

  // Moves the estimate by the odometry at once; the particles follow, with noise for the
  // whole path, at the next correct() (so that 100 calls a second cost one particle move
  // per frame).
  void predict(const Odometry& odometry);
  // Weighs the particles by the sightings of one frame, resamples when the weights
  // degenerate. An empty span (a frame without landmarks) moves no particle but counts:
  // the uncertainty grows by the frame noise of every such frame (the robot may have been
  // pushed), and the particles get that noise at the next frame with sightings.
  void correct(std::span<const LandmarkSighting> sightings);

  // The weighted mean of the main cluster of particles (field frame): a few particles
  // drawn by sensor resetting far away do not pull it.
  Pose2 estimate() const { return estimate_; }
  // m, 1-sigma along the worst direction: of the main cluster when it holds at least 80 %
  // of the weight, of all particles about the estimate otherwise; plus what the odometry
  // and the frames without landmarks since the particles last moved add.
  double sigma() const { return sigma_; }
  double heading_sigma() const { return heading_sigma_; }  // rad, circular deviation
  // As of the last correct() or reset (odometry since then is not yet applied to them).
  const std::vector<Particle>& particles() const { return particles_; }
  int resets() const { return resets_; }  // particles redrawn by sensor resetting

  // Debug trace (docs/localisation.md): when the environment variable
  // QS_LOCALISER_TRACE names a directory, every localiser writes its inputs (seed, resets,
  // odometry, sightings) and estimates there as text, loc_<seed>.txt, so that a match's
  // localisation can be replayed offline against the recorded ground truth
  // (tools/localisation_replay). Reading the variable and writing change nothing else.

 private:
  // Every particle drawn anew (weights equal), the pending motion and averages forgotten.
  void reset(const std::function<void(Particle&)>& draw);
  double likelihood(const Particle& p, const LandmarkSighting& s) const;
  double range_likelihood(double log_ratio, const LandmarkSighting& s) const;
  void resample(std::span<const LandmarkSighting> sightings, double reset_fraction);
  bool draw_from_sighting(const LandmarkSighting& s, Particle& out);
  void keep_on_field(Particle& p) const;
  void apply_pending_motion();
  double draw_scale();
  void update_predicted_sigma();
  void update_estimate();

  void trace_estimate();

  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, FileCloser> trace_;

  LocalisationParams params_;
  double half_length_, half_width_;  // m, of the carpet
  Rng rng_;
  std::vector<Particle> particles_;
  // odometry since the particles last moved: the composed motion in the body frame of
  // then, and the path length and turn it took
  Pose2 pending_;
  double pending_travelled_ = 0, pending_turned_ = 0;
  int pending_blind_frames_ = 0;  // frames without landmarks since then
  // the weight of the blocked hypothesis, the mean scales of either, the variance of the
  // particles' scales
  double blocked_weight_ = 0, free_scale_ = 1, blocked_scale_ = 0.2, scale_var_ = 0;
  double settled_sigma_ = 0, settled_heading_sigma_ = 0;  // of the particles as they stand
  double w_slow_ = 0, w_fast_ = 0;
  int resets_ = 0;
  Pose2 estimate_;
  double sigma_ = 0, heading_sigma_ = 0;
};

}  // namespace qs::strategy
