// Light and noise: spotlights cast shadows and saturate highlights, the overhead light
// does neither; shading follows the field file's ambient term; noise is seeded and has the
// field file's sigma.
#include <gtest/gtest.h>

#include <cmath>

#include "common/util/camera_noise.hpp"
#include "sim/render/test/render_test_util.hpp"

namespace qs::render {
namespace {

using namespace testing;

// A view down onto the ball from behind and above, with and without the ball.
struct ShadowViews {
  RenderedFrame with_ball, without_ball;
};
ShadowViews shadow_views(const model::FieldModel& field) {
  Scene s;
  s.ball = {0.3, 0.2, field.ball.radius};
  const Eigen::Isometry3d X = look_at({0.0, -0.1, 0.45}, s.ball);
  ShadowViews v;
  v.with_ball = render_frame(field, robot_model(), s, X, clean_options());
  s.has_ball = false;
  v.without_ball = render_frame(field, robot_model(), s, X, clean_options());
  return v;
}

// Carpet pixels (in both views) at least `by` levels darker with the ball than without;
// also counts carpet pixels that got brighter.
void darker_carpet(const ShadowViews& v, double by, int* darker, int* brighter) {
  *darker = *brighter = 0;
  for (int r = 0; r < v.with_ball.height; ++r)
    for (int c = 0; c < v.with_ball.width; ++c) {
      if (label_at(v.with_ball, c, r) != Label::kCarpet ||
          label_at(v.without_ball, c, r) != Label::kCarpet)
        continue;
      const double dy = yuv_at(v.with_ball, c, r).y - yuv_at(v.without_ball, c, r).y;
      *darker += dy <= -by;
      *brighter += dy > 0;
    }
}

TEST(RenderLighting, SpotlightsCastShadowsOfTheBallOnTheCarpet) {
  const model::FieldModel field = spotlight_field();
  ASSERT_EQ(field.lighting.kind, model::Lighting::kSpotlights);
  const ShadowViews v = shadow_views(field);
  int darker = 0, brighter = 0;
  darker_carpet(v, 8, &darker, &brighter);
  EXPECT_GT(darker, 200) << "the ball's shadows";
  EXPECT_EQ(brighter, 0) << "a ball adds no light";
  // each shadow takes one light's direct share: 0.75 * 0.45 * n.l of the carpet's Y
  const model::Rgb c = field.colour("carpet");
  const double carpet_y = rgb_to_yuv({c.r, c.g, c.b})[0];
  double deepest = 0;
  for (size_t i = 0; i < v.with_ball.labels.size(); ++i)
    if (v.with_ball.labels[i] == Label::kCarpet && v.without_ball.labels[i] == Label::kCarpet)
      deepest = std::min(deepest, double(v.with_ball.pixels[3 * i]) - v.without_ball.pixels[3 * i]);
  EXPECT_LT(deepest, -0.15 * carpet_y);
  EXPECT_GT(deepest, -0.75 * carpet_y) << "ambient light remains in the shadows";
}

TEST(RenderLighting, OverheadLightCastsNoShadows) {
  const ShadowViews v = shadow_views(overhead_field());
  int darker = 0, brighter = 0;
  darker_carpet(v, 1, &darker, &brighter);
  EXPECT_EQ(darker, 0);
  EXPECT_EQ(brighter, 0);
}

TEST(RenderLighting, ShadowsFallAwayFromTheLights) {
  // with one spotlight at -x, the ball's shadow lies on its +x side
  model::FieldModel field = spotlight_field();
  field.lighting.lights = {field.lighting.lights[0]};
  ASSERT_LT(field.lighting.lights[0].position.x(), 0);
  const ShadowViews v = shadow_views(field);
  const Pinhole p = Pinhole::of(clean_options());
  double sum_x = 0;
  int n = 0;
  for (int r = 0; r < v.with_ball.height; ++r)
    for (int c = 0; c < v.with_ball.width; ++c) {
      if (label_at(v.with_ball, c, r) != Label::kCarpet) continue;
      if (yuv_at(v.with_ball, c, r).y >= yuv_at(v.without_ball, c, r).y - 8) continue;
      // the carpet point of this pixel
      const Eigen::Isometry3d X = look_at({0.0, -0.1, 0.45}, {0.3, 0.2, 0.04});
      const Eigen::Vector3d d = X.linear() * p.ray(c, r);
      const Eigen::Vector3d g = X.translation() - X.translation().z() / d.z() * d;
      sum_x += g.x();
      ++n;
    }
  ASSERT_GT(n, 30);
  EXPECT_GT(sum_x / n, 0.3 + 0.02);
}

TEST(RenderLighting, SpotlightHighlightsSaturateOnTheBallTheOverheadLightDoesNot) {
  Scene s;
  s.ball = {0.5, 0.0, 0.04};
  const Eigen::Isometry3d X = look_at({0, 0, 0.2}, s.ball);
  const RenderedFrame spot = render_frame(spotlight_field(), robot_model(), s, X, clean_options());
  const RenderedFrame over = render_frame(overhead_field(), robot_model(), s, X, clean_options());
  int saturated = 0, ball = 0;
  double over_max = 0;
  for (size_t i = 0; i < spot.labels.size(); ++i) {
    if (spot.labels[i] == Label::kBall) {
      ++ball;
      saturated += spot.pixels[3 * i] == 255;
    }
    if (over.labels[i] == Label::kBall) over_max = std::max(over_max, double(over.pixels[3 * i]));
  }
  ASSERT_GT(ball, 200);
  EXPECT_GT(saturated, 3) << "a highlight clipped at 255";
  EXPECT_LT(saturated, ball / 4) << "highlights are spots, not the whole ball";
  // overhead: at most the ball's own colour at full light
  const model::Rgb o = overhead_field().colour("orange");
  EXPECT_LE(over_max, rgb_to_yuv({o.r, o.g, o.b})[0] + 1);
  EXPECT_LT(over_max, 250);
}

TEST(RenderLighting, CarpetUnderTheOverheadLightHasItsOwnColourAndShadedSidesAreDarker) {
  const model::FieldModel field = overhead_field();
  const RenderedFrame f = render_frame(field, robot_model(), no_ball(),
                                       look_at({0.3, 0, 0.4}, {0.301, 0, 0}), clean_options());
  // straight below the light the carpet gets ambient + (1 - ambient) * cos ~ 1 x its colour
  const model::Rgb c = field.colour("carpet");
  const Eigen::Vector3d expected = rgb_to_yuv({c.r, c.g, c.b});
  const Yuv centre = yuv_at(f, f.width / 2, f.height / 2);
  const double k =
      field.lighting.ambient + (1 - field.lighting.ambient) * 2.5 / std::hypot(2.5, 0.3);
  EXPECT_NEAR(centre.y, k * expected[0], 1.0);
  EXPECT_NEAR(centre.u - 128, k * (expected[1] - 128), 1.0);
  EXPECT_NEAR(centre.v - 128, k * (expected[2] - 128), 1.0);

  // the walls' vertical faces are darker than their tops (the light is overhead)
  Scene s = no_ball();
  const RenderedFrame w = render_frame(field, robot_model(), s,
                                       look_at({0, 0.5, 0.3}, {0, 0.91, 0.05}), clean_options());
  double face = 0, top = 0;
  int nf = 0, nt = 0;
  const Pinhole p = Pinhole::of(clean_options());
  const Eigen::Isometry3d X = look_at({0, 0.5, 0.3}, {0, 0.91, 0.05});
  for (int r = 0; r < w.height; ++r)
    for (int col = 0; col < w.width; ++col) {
      if (label_at(w, col, r) != Label::kWall) continue;
      const Eigen::Vector3d d = X.linear() * p.ray(col, r);
      // where the ray meets the wall's top plane: on the top face or below it
      const double t = (field.wall_height - X.translation().z()) / d.z();
      const double y = X.translation().y() + t * d.y();
      if (y >= 0.5 * field.width + 0.001) {
        top += yuv_at(w, col, r).y, ++nt;
      } else {
        face += yuv_at(w, col, r).y, ++nf;
      }
    }
  ASSERT_GT(nf, 100);
  ASSERT_GT(nt, 20);
  EXPECT_LT(face / nf + 20, top / nt);
}

TEST(RenderNoise, SameSeedSameFrameOtherSeedOtherFrame) {
  const model::FieldModel field = spotlight_field();
  CameraRenderer r(field, robot_model());
  Scene s;
  s.ball = {0.4, 0.1, 0.04};
  s.robots = {standing_robot(robot_model(), Team::kBlue, 0.8, -0.1, 2.0)};
  const Eigen::Isometry3d X = look_at({0, 0, 0.2}, s.ball);
  CameraNoise a(7), b(7), c(8);
  std::vector<uint8_t> fa, fb, fc, fa2, fb2;
  r.render(s, X, a, fa);
  r.render(s, X, b, fb);
  r.render(s, X, c, fc);
  EXPECT_EQ(fa, fb);
  EXPECT_NE(fa, fc);
  // the next frames of the same seeds still agree, and differ from the first
  r.render(s, X, a, fa2);
  r.render(s, X, b, fb2);
  EXPECT_EQ(fa2, fb2);
  EXPECT_NE(fa2, fa);
  // another renderer of the same field gives the same bytes
  CameraRenderer r2(field, robot_model());
  CameraNoise a2(7);
  std::vector<uint8_t> f2;
  r2.render(s, X, a2, f2);
  EXPECT_EQ(f2, fa);
}

TEST(RenderNoise, NoiseHasTheFieldFilesSigmaAndNoBias) {
  const model::FieldModel field = overhead_field();
  RenderOptions noisy;
  noisy.layout = PixelLayout::kYuv444;
  const Eigen::Isometry3d X = look_at({0, 0, 0.3}, {0.5, 0, 0});  // carpet everywhere
  const RenderedFrame clean = render_frame(field, robot_model(), no_ball(), X, clean_options());
  double sum = 0, sum2 = 0;
  int n = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const RenderedFrame f = render_frame(field, robot_model(), no_ball(), X, noisy, seed);
    for (size_t i = 0; i < f.pixels.size(); ++i) {
      const double d = double(f.pixels[i]) - clean.pixels[i];
      sum += d, sum2 += d * d, ++n;
    }
  }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0, 0.05);
  // rounding adds 1/12 level^2 of variance
  EXPECT_NEAR(sigma, std::sqrt(field.lighting.noise_sigma * field.lighting.noise_sigma + 1.0 / 12),
              0.1);
}

// The last sigma's table is kept (the recorder asks for it with every block of frames): asked
// again, another sigma in between, each sigma still gets its own table.
TEST(RenderNoise, NoiseLevelsOfEachSigmaAreItsOwnWhenAskedAgain) {
  const camera_noise::Levels two = camera_noise::noise_levels(2.0f);
  const camera_noise::Levels three = camera_noise::noise_levels(3.0f);
  EXPECT_NE(two, three);
  EXPECT_EQ(camera_noise::noise_levels(3.0f), three);
  EXPECT_EQ(camera_noise::noise_levels(2.0f), two);
  EXPECT_EQ(camera_noise::noise_levels(2.0f), two);
  EXPECT_EQ(camera_noise::noise_levels(0.0f), camera_noise::Levels{});
  EXPECT_EQ(two[4095], -camera_noise::noise_levels(2.0f)[0]);
}

TEST(RenderNoise, NoiseLevelsAreIntegerGaussianOfTheSigma) {
  const camera_noise::Levels levels = camera_noise::noise_levels(2.0f);
  std::vector<int16_t> z(200000);
  camera_noise::fill(camera_noise::frame_key(3, 1), levels, z.data(), z.size());
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int16_t v : z) sum += v, sum2 += v * v, sum4 += double(v) * v * v * v;
  const double n = static_cast<double>(z.size()), var = sum2 / n;
  EXPECT_NEAR(sum / n, 0, 0.02);
  EXPECT_NEAR(var, 4 + 1.0 / 12, 0.08);  // rounding to levels adds 1/12
  EXPECT_NEAR(sum4 / n / (var * var), 3, 0.15);
  // other keys, other noise; the same key, the same noise
  std::vector<int16_t> a(1000), b(1000);
  camera_noise::fill(camera_noise::frame_key(3, 2), levels, a.data(), a.size());
  camera_noise::fill(camera_noise::frame_key(3, 2), levels, b.data(), b.size());
  EXPECT_EQ(a, b);
  EXPECT_NE(std::vector<int16_t>(z.begin(), z.begin() + 1000), a);
}

// What the recorder relies on: a frame minus the noise its key regenerates is the frame
// rendered without noise, wherever the noise did not clip.
TEST(RenderNoise, FrameMinusItsKeyedNoiseIsTheCleanFrame) {
  const model::FieldModel field = overhead_field();
  RenderOptions with_noise = clean_options(PixelLayout::kYuyv);
  with_noise.noise = true;
  CameraRenderer noisy(field, robot_model(), with_noise);
  CameraRenderer clean(field, robot_model(), clean_options(PixelLayout::kYuyv));
  Scene s;
  s.ball = {0.4, 0.1, 0.04};
  const Eigen::Isometry3d X = look_at({0, 0, 0.2}, s.ball);
  CameraNoise noise(11), unused(11);
  std::vector<uint8_t> f, c;
  noisy.render(s, X, noise, f);
  noisy.render(s, X, noise, f);  // the second frame of that camera
  clean.render(s, X, unused, c);
  EXPECT_EQ(noise.last_key(), camera_noise::frame_key(11, 2));
  EXPECT_EQ(noisy.stats().noise_key, noise.last_key());
  EXPECT_EQ(clean.stats().noise_key, 0u);
  EXPECT_EQ(unused.last_key(), 0u);
  EXPECT_FLOAT_EQ(noisy.noise_sigma(), static_cast<float>(field.lighting.noise_sigma));
  const camera_noise::Levels levels = camera_noise::noise_levels(noisy.noise_sigma());
  std::vector<uint8_t> restored = f;
  camera_noise::apply_mod256(noise.last_key(), levels, -1, restored.data(), restored.size());
  std::vector<int16_t> g(f.size());
  camera_noise::fill(noise.last_key(), levels, g.data(), g.size());
  size_t equal = 0, unclipped = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    if (c[i] + g[i] < 0 || c[i] + g[i] > 255) continue;
    ++unclipped;
    equal += restored[i] == c[i];
  }
  EXPECT_GT(unclipped, f.size() * 9 / 10);
  EXPECT_EQ(equal, unclipped);
  camera_noise::apply_mod256(noise.last_key(), levels, +1, restored.data(), restored.size());
  EXPECT_EQ(restored, f);
}

}  // namespace
}  // namespace qs::render
