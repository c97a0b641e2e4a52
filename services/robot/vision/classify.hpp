// SPEC 2.1 step 1, colour detection: every pixel's (Y, U, V) is tested against the eight
// colour templates (a min/max box per channel); the result is one byte per pixel with one
// bit per template (the eight bit-planes the Sony hardware produced).
//
// Reads:  an ImageView (YUYV or YUV444).
// Writes: a ClassImage of the same size (interior only; its border is left alone).
// Params: the templates, compiled once into a ColourTable.
//
// Method (CMVision): a template's test is separable per channel, so three 256-entry tables
// hold, for each channel value, the mask of templates whose range contains it; a pixel's
// class byte is y[Y] & u[U] & v[V]. In YUYV the U and V of a pixel pair are shared, so
// u[U] & v[V] is computed once per pair.
#pragma once

#include <array>
#include <cstdint>

#include "services/robot/vision/image.hpp"

namespace qs::vision {

// Inclusive range of one 8-bit channel.
struct ChannelRange {
  int min = 0;    // 0..255
  int max = 255;  // 0..255; min > max means the template matches nothing
  bool operator==(const ChannelRange&) const = default;
  bool contains(int v) const { return v >= min && v <= max; }
};

// One colour template: a box in YUV space.
struct ColourTemplate {
  ChannelRange y, u, v;
  bool operator==(const ColourTemplate&) const = default;
  bool contains(int Y, int U, int V) const { return y.contains(Y) && u.contains(U) && v.contains(V); }
};

using ColourTemplates = std::array<ColourTemplate, kColours>;  // indexed by colour_index()

// Per-channel lookup tables of template masks.
struct ColourTable {
  alignas(64) std::array<uint8_t, 256> y{};
  alignas(64) std::array<uint8_t, 256> u{};
  alignas(64) std::array<uint8_t, 256> v{};

  uint8_t classify(int Y, int U, int V) const { return y[Y] & u[U] & v[V]; }
};

ColourTable make_colour_table(const ColourTemplates& templates);

// Classifies every pixel of `image` into `out`. `out` must be image.width x image.height and
// the image valid (image_problem() == nullptr); both are checked.
void classify(const ImageView& image, const ColourTable& table, ClassImage& out);

}  // namespace qs::vision
