// The pixel size of an image file from its header alone, so that a file can be refused
// before it is decoded (a small PNG can declare 10000 x 10000 pixels and cost 300 MB and
// more to decode). Reads PNG (IHDR), JPEG (the first SOFn marker), BMP (BITMAPINFOHEADER)
// and PNM (P1..P6) headers: at most the first 64 KB of the file, no pixels.
#pragma once

#include <stdexcept>
#include <string>

namespace qs::vision {

struct ImageFileSize {
  int width = 0;            // px
  int height = 0;           // px
  const char* format = "";  // "PNG", "JPEG", "BMP", "PNM"
};

// A file that cannot be read, is none of the formats above or has a truncated or
// inconsistent header; what() is one line starting with the path.
class ImageHeaderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The size the file's header declares; throws ImageHeaderError.
ImageFileSize read_image_file_size(const std::string& path);
// read_image_file_size, and refused (ImageHeaderError naming both sizes) if a side exceeds
// `max_side`.
ImageFileSize check_image_file_size(const std::string& path, int max_side);

}  // namespace qs::vision
