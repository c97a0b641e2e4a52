// The paper's vision, step 2, opening: erosion then dilation with the isotropic 3x3 neighbourhood,
// on all eight bit-planes at once (a bitwise AND / OR of packed class bytes is eight independent
// binary erosions / dilations).
//
// Reads:  a ClassImage whose border is 0xFF (ClassImage(w, h, kErodeBorder)).
// Writes: a ClassImage of the same size.
// Border: pixels outside the image take no part, as in OpenCV's default: erosion sees them
//         as set in every plane (border 0xFF), dilation as clear (border 0x00). An object
//         touching the image edge is therefore not eaten from that side.
// Method: separable; a vertical pass over three rows into a one-row buffer, then a
//         horizontal pass over that buffer; both loops vectorise.
#pragma once

#include <cstdint>
#include <vector>

#include "services/robot/vision/image.hpp"

namespace qs::vision {

constexpr uint8_t kErodeBorder = 0xFF;   // the border an erosion input must carry
constexpr uint8_t kDilateBorder = 0x00;  // the border a dilation input must carry

// out = in eroded by 3x3 in every plane; in.border() must be kErodeBorder.
void erode_3x3(const ClassImage& in, ClassImage& out, std::vector<uint8_t>& row_buffer);
// out = in dilated by 3x3 in every plane; in.border() must be kDilateBorder.
void dilate_3x3(const ClassImage& in, ClassImage& out, std::vector<uint8_t>& row_buffer);

// The opening with its scratch images; allocates only when the image size changes.
class Opening3x3 {
 public:
  // out = dilate(erode(in)); in.border() must be kErodeBorder; out is sized to match in.
  void apply(const ClassImage& in, ClassImage& out);
  const ClassImage& eroded() const { return eroded_; }

 private:
  ClassImage eroded_;
  std::vector<uint8_t> row_buffer_;
};

}  // namespace qs::vision
