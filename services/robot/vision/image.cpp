#include "services/robot/vision/image.hpp"

#include <algorithm>
#include <cstring>

#include "common/util/check.hpp"

namespace qs::vision {

namespace {
constexpr std::array<const char*, kColours> kNames = {"orange", "pink",      "yellow", "blue",
                                                      "green",  "dark-blue", "red",    "white"};
constexpr size_t kReadSlack = 32;  // bytes after the last row, for 32-byte reads near the end
}  // namespace

const char* colour_name(Colour c) { return kNames[static_cast<size_t>(c)]; }

bool parse_colour(std::string_view name, Colour* out) {
  for (int i = 0; i < kColours; ++i) {
    if (name == kNames[static_cast<size_t>(i)]) {
      *out = static_cast<Colour>(i);
      return true;
    }
  }
  return false;
}

const char* image_problem(const ImageView& image) {
  if (image.width <= 0 || image.height <= 0) return "image width and height must be positive";
  if (image.width > kMaxImageSide || image.height > kMaxImageSide)
    return "image is larger than 4096 px on a side";
  if (image.layout != PixelLayout::kYuyv && image.layout != PixelLayout::kYuv444)
    return "unknown pixel layout";
  if (image.layout == PixelLayout::kYuyv && image.width % 2 != 0)
    return "YUYV image width must be even";
  if (image.data == nullptr) return "image has no data";
  const size_t row = static_cast<size_t>(image.width) * bytes_per_pixel(image.layout);
  if (image.stride != 0 && image.stride < row) return "image stride is shorter than a row";
  const size_t needed = image.row_stride() * static_cast<size_t>(image.height - 1) + row;
  if (image.size < needed) return "image data is shorter than width x height x bytes per pixel";
  return nullptr;
}

void ClassImage::reset(int width, int height, uint8_t border) {
  QS_CHECK(width > 0 && height > 0 && width <= kMaxImageSide && height <= kMaxImageSide);
  width_ = width;
  height_ = height;
  border_ = border;
  stride_ = (width + 2 + 15) / 16 * 16;
  storage_.assign(static_cast<size_t>(stride_) * static_cast<size_t>(height + 2) + kReadSlack,
                  border);
  fill(0);
}

void ClassImage::fill(uint8_t v) {
  for (int y = 0; y < height_; ++y) std::memset(row(y), v, static_cast<size_t>(width_));
}

}  // namespace qs::vision
