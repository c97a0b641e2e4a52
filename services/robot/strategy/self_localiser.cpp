#include "services/robot/strategy/self_localiser.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <numbers>
#include <string>

#include "common/util/check.hpp"
#include "services/robot/strategy/param_check.hpp"

namespace qs::strategy {

namespace {

// the robot's centre stays this far inside the carpet edge
constexpr double kWallClearance = 0.05;  // m

}  // namespace

void LocalisationParams::validate() const {
  const ParamCheck require("LocalisationParams");
  require(particles >= 10 && particles <= 100000, "particles", particles,
          "must lie in [10, 100000]");
  require(bearing_sigma > 0, "bearing_sigma", bearing_sigma, "must be > 0");
  require(log_range_sigma > 0, "log_range_sigma", log_range_sigma, "must be > 0");
  require(log_range_sigma_long > 0, "log_range_sigma_long", log_range_sigma_long, "must be > 0");
  require(goal_log_range_sigma_long > 0, "goal_log_range_sigma_long", goal_log_range_sigma_long,
          "must be > 0");
  require(long_range_share >= 0 && long_range_share <= 1, "long_range_share", long_range_share,
          "must lie in [0, 1]");
  require(outlier_weight >= 0 && outlier_weight < 1, "outlier_weight", outlier_weight,
          "must lie in [0, 1)");
  require(xy_var_per_m >= 0, "xy_var_per_m", xy_var_per_m, "must be >= 0");
  require(theta_var_per_rad >= 0, "theta_var_per_rad", theta_var_per_rad, "must be >= 0");
  require(theta_var_per_m >= 0, "theta_var_per_m", theta_var_per_m, "must be >= 0");
  require(blocked_share >= 0 && blocked_share < 1, "blocked_share", blocked_share,
          "must lie in [0, 1)");
  require(blocked_max_scale >= 0 && blocked_max_scale <= 1, "blocked_max_scale", blocked_max_scale,
          "must lie in [0, 1]");
  require(free_scale_mean > blocked_max_scale, "free_scale_mean", free_scale_mean,
          "must be > blocked_max_scale");
  require(free_scale_sigma >= 0, "free_scale_sigma", free_scale_sigma, "must be >= 0");
  require(scale_switch_per_m >= 0, "scale_switch_per_m", scale_switch_per_m, "must be >= 0");
  require(range_outlier_weight >= 0 && range_outlier_weight < 1, "range_outlier_weight",
          range_outlier_weight, "must lie in [0, 1)");
  require(frame_noise_xy >= 0, "frame_noise_xy", frame_noise_xy, "must be >= 0");
  require(frame_noise_theta >= 0, "frame_noise_theta", frame_noise_theta, "must be >= 0");
  require(jitter_xy >= 0, "jitter_xy", jitter_xy, "must be >= 0");
  require(jitter_theta >= 0, "jitter_theta", jitter_theta, "must be >= 0");
  require(reset_below > 0 && reset_below <= 1, "reset_below", reset_below, "must lie in (0, 1]");
  require(drop_ratio > 0 && drop_ratio <= 1, "drop_ratio", drop_ratio, "must lie in (0, 1]");
  require(cluster_radius > 0, "cluster_radius", cluster_radius, "must be > 0");
  require(alpha_slow > 0 && alpha_slow < alpha_fast, "alpha_slow", alpha_slow,
          "must lie in (0, alpha_fast)");
  require(alpha_fast <= 1, "alpha_fast", alpha_fast, "must be <= 1");
  require(max_reset_fraction >= 0 && max_reset_fraction <= 1, "max_reset_fraction",
          max_reset_fraction, "must lie in [0, 1]");
}

SelfLocaliser::SelfLocaliser(const model::FieldModel& field, const LocalisationParams& params,
                             uint64_t seed)
    : params_(params),
      half_length_(0.5 * field.length),
      half_width_(0.5 * field.width),
      rng_(seed) {
  params_.validate();
  if (const char* dir = std::getenv("QS_LOCALISER_TRACE"); dir && *dir) {
    char name[64];
    std::snprintf(name, sizeof name, "/loc_%016" PRIx64 ".txt", seed);
    trace_.reset(std::fopen((std::string(dir) + name).c_str(), "w"));
    if (trace_) std::fprintf(trace_.get(), "S %" PRIu64 "\n", seed);
  }
  reset_uniform(-half_length_, half_length_, -half_width_, half_width_);
}

void SelfLocaliser::trace_estimate() {
  if (!trace_) return;
  std::fprintf(trace_.get(), "E %.9g %.9g %.9g %.9g %.9g %d\n", estimate_.x, estimate_.y,
               estimate_.theta, sigma_, heading_sigma_, resets_);
  std::fflush(trace_.get());
}

void SelfLocaliser::reset_uniform(double x_min, double x_max, double y_min, double y_max,
                                  double theta_centre, double theta_spread) {
  if (trace_)
    std::fprintf(trace_.get(), "U %.17g %.17g %.17g %.17g %.17g %.17g\n", x_min, x_max, y_min,
                 y_max, theta_centre, theta_spread);
  reset([&](Particle& p) {
    p.x = rng_.uniform(x_min, x_max);
    p.y = rng_.uniform(y_min, y_max);
    p.theta = wrap_angle(theta_centre + rng_.uniform(-theta_spread, theta_spread));
  });
}

void SelfLocaliser::reset_around(const Pose2& X_FieldBody, double sigma_xy, double sigma_theta) {
  if (trace_)
    std::fprintf(trace_.get(), "A %.17g %.17g %.17g %.17g %.17g\n", X_FieldBody.x, X_FieldBody.y,
                 X_FieldBody.theta, sigma_xy, sigma_theta);
  reset([&](Particle& p) {
    p.x = X_FieldBody.x + sigma_xy * rng_.normal();
    p.y = X_FieldBody.y + sigma_xy * rng_.normal();
    p.theta = wrap_angle(X_FieldBody.theta + sigma_theta * rng_.normal());
  });
}

void SelfLocaliser::reset(const std::function<void(Particle&)>& draw) {
  particles_.assign(params_.particles, Particle{});
  for (Particle& p : particles_) {
    draw(p);
    p.weight = 1.0 / params_.particles;
    p.scale = draw_scale();
    keep_on_field(p);
  }
  w_slow_ = w_fast_ = 0;
  pending_ = Pose2{};
  pending_travelled_ = pending_turned_ = 0;
  pending_blind_frames_ = 0;
  update_estimate();
}

void SelfLocaliser::predict(const Odometry& odometry) {
  const double travelled = std::hypot(odometry.dx, odometry.dy);
  const double turned = std::abs(odometry.dtheta);
  if (travelled == 0 && turned == 0) return;
  if (trace_)
    std::fprintf(trace_.get(), "P %.17g %.17g %.17g\n", odometry.dx, odometry.dy, odometry.dtheta);
  // compose the motion onto what is pending and onto the estimate
  const Eigen::Vector2d d{odometry.dx, odometry.dy};
  const Eigen::Vector2d p = pending_.to_parent(d);
  pending_ = Pose2{p.x(), p.y(), pending_.theta + odometry.dtheta};
  pending_travelled_ += travelled;
  pending_turned_ += turned;
  // the estimate moves as most of the weight assumes the robot does
  // (along a blind path the particles' scales would be redrawn from the prior, as they
  // are when the motion is applied: the blocked hypothesis's weight decays toward its
  // prior share)
  const double w_blocked =
      params_.blocked_share + (blocked_weight_ - params_.blocked_share) *
                                  std::exp(-params_.scale_switch_per_m * pending_travelled_);
  const double scale = w_blocked > 0.5 ? blocked_scale_ : free_scale_;
  const Eigen::Vector2d e = estimate_.to_parent(scale * d);
  estimate_ = Pose2{e.x(), e.y(), wrap_angle(estimate_.theta + odometry.dtheta)};
  update_predicted_sigma();
}

void SelfLocaliser::update_predicted_sigma() {
  // the uncertainty the particles will have: the settled one, the odometry noise, the
  // spread of the particles' odometry scales over the pending translation, the noise of
  // the frames without landmarks
  const double pending_d2 = pending_.x * pending_.x + pending_.y * pending_.y;
  const double blind = static_cast<double>(pending_blind_frames_);
  sigma_ =
      std::sqrt(settled_sigma_ * settled_sigma_ + params_.xy_var_per_m * pending_travelled_ +
                scale_var_ * pending_d2 + blind * params_.frame_noise_xy * params_.frame_noise_xy);
  heading_sigma_ = std::sqrt(settled_heading_sigma_ * settled_heading_sigma_ +
                             params_.theta_var_per_rad * pending_turned_ +
                             params_.theta_var_per_m * pending_travelled_ +
                             blind * params_.frame_noise_theta * params_.frame_noise_theta);
}

double SelfLocaliser::draw_scale() {
  if (rng_.uniform() < params_.blocked_share) return rng_.uniform(0, params_.blocked_max_scale);
  return std::max(0.0, params_.free_scale_mean + params_.free_scale_sigma * rng_.normal());
}

void SelfLocaliser::apply_pending_motion() {
  if (pending_travelled_ == 0 && pending_turned_ == 0) return;
  const double s_xy = std::sqrt(params_.xy_var_per_m * pending_travelled_);
  const double s_theta = std::sqrt(params_.theta_var_per_rad * pending_turned_ +
                                   params_.theta_var_per_m * pending_travelled_);
  const double p_switch = 1.0 - std::exp(-params_.scale_switch_per_m * pending_travelled_);
  for (Particle& p : particles_) {
    if (p_switch > 0 && rng_.uniform() < p_switch) p.scale = draw_scale();
    // the motion happened in the particle's body frame: rotate it into the field frame
    const Eigen::Vector2d d{p.scale * pending_.x + s_xy * rng_.normal(),
                            p.scale * pending_.y + s_xy * rng_.normal()};
    const Eigen::Vector2d d_field = rotated(d, p.theta);
    p.x += d_field.x();
    p.y += d_field.y();
    p.theta = wrap_angle(p.theta + pending_.theta + s_theta * rng_.normal());
    keep_on_field(p);
  }
  pending_ = Pose2{};
  pending_travelled_ = pending_turned_ = 0;
}

double SelfLocaliser::likelihood(const Particle& p, const LandmarkSighting& s) const {
  const Eigen::Vector2d p_FieldCamera =
      Eigen::Vector2d(p.x, p.y) + rotated(s.p_BodyCamera, p.theta);
  const Eigen::Vector2d v = s.p_FieldLandmark - p_FieldCamera;
  const double dist = std::max(v.norm(), 1e-3);
  const double db = wrap_angle(s.bearing - (std::atan2(v.y(), v.x()) - p.theta));
  // a wide landmark (a goal mouth, seldom seen whole): its blob's centre may lie anywhere
  // between its ends as seen from here, all equally likely, so the likelihood is flat over
  // them (a spread about the centre would pull the pose until the blob's centre is the
  // mouth's, a bias seen in matches); the ends as seen along the line of sight
  const double half_angle =
      s.half_width > 0 ? std::atan(s.half_width * std::abs(v.x()) / (dist * dist)) : 0.0;
  const double excess = std::max(0.0, std::abs(db) - half_angle) / params_.bearing_sigma;
  double l =
      params_.outlier_weight + (1.0 - params_.outlier_weight) * std::exp(-0.5 * excess * excess);
  if (s.range > 0) l *= range_likelihood(std::log(s.range / dist), s);
  return l;
}

double SelfLocaliser::range_likelihood(double e, const LandmarkSighting& s) const {
  // e = ln(seen / expected range). The range tables turn a blob's size into a distance:
  // a blob cut by the image edge or hidden in part by a robot is smaller, so the range
  // comes out too long, seldom too short (matches: ln error 1 % -0.13, 50 % 0.01, 95 %
  // 0.39, 99 % 0.63 for beacons; 90 % 0.76, 99 % 1.44 for goals). So: a narrow core on
  // both sides, and for a share of the sightings a long tail toward too long a range.
  const double sigma_core = s.log_range_sigma > 0 ? s.log_range_sigma : params_.log_range_sigma;
  const double sigma_long =
      s.half_width > 0 ? params_.goal_log_range_sigma_long : params_.log_range_sigma_long;
  const double core = std::exp(-0.5 * e * e / (sigma_core * sigma_core));
  const double longer = e > 0 ? std::exp(-0.5 * e * e / (sigma_long * sigma_long)) : core;
  const double l = (1.0 - params_.long_range_share) * core + params_.long_range_share * longer;
  return params_.range_outlier_weight + (1.0 - params_.range_outlier_weight) * l;
}

void SelfLocaliser::correct(std::span<const LandmarkSighting> sightings) {
  if (sightings.empty()) {
    if (trace_) std::fprintf(trace_.get(), "B\n");
    ++pending_blind_frames_;
    update_predicted_sigma();
    return;
  }
  if (trace_) {
    std::fprintf(trace_.get(), "C %zu", sightings.size());
    for (const LandmarkSighting& s : sightings)
      std::fprintf(trace_.get(), " %.17g %.17g %.17g %.17g %.17g %.17g %.17g",
                   s.p_FieldLandmark.x(), s.p_FieldLandmark.y(), s.p_BodyCamera.x(),
                   s.p_BodyCamera.y(), s.bearing, s.range, s.half_width);
    std::fprintf(trace_.get(), "\n");
  }
  apply_pending_motion();
  // weigh: prior weight times the product of the sightings' likelihoods, after the noise of
  // this frame and of the frames without landmarks before it
  const double frames = std::sqrt(1.0 + static_cast<double>(pending_blind_frames_));
  pending_blind_frames_ = 0;
  const double noise_xy = frames * params_.frame_noise_xy;
  const double noise_theta = frames * params_.frame_noise_theta;
  double total = 0;
  for (Particle& p : particles_) {
    p.x += noise_xy * rng_.normal();
    p.y += noise_xy * rng_.normal();
    p.theta = wrap_angle(p.theta + noise_theta * rng_.normal());
    keep_on_field(p);
    double l = 1;
    for (const LandmarkSighting& s : sightings) l *= likelihood(p, s);
    p.weight *= l;
    total += p.weight;
  }
  QS_CHECK(std::isfinite(total));
  if (total <= 0) {  // cannot happen with outlier_weight > 0; start again from the sightings
    for (Particle& p : particles_) p.weight = 1;
    total = static_cast<double>(particles_.size());
  }
  double sum_sq = 0;
  for (Particle& p : particles_) {
    p.weight /= total;
    sum_sq += p.weight * p.weight;
  }
  // the frame's mean likelihood per sighting, tracked slowly and quickly
  const double w_avg = std::pow(total, 1.0 / static_cast<double>(sightings.size()));
  if (w_slow_ == 0) {
    w_slow_ = w_fast_ = w_avg;
  } else {
    w_slow_ += params_.alpha_slow * (w_avg - w_slow_);
    w_fast_ += params_.alpha_fast * (w_avg - w_fast_);
  }
  const double disagreement =
      std::max(1.0 - w_avg / params_.reset_below, 1.0 - w_fast_ / (params_.drop_ratio * w_slow_));
  const double reset_fraction = std::clamp(disagreement, 0.0, params_.max_reset_fraction);
  const double n_eff = 1.0 / sum_sq;
  if (n_eff < 0.5 * static_cast<double>(particles_.size()) || reset_fraction > 0)
    resample(sightings, reset_fraction);
  update_estimate();
  trace_estimate();
}

bool SelfLocaliser::draw_from_sighting(const LandmarkSighting& s, Particle& out) {
  // a camera position on the ring about the landmark at the (noisy) range, and the
  // heading that puts the landmark at the seen bearing
  for (int attempt = 0; attempt < 8; ++attempt) {
    // a range from the range likelihood: the core, or (a share) shorter than seen
    const double e =
        rng_.uniform() < params_.long_range_share
            ? std::abs((s.half_width > 0 ? params_.goal_log_range_sigma_long
                                         : params_.log_range_sigma_long) *
                       rng_.normal())
            : (s.log_range_sigma > 0 ? s.log_range_sigma : params_.log_range_sigma) * rng_.normal();
    const double r = s.range * std::exp(-e);
    const double phi = rng_.uniform(-std::numbers::pi, std::numbers::pi);
    const Eigen::Vector2d p_FieldCamera =
        s.p_FieldLandmark + r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    const Eigen::Vector2d v = s.p_FieldLandmark - p_FieldCamera;
    const double theta =
        wrap_angle(std::atan2(v.y(), v.x()) - s.bearing + params_.bearing_sigma * rng_.normal());
    const Eigen::Vector2d body = p_FieldCamera - rotated(s.p_BodyCamera, theta);
    if (std::abs(body.x()) > half_length_ - kWallClearance ||
        std::abs(body.y()) > half_width_ - kWallClearance)
      continue;
    out = Particle{body.x(), body.y(), theta, 1};
    return true;
  }
  return false;
}

void SelfLocaliser::resample(std::span<const LandmarkSighting> sightings, double reset_fraction) {
  const size_t n = particles_.size();
  std::vector<Particle> next;
  next.reserve(n);
  // systematic resampling: one random offset, n evenly spaced pointers into the cumulative weights
  const double step = 1.0 / static_cast<double>(n);
  double pointer = rng_.uniform() * step;
  double cumulative = particles_[0].weight;
  size_t i = 0;
  for (size_t k = 0; k < n; ++k) {
    while (pointer > cumulative && i + 1 < n) cumulative += particles_[++i].weight;
    Particle p = particles_[i];
    p.x += params_.jitter_xy * rng_.normal();
    p.y += params_.jitter_xy * rng_.normal();
    p.theta = wrap_angle(p.theta + params_.jitter_theta * rng_.normal());
    p.weight = step;
    keep_on_field(p);
    next.push_back(p);
    pointer += step;
  }
  // sensor resetting: replace a share of the particles by poses drawn from a beacon sighting
  std::vector<const LandmarkSighting*> beacons;
  for (const LandmarkSighting& s : sightings)
    if (s.range > 0 && s.half_width == 0) beacons.push_back(&s);
  if (!beacons.empty() && reset_fraction > 0) {
    const size_t count = static_cast<size_t>(reset_fraction * static_cast<double>(n));
    for (size_t k = 0; k < count; ++k) {
      const size_t victim = static_cast<size_t>(rng_.uniform() * static_cast<double>(n)) % n;
      const LandmarkSighting& s = *beacons[rng_.next() % beacons.size()];
      Particle p;
      if (draw_from_sighting(s, p)) {
        p.weight = step;
        p.scale = draw_scale();
        next[victim] = p;
        ++resets_;
      }
    }
  }
  particles_ = std::move(next);
}

void SelfLocaliser::keep_on_field(Particle& p) const {
  p.x = std::clamp(p.x, -half_length_ + kWallClearance, half_length_ - kWallClearance);
  p.y = std::clamp(p.y, -half_width_ + kWallClearance, half_width_ - kWallClearance);
}

void SelfLocaliser::update_estimate() {
  const double r2 = params_.cluster_radius * params_.cluster_radius;
  const auto weight_near = [&](double cx, double cy) {
    double w = 0;
    for (const Particle& p : particles_)
      if ((p.x - cx) * (p.x - cx) + (p.y - cy) * (p.y - cy) <= r2) w += p.weight;
    return w;
  };
  // the main cluster: start at the densest of a few particles, then shift to the mean of
  // the particles near the centre a few times
  constexpr size_t kCandidates = 16;
  const size_t stride = std::max<size_t>(1, particles_.size() / kCandidates);
  double cx = particles_[0].x, cy = particles_[0].y, best = -1;
  for (size_t i = 0; i < particles_.size(); i += stride) {
    const double w = weight_near(particles_[i].x, particles_[i].y);
    if (w > best) {
      best = w;
      cx = particles_[i].x;
      cy = particles_[i].y;
    }
  }
  double sc = 0, ss = 0, sw = 0;
  for (int iteration = 0; iteration < 3; ++iteration) {
    double sx = 0, sy = 0;
    sc = ss = sw = 0;
    for (const Particle& p : particles_) {
      if ((p.x - cx) * (p.x - cx) + (p.y - cy) * (p.y - cy) > r2) continue;
      sx += p.weight * p.x;
      sy += p.weight * p.y;
      sc += p.weight * std::cos(p.theta);
      ss += p.weight * std::sin(p.theta);
      sw += p.weight;
    }
    cx = sx / sw;
    cy = sy / sw;
  }
  estimate_ = Pose2{cx, cy, std::atan2(ss, sc)};
  const double resultant = std::clamp(std::hypot(sc, ss) / sw, 1e-12, 1.0);
  heading_sigma_ = std::sqrt(-2.0 * std::log(resultant));

  // position covariance about the estimate: the cluster's, or everyone's if it is a minority
  double total = 0;
  for (const Particle& p : particles_) total += p.weight;
  const bool cluster_only = sw >= 0.8 * total;
  double cxx = 0, cxy = 0, cyy = 0, cw = 0;
  for (const Particle& p : particles_) {
    const double dx = p.x - cx, dy = p.y - cy;
    if (cluster_only && dx * dx + dy * dy > r2) continue;
    cxx += p.weight * dx * dx;
    cxy += p.weight * dx * dy;
    cyy += p.weight * dy * dy;
    cw += p.weight;
  }
  cxx /= cw;
  cxy /= cw;
  cyy /= cw;
  // the larger eigenvalue
  const double half_trace = 0.5 * (cxx + cyy);
  const double half_diff = 0.5 * (cxx - cyy);
  sigma_ = std::sqrt(half_trace + std::sqrt(half_diff * half_diff + cxy * cxy));
  settled_sigma_ = sigma_;
  settled_heading_sigma_ = heading_sigma_;

  // the odometry scale: that of the hypothesis (free or blocked) holding most of the weight
  const double split = 0.5 * (params_.free_scale_mean + params_.blocked_max_scale);
  double w_free = 0, k_free = 0, w_blocked = 0, k_blocked = 0, k_sum = 0, k2_sum = 0;
  for (const Particle& p : particles_) {
    (p.scale >= split ? w_free : w_blocked) += p.weight;
    (p.scale >= split ? k_free : k_blocked) += p.weight * p.scale;
    k_sum += p.weight * p.scale;
    k2_sum += p.weight * p.scale * p.scale;
  }
  blocked_weight_ = w_blocked / total;
  free_scale_ = w_free > 0 ? k_free / w_free : params_.free_scale_mean;
  blocked_scale_ = w_blocked > 0 ? k_blocked / w_blocked : 0.5 * params_.blocked_max_scale;
  const double k_mean = k_sum / total;
  scale_var_ = std::max(0.0, k2_sum / total - k_mean * k_mean);
}

}  // namespace qs::strategy
