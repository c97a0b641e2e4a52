// Measures the self-localiser on synthetic sightings: robots at random poses on the default
// field pan their heads (1.4 rad amplitude, 3 s period) at 15 frames/s, starting from a
// uniform prior over the whole field; then they walk a curve on noisy odometry. Prints the
// position and heading errors at fixed times. A benchmark prints figures; it asserts nothing.
//
// Usage: localisation_bench [poses=200] [seed=1]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "services/robot/strategy/test/synthetic_camera.hpp"
#include "services/robot/strategy/world_model.hpp"

namespace qs::strategy {
namespace {

struct Errors {
  std::vector<double> position, heading, sigma;
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

void print(const char* what, const Errors& e) {
  std::printf(
      "%-34s pos err m: mean %.3f  p50 %.3f  p95 %.3f  max %.3f | heading err rad: mean %.3f  p95 "
      "%.3f | "
      "sigma m: mean %.3f\n",
      what, mean(e.position), percentile(e.position, 0.5), percentile(e.position, 0.95),
      percentile(e.position, 1.0), mean(e.heading), percentile(e.heading, 0.95), mean(e.sigma));
}

int do_main(int poses, uint64_t seed) {
  const model::FieldModel field = model::default_field_model();
  Rng rng(seed);
  const std::vector<double> checkpoints = {1.0, 2.0, 4.0, 6.0};
  std::vector<Errors> at(checkpoints.size());
  Errors walking;
  Pose2 worst;
  double worst_error = -1;
  for (int k = 0; k < poses; ++k) {
    WorldModeller modeller(qs_msg_TEAM_RED, field, {}, {}, rng.next());
    testing::SyntheticCamera camera(field, {}, rng.next());
    modeller.localiser().reset_uniform(-0.5 * field.length, 0.5 * field.length, -0.5 * field.width,
                                       0.5 * field.width);
    Pose2 truth{rng.uniform(-1.3, 1.3), rng.uniform(-0.8, 0.8),
                rng.uniform(-std::numbers::pi, std::numbers::pi)};
    const auto record = [&](Errors& e) {
      const Pose2 est = modeller.model().self.pose_field;
      e.position.push_back(std::hypot(est.x - truth.x, est.y - truth.y));
      e.heading.push_back(std::abs(wrap_angle(est.theta - truth.theta)));
      e.sigma.push_back(modeller.model().self.sigma);
    };
    // standing, panning
    size_t next = 0;
    int frame = 0;
    for (; next < checkpoints.size(); ++frame) {
      const double t = frame / 15.0;
      const double pan = 1.4 * std::sin(2 * std::numbers::pi * t / 3.0);
      const PerceptFrame f = camera.see(truth, pan, t);
      modeller.update(t, &f, {}, pan);
      while (next < checkpoints.size() && t + 1e-9 >= checkpoints[next]) record(at[next++]);
    }
    if (at.back().position.back() > worst_error) {
      worst_error = at.back().position.back();
      worst = truth;
    }
    // walking on a circle of 0.4 m radius for 10 s at 5 cm/s; odometry 10 % off in length
    for (int i = 0; i < 150; ++i) {
      const double t = frame++ / 15.0;
      const Odometry real{0.05 / 15, 0, 0.05 / 15 / 0.4};
      truth = testing::moved(truth, real);
      // the wall stops a real robot: keep the truth on the carpet
      truth.x = std::clamp(truth.x, -1.3, 1.3);
      truth.y = std::clamp(truth.y, -0.8, 0.8);
      const double pan = 1.4 * std::sin(2 * std::numbers::pi * t / 3.0);
      const PerceptFrame f = camera.see(truth, pan, t);
      modeller.update(t, &f, Odometry{real.dx * 1.1, 0, real.dtheta}, pan);
    }
    record(walking);
  }
  std::printf(
      "localisation_bench: %d poses, seed %llu, 15 frames/s, bearing noise 0.01 rad, range noise "
      "15 %%\n",
      poses, static_cast<unsigned long long>(seed));
  for (size_t i = 0; i < checkpoints.size(); ++i) {
    char what[64];
    std::snprintf(what, sizeof what, "standing, after %.0f s from uniform", checkpoints[i]);
    print(what, at[i]);
  }
  print("walking 10 s, odometry +10 %", walking);
  std::printf("worst standing pose after %.0f s: (%.2f, %.2f, %.2f), error %.3f m\n",
              checkpoints.back(), worst.x, worst.y, worst.theta, worst_error);
  return 0;
}

}  // namespace
}  // namespace qs::strategy

int main(int argc, char** argv) {
  const int poses = argc > 1 ? std::atoi(argv[1]) : 200;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  if (poses < 1) {
    std::fprintf(stderr, "usage: localisation_bench [poses >= 1] [seed]\n");
    return 2;
  }
  return qs::strategy::do_main(poses, seed);
}
