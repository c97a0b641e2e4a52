// Shared set-up for the renderer tests: the deploy field files, noise-free options and
// small helpers over frames and label images.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "sim/render/camera_renderer.hpp"

namespace qs::render::testing {

inline std::string source_dir() {
  const char* s = std::getenv("QS_SOURCE_DIR");
  return s ? s : ".";
}
inline model::FieldModel overhead_field() {
  return model::load_field_model(source_dir() + "/deploy/fields/default.yaml");
}
inline model::FieldModel spotlight_field() {
  return model::load_field_model(source_dir() + "/deploy/fields/spotlights.yaml");
}
inline model::RobotModel robot_model() {
  return model::load_robot_model(source_dir() + "/deploy/robots/quadruped.yaml");
}

inline Scene no_ball() {
  Scene s;
  s.has_ball = false;
  return s;
}

inline RenderOptions clean_options(PixelLayout layout = PixelLayout::kYuv444) {
  RenderOptions o;
  o.noise = false;
  o.layout = layout;
  return o;
}

// Y, U, V of pixel (col, row) of a YUV444 frame.
struct Yuv {
  double y = 0, u = 0, v = 0;
};
inline Yuv yuv_at(const RenderedFrame& f, int col, int row) {
  EXPECT_EQ(f.layout, PixelLayout::kYuv444);
  const size_t i = 3 * (static_cast<size_t>(row) * f.width + col);
  return {double(f.pixels[i]), double(f.pixels[i + 1]), double(f.pixels[i + 2])};
}
inline Label label_at(const RenderedFrame& f, int col, int row) {
  return f.labels[static_cast<size_t>(row) * f.width + col];
}
inline int count(const RenderedFrame& f, Label l) {
  int n = 0;
  for (Label x : f.labels) n += x == l;
  return n;
}

// Pixels with label l: count, centroid and column / row range.
struct Blob {
  int n = 0;
  double col = 0, row = 0;
  int col0 = 1 << 30, col1 = -1, row0 = 1 << 30, row1 = -1;
  Yuv mean;
};
inline Blob blob(const RenderedFrame& f, Label l) {
  Blob b;
  for (int r = 0; r < f.height; ++r)
    for (int c = 0; c < f.width; ++c) {
      if (label_at(f, c, r) != l) continue;
      ++b.n;
      b.col += c, b.row += r;
      b.col0 = std::min(b.col0, c), b.col1 = std::max(b.col1, c);
      b.row0 = std::min(b.row0, r), b.row1 = std::max(b.row1, r);
      if (f.layout == PixelLayout::kYuv444) {
        const Yuv p = yuv_at(f, c, r);
        b.mean.y += p.y, b.mean.u += p.u, b.mean.v += p.v;
      }
    }
  if (b.n) {
    b.col /= b.n, b.row /= b.n;
    b.mean.y /= b.n, b.mean.u /= b.n, b.mean.v /= b.n;
  }
  return b;
}

}  // namespace qs::render::testing
