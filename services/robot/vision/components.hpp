// The paper's vision, step 3, connected components: each colour plane is labelled in a single
// raster scan with label equivalences (Rosenfeld-Pfaltz), giving per component its area, centre of
// gravity and bounding box. A pixel may lie in several planes and so in several components, one per
// plane.
//
// Reads:  a ClassImage (after the opening), transposed once into BitPlanes.
// Writes: Components, per plane in raster order of each component's first pixel.
// Connectivity: 8 (the dual of the 3x3 square used by the opening), as
//         cv::connectedComponentsWithStats(..., 8, ...).
// Method: run-based. Each row of a plane is a bit string; its runs of ones are found with
//         word-wide shifts and count-trailing-zeros. A run takes the label of the runs it
//         touches in the row above (8-connected: horizontally overlapping or diagonally
//         adjacent); touching runs with different labels record an equivalence in a
//         union-find forest. Area, coordinate sums and box are kept at each set's root and
//         added together when two sets are joined, so one scan yields the final components;
//         no second labelling pass and no label image are needed.
#pragma once

#include <cstdint>
#include <vector>

#include "services/robot/vision/image.hpp"

namespace qs::vision {

// Eight binary images, one bit per pixel, rows padded to whole 64-bit words (bit x % 64 of
// word x / 64 is pixel x; padding bits are zero).
class BitPlanes {
 public:
  // Sizes the planes (allocates if the size changes); contents are unspecified until written.
  void ensure(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  int words_per_row() const { return words_; }
  uint64_t* row(int plane, int y) { return bits_.data() + index(plane, y); }
  const uint64_t* row(int plane, int y) const { return bits_.data() + index(plane, y); }
  bool get(int plane, int x, int y) const { return (row(plane, y)[x >> 6] >> (x & 63)) & 1u; }
  // Row occupancy of a plane: bit y % 64 of word y / 64 is set iff row y has a set bit
  // (kept by to_bit_planes, so the labeller can skip empty rows).
  const uint64_t* occupied(int plane) const {
    return occupied_.data() + static_cast<size_t>(plane) * occupied_words();
  }
  uint64_t* occupied(int plane) {
    return occupied_.data() + static_cast<size_t>(plane) * occupied_words();
  }
  size_t occupied_words() const { return static_cast<size_t>(height_ + 63) / 64; }
  // Words from a row of one plane to the same row of the next plane.
  size_t plane_stride() const { return static_cast<size_t>(height_) * static_cast<size_t>(words_); }
  // Clears every bit.
  void clear();

 private:
  size_t index(int plane, int y) const {
    return (static_cast<size_t>(plane) * static_cast<size_t>(height_) + static_cast<size_t>(y)) *
           static_cast<size_t>(words_);
  }
  std::vector<uint64_t> bits_;
  std::vector<uint64_t> occupied_;
  int width_ = 0;
  int height_ = 0;
  int words_ = 0;
};

// Splits a class image into its eight planes (sizes `out` to match).
void to_bit_planes(const ClassImage& classes, BitPlanes& out);

// One 8-connected component of one colour plane.
struct Component {
  Colour colour = Colour::kOrange;
  uint32_t area = 0;  // px
  double cx = 0;      // px, centre of gravity (mean pixel x)
  double cy = 0;      // px
  BoundingBox bbox;   // px, inclusive
};

// The labeller with its scratch memory; allocates only when the image size grows.
class ComponentLabeller {
 public:
  // Appends to `out` the components of `plane` with at least `min_area` pixels, in raster
  // order of their first pixel; reads the rows marked in planes.occupied(plane). min_area 0 or 1
  // keeps all. Returns the number of components found before that filter.
  uint32_t label(const BitPlanes& planes, int plane, uint32_t min_area,
                 std::vector<Component>& out);

 private:
  struct Run {
    uint16_t start;  // px, first pixel
    uint16_t end;    // px, last pixel (inclusive)
    uint32_t label;
  };
  struct Sums {
    uint64_t sx, sy;
    uint32_t area;
    uint16_t x0, y0, x1, y1;
  };
  void reserve(int width, int height);
  int extract_runs(const uint64_t* words, int n_words, Run* runs) const;
  uint32_t find(uint32_t l);

  std::vector<Run> runs_[2];      // the previous and the current row
  std::vector<uint32_t> parent_;  // union-find forest over labels
  std::vector<Sums> sums_;        // per label; valid at roots
  int width_ = 0;
  int height_ = 0;
};

}  // namespace qs::vision
