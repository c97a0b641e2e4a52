// Helpers for the vision tests: class images drawn as text, and YUV images of one colour.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "services/robot/vision/image.hpp"
#include "services/robot/vision/morphology.hpp"

namespace qs::vision::testing {

// A class image from rows of text: '.' is 0, any other character sets bit `bit`. All rows
// must have the same length.
inline ClassImage from_art(const std::vector<std::string>& rows, uint8_t bit = 1,
                           uint8_t border = kErodeBorder) {
  ClassImage img(static_cast<int>(rows[0].size()), static_cast<int>(rows.size()), border);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      img.set(x, y, rows[static_cast<size_t>(y)][static_cast<size_t>(x)] == '.' ? 0 : bit);
  return img;
}

// Rows of text back from bit `bit` of a class image ('#' set, '.' clear).
inline std::vector<std::string> to_art(const ClassImage& img, uint8_t bit = 1) {
  std::vector<std::string> rows;
  for (int y = 0; y < img.height(); ++y) {
    std::string r;
    for (int x = 0; x < img.width(); ++x) r += (img.at(x, y) & bit) ? '#' : '.';
    rows.push_back(r);
  }
  return rows;
}

}  // namespace qs::vision::testing
