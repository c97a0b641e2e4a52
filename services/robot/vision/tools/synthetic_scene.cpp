#include "services/robot/vision/tools/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "common/model/field_model.hpp"

namespace qs::vision {

namespace {

// Field colour `name` (RGB) lit at brightness k, as BGR floats.
cv::Vec3f lit(const std::string& name, double k) {
  static const auto colours = model::default_colours();
  const model::Rgb c = colours.at(name);
  return cv::Vec3f(static_cast<float>(c.b * k), static_cast<float>(c.g * k),
                   static_cast<float>(c.r * k));
}

const char* field_name(Colour c) {
  switch (c) {
    case Colour::kDarkBlue:
      return "dark-blue";
    case Colour::kWhite:
      return "wall";
    default:
      return colour_name(c);
  }
}

}  // namespace

cv::Mat render_scene_bgr(const SceneSpec& s) {
  cv::Mat img(s.height, s.width, CV_32FC3);
  const double slope =
      s.width > 1 ? double(s.wall_top_right - s.wall_top_left) / (s.width - 1) : 0.0;
  // room, wall band, carpet; the carpet brightens toward the camera, the wall is a vertical
  // surface under an overhead light and so darker
  for (int y = 0; y < s.height; ++y) {
    auto* row = img.ptr<cv::Vec3f>(y);
    for (int x = 0; x < s.width; ++x) {
      const double top = s.wall_top_left + slope * x;
      if (y < top)
        row[x] = cv::Vec3f(55, 62, 70) * static_cast<float>(0.9 + 0.1 * y / s.height);
      else if (y < top + s.wall_height)
        row[x] = lit("wall", 0.72 + 0.08 * (y - top) / s.wall_height);
      else
        row[x] = lit("carpet", 0.86 + 0.12 * y / s.height);
    }
  }
  // goal on the wall: its walls are vertical, slightly shaded toward the bottom
  if (s.goal.on) {
    for (int y = std::max(0, s.goal.y0); y <= std::min(s.height - 1, s.goal.y1); ++y)
      for (int x = std::max(0, s.goal.x0); x <= std::min(s.width - 1, s.goal.x1); ++x)
        img.at<cv::Vec3f>(y, x) =
            lit(field_name(s.goal.colour),
                0.75 - 0.1 * (y - s.goal.y0) / std::max(1, s.goal.y1 - s.goal.y0));
  }
  // beacon: two bands of a cylinder, darker toward its sides
  if (s.beacon.on) {
    const double mid = 0.5 * (s.beacon.x0 + s.beacon.x1);
    const double half = std::max(1.0, 0.5 * (s.beacon.x1 - s.beacon.x0 + 1));
    for (int band = 0; band < 2; ++band) {
      const Colour c = band == 0 ? s.beacon.top : s.beacon.bottom;
      const int y0 = s.beacon.y_top + band * s.beacon.band_height;
      for (int y = std::max(0, y0); y <= std::min(s.height - 1, y0 + s.beacon.band_height - 1); ++y)
        for (int x = std::max(0, s.beacon.x0); x <= std::min(s.width - 1, s.beacon.x1); ++x) {
          const double u = (x - mid) / half;
          img.at<cv::Vec3f>(y, x) =
              lit(field_name(c), 0.55 + 0.3 * std::sqrt(std::max(0.0, 1.0 - u * u)));
        }
    }
  }
  // player: a uniform patch with a darker lower half
  if (s.player.on) {
    for (int y = std::max(0, s.player.y0); y <= std::min(s.height - 1, s.player.y1); ++y)
      for (int x = std::max(0, s.player.x0); x <= std::min(s.width - 1, s.player.x1); ++x)
        img.at<cv::Vec3f>(y, x) =
            lit(field_name(s.player.colour), y < (s.player.y0 + s.player.y1) / 2 ? 0.9 : 0.6);
  }
  // ball: its shadow on the carpet, then a sphere lit from above
  if (s.ball.on) {
    const cv::Point c(static_cast<int>(std::lround(s.ball.x)),
                      static_cast<int>(std::lround(s.ball.y + 0.8 * s.ball.radius)));
    const cv::Size axes(static_cast<int>(s.ball.radius),
                        static_cast<int>(0.35 * s.ball.radius) + 1);
    cv::ellipse(img, c, axes, 0, 0, 360, cv::Scalar(lit("carpet", 0.55)), cv::FILLED);
    const double r = s.ball.radius;
    for (int y = static_cast<int>(s.ball.y - r) - 1; y <= static_cast<int>(s.ball.y + r) + 1; ++y)
      for (int x = static_cast<int>(s.ball.x - r) - 1; x <= static_cast<int>(s.ball.x + r) + 1;
           ++x) {
        if (x < 0 || y < 0 || x >= s.width || y >= s.height) continue;
        const double dx = (x - s.ball.x) / r;
        const double dy = (y - s.ball.y) / r;
        const double d2 = dx * dx + dy * dy;
        if (d2 > 1.0) continue;
        const double nz = std::sqrt(1.0 - d2);  // toward the camera
        const double up = -dy;                  // the light is above
        const double k = std::clamp(0.35 + 0.65 * std::max(0.0, 0.7 * up + 0.5 * nz), 0.35, 1.0);
        img.at<cv::Vec3f>(y, x) = lit("orange", std::max(k, 0.6));
      }
  }
  // camera noise, then 8 bits
  cv::Mat noise(img.size(), CV_32FC3);
  cv::RNG rng(s.seed);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(s.noise_sigma));
  img += noise;
  cv::Mat out;
  img.convertTo(out, CV_8UC3);
  return out;
}

SceneSpec example_scene(uint64_t seed, int width, int height) {
  std::mt19937_64 rng(seed);
  auto uni = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const double sx = width / 176.0;
  const double sy = height / 144.0;
  SceneSpec s;
  s.width = width;
  s.height = height;
  s.seed = seed;
  s.wall_top_left = static_cast<int>(uni(34, 48) * sy);
  s.wall_top_right = static_cast<int>(uni(34, 48) * sy);
  s.wall_height = static_cast<int>(uni(12, 20) * sy);
  s.ball.radius = uni(5, 14) * sx;
  s.ball.x = uni(20, 156) * sx;
  s.ball.y = uni(85, 125) * sy;
  const int bw = static_cast<int>(uni(9, 18) * sx);
  s.beacon.x0 = static_cast<int>(uni(4, 60) * sx);
  s.beacon.x1 = s.beacon.x0 + bw;
  s.beacon.band_height = static_cast<int>(bw * uni(0.8, 1.1));
  const int wall_top = std::min(s.wall_top_left, s.wall_top_right);
  s.beacon.y_top = std::max(0, wall_top - 2 * s.beacon.band_height);
  const Colour bands[] = {Colour::kYellow, Colour::kGreen, Colour::kBlue};
  const Colour other = bands[rng() % 3];
  const bool pink_top = rng() % 2 == 0;
  s.beacon.top = pink_top ? Colour::kPink : other;
  s.beacon.bottom = pink_top ? other : Colour::kPink;
  s.goal.colour = rng() % 2 ? Colour::kYellow : Colour::kBlue;
  s.goal.x0 = static_cast<int>(uni(90, 120) * sx);
  s.goal.x1 = std::min(width - 1, s.goal.x0 + static_cast<int>(uni(25, 50) * sx));
  s.goal.y0 = std::max(s.wall_top_left, s.wall_top_right) - static_cast<int>(3 * sy);
  s.goal.y1 = s.goal.y0 + static_cast<int>(uni(12, 22) * sy);
  s.player.x0 = static_cast<int>(uni(60, 80) * sx);
  s.player.x1 = s.player.x0 + static_cast<int>(uni(14, 24) * sx);
  s.player.y0 = static_cast<int>(uni(66, 74) * sy);
  s.player.y1 = s.player.y0 + static_cast<int>(uni(10, 16) * sy);
  return s;
}

}  // namespace qs::vision
