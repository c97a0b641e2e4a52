// The paper's vision, steps 4 and 5, filtering and merging: components below an area threshold are
// dropped; components of one colour whose bounding boxes are close are merged into one
// "image object" whose area, centre of gravity and box come from the parts' attributes
// (it is not itself a connected component).
//
// Reads:  the Components of one colour.
// Writes: ImageObjects of that colour, largest first.
// Params: min_area (px), merge gap (px), both per colour from the calibration.
// Closeness: the gap between two boxes is the number of empty rows or columns between them
//         along the axis where they are farthest apart (Chebyshev; overlapping or touching
//         boxes have gap <= 0); parts closer than or equal to the merge gap are merged, and
//         merging is transitive (single linkage over the parts' own boxes).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "services/robot/vision/components.hpp"

namespace qs::vision {

struct ImageObject {
  Colour colour = Colour::kOrange;
  uint32_t area = 0;   // px, sum of the parts
  double cx = 0;       // px, area-weighted mean of the parts' centres of gravity
  double cy = 0;       // px
  BoundingBox bbox;    // px, union of the parts' boxes
  uint16_t parts = 0;  // number of components merged
};

// Empty rows/columns between two boxes along the farther axis; <= 0 if they touch or overlap.
int box_gap(const BoundingBox& a, const BoundingBox& b);

// The merger with its scratch memory (allocates only when a frame holds more parts than any
// before).
class ObjectMerger {
 public:
  // At most this many parts per colour are merged; beyond it the largest are kept.
  static constexpr size_t kMaxParts = 64;

  // Appends to `out` the objects of `parts` (all of one colour): parts below min_area are
  // dropped, the others merged when box_gap <= merge_gap. Objects are appended largest
  // first (ties: the object whose first part comes first). Returns the number of parts
  // dropped because of kMaxParts.
  uint32_t merge(std::span<const Component> parts, uint32_t min_area, int merge_gap,
                 std::vector<ImageObject>& out);

 private:
  std::vector<uint32_t> kept_;
  std::vector<uint16_t> parent_;
  std::vector<uint16_t> slot_;
  std::vector<ImageObject> objects_;
};

}  // namespace qs::vision
