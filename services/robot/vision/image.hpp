// Image types shared by the vision stages: the camera image as it arrives (ImageView) and the
// class image, one byte per pixel with one bit per colour template (ClassImage).
//
// Pixel coordinates: x to the right (column), y down (row), both from 0 at the top-left
// pixel; a pixel's centre is at its integer coordinates (as in OpenCV), so the image spans
// [-0.5, width - 0.5] x [-0.5, height - 0.5].
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace qs::vision {

// The paper's eight colour templates. The value is the template's bit index in a class
// byte: pixel p belongs to template c iff (class[p] >> c) & 1.
enum class Colour : uint8_t { kOrange, kPink, kYellow, kBlue, kGreen, kDarkBlue, kRed, kWhite };
constexpr int kColours = 8;
constexpr std::array<Colour, kColours> kAllColours = {
    Colour::kOrange, Colour::kPink,     Colour::kYellow, Colour::kBlue,
    Colour::kGreen,  Colour::kDarkBlue, Colour::kRed,    Colour::kWhite};

constexpr uint8_t colour_bit(Colour c) {
  return static_cast<uint8_t>(1u << static_cast<unsigned>(c));
}
constexpr int colour_index(Colour c) { return static_cast<int>(c); }
// "orange", "pink", "yellow", "blue", "green", "dark-blue", "red", "white".
const char* colour_name(Colour c);
// Inverse of colour_name; false if `name` is none of them.
bool parse_colour(std::string_view name, Colour* out);

// Byte layouts of CameraFrame (idl/sensors.idl).
enum class PixelLayout : uint8_t {
  kYuyv,    // YUV 4:2:2 packed, Y0 U Y1 V per pixel pair, 2 bytes per pixel; width even
  kYuv444,  // Y U V per pixel, 3 bytes per pixel
};
constexpr int bytes_per_pixel(PixelLayout l) { return l == PixelLayout::kYuyv ? 2 : 3; }

// A camera image the caller owns; nothing is copied. YUV as produced by OpenCV's
// COLOR_BGR2YUV: Y = 0.299 R + 0.587 G + 0.114 B, U = 128 + 0.492 (B - Y), V = 128 + 0.877 (R - Y),
// each rounded and saturated to 0..255.
struct ImageView {
  int width = 0;   // px
  int height = 0;  // px
  PixelLayout layout = PixelLayout::kYuyv;
  const uint8_t* data = nullptr;
  size_t size = 0;    // bytes available at data
  size_t stride = 0;  // bytes from one row to the next; 0 = tightly packed

  size_t row_stride() const {
    return stride ? stride : static_cast<size_t>(width) * bytes_per_pixel(layout);
  }
};

constexpr int kMaxImageSide = 4096;  // px, larger frames are refused

// Why `image` cannot be processed, or nullptr if it can (a static message, no allocation).
const char* image_problem(const ImageView& image);

// One byte per pixel, one bit per colour template, surrounded by a one-pixel border whose
// bytes hold a fixed value so 3x3 neighbourhood stages need no edge cases. The border is set
// when the image is sized and never written by the stages (they write rows 0..height-1,
// columns 0..width-1 only). Rows are padded so a 32-byte read starting at any column
// 0 <= x < width stays inside the allocation.
class ClassImage {
 public:
  ClassImage() = default;
  ClassImage(int width, int height, uint8_t border) { reset(width, height, border); }

  // Sizes the image (allocates); interior bytes become 0, border bytes `border`.
  void reset(int width, int height, uint8_t border);
  // Sizes the image only if its size or border differ (no allocation otherwise).
  void ensure(int width, int height, uint8_t border) {
    if (width != width_ || height != height_ || border != border_ || storage_.empty())
      reset(width, height, border);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  uint8_t border() const { return border_; }
  ptrdiff_t stride() const { return stride_; }  // bytes between rows
  bool empty() const { return storage_.empty(); }

  // Row y in [-1, height]; the pointer addresses column 0 and columns -1 and width are valid.
  uint8_t* row(int y) { return storage_.data() + (y + 1) * stride_ + 1; }
  const uint8_t* row(int y) const { return storage_.data() + (y + 1) * stride_ + 1; }
  uint8_t at(int x, int y) const { return row(y)[x]; }
  void set(int x, int y, uint8_t v) { row(y)[x] = v; }
  // Sets every interior byte to v.
  void fill(uint8_t v);

 private:
  std::vector<uint8_t> storage_;
  int width_ = 0;
  int height_ = 0;
  ptrdiff_t stride_ = 0;
  uint8_t border_ = 0;
};

// A box of pixels, bounds inclusive (as qs_msg_BoundingBox).
struct BoundingBox {
  int x0 = 0;   // px
  int y0 = 0;   // px
  int x1 = -1;  // px
  int y1 = -1;  // px

  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
  bool operator==(const BoundingBox&) const = default;
};

// The smallest box holding both.
inline BoundingBox box_union(const BoundingBox& a, const BoundingBox& b) {
  return {a.x0 < b.x0 ? a.x0 : b.x0, a.y0 < b.y0 ? a.y0 : b.y0, a.x1 > b.x1 ? a.x1 : b.x1,
          a.y1 > b.y1 ? a.y1 : b.y1};
}

}  // namespace qs::vision
