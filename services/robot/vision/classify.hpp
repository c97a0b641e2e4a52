// The paper's vision, step 1, colour detection: every pixel's (Y, U, V) is tested against the eight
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
// AVX2 path (YUYV): 32 pixels at a time with 16-entry byte shuffles. With x = 16 h + l, a
// range test splits into nibble tables: x >= a iff h > a_h or (h == a_h and l >= a_l), and
// likewise for x <= b, so for all eight templates at once
//   mask = (G[h] | (E[h] & Lge[l])) & (S[h] | (F[h] & Lle[l]))
// with six 16-byte tables per channel (NibbleTables), each one pshufb.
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
  bool contains(int Y, int U, int V) const {
    return y.contains(Y) && u.contains(U) && v.contains(V);
  }
};

using ColourTemplates = std::array<ColourTemplate, kColours>;  // indexed by colour_index()

// One channel's range tests as 16-entry tables indexed by a nibble (see the header comment).
struct NibbleTables {
  alignas(16) std::array<uint8_t, 16> above_min_hi{};  // G: templates with h > min_h
  alignas(16) std::array<uint8_t, 16> at_min_hi{};     // E: h == min_h
  alignas(16) std::array<uint8_t, 16> min_lo{};        // Lge: l >= min_l
  alignas(16) std::array<uint8_t, 16> below_max_hi{};  // S: h < max_h
  alignas(16) std::array<uint8_t, 16> at_max_hi{};     // F: h == max_h
  alignas(16) std::array<uint8_t, 16> max_lo{};        // Lle: l <= max_l

  // The template mask of channel value x, from the nibble tables.
  uint8_t mask(int x) const {
    const auto h = static_cast<size_t>(x >> 4), l = static_cast<size_t>(x & 15);
    return static_cast<uint8_t>((above_min_hi[h] | (at_min_hi[h] & min_lo[l])) &
                                (below_max_hi[h] | (at_max_hi[h] & max_lo[l])));
  }
};

// Per-channel lookup tables of template masks.
struct ColourTable {
  alignas(64) std::array<uint8_t, 256> y{};
  alignas(64) std::array<uint8_t, 256> u{};
  alignas(64) std::array<uint8_t, 256> v{};
  NibbleTables ny, nu, nv;  // the same tests, for the AVX2 path

  uint8_t classify(int Y, int U, int V) const { return y[Y] & u[U] & v[V]; }
};

ColourTable make_colour_table(const ColourTemplates& templates);

// Classifies every pixel of `image` into `out`. `out` must be image.width x image.height and
// the image valid (image_problem() == nullptr); both are checked. Uses the AVX2 path for
// YUYV when avx2_enabled() (simd.hpp).
void classify(const ImageView& image, const ColourTable& table, ClassImage& out);

}  // namespace qs::vision
