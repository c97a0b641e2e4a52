#include "services/robot/vision/image_header.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <vector>

namespace qs::vision {

namespace {

constexpr size_t kHeaderBytes = 64 * 1024;  // JPEG markers before the SOF may take some room

uint32_t be16(const uint8_t* p) { return (uint32_t{p[0]} << 8) | p[1]; }
uint32_t be32(const uint8_t* p) { return (be16(p) << 16) | be16(p + 2); }
int32_t le32(const uint8_t* p) {
  return static_cast<int32_t>(uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) |
                              (uint32_t{p[3]} << 24));
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw ImageHeaderError(path + ": " + what);
}

int side(const std::string& path, const char* format, int64_t v) {
  if (v <= 0 || v > (int64_t{1} << 30))
    fail(path, std::string(format) + " header declares an invalid size");
  return static_cast<int>(v);
}

ImageFileSize png(const std::string& path, const std::vector<uint8_t>& b) {
  // signature (8), chunk length (4), "IHDR" (4), width (4), height (4)
  if (b.size() < 24 || b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R')
    fail(path, "PNG header is truncated or has no IHDR chunk first");
  return {side(path, "PNG", be32(&b[16])), side(path, "PNG", be32(&b[20])), "PNG"};
}

ImageFileSize jpeg(const std::string& path, const std::vector<uint8_t>& b) {
  size_t i = 2;
  while (i + 4 <= b.size()) {
    if (b[i] != 0xff) fail(path, "JPEG header is corrupt (no marker where one belongs)");
    const uint8_t marker = b[i + 1];
    if (marker == 0xff) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0xd8 || marker == 0x01 || (marker >= 0xd0 && marker <= 0xd7)) {  // no length
      i += 2;
      continue;
    }
    const size_t length = be16(&b[i + 2]);
    const bool sof =
        marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
    if (sof) {
      if (i + 9 > b.size()) break;
      return {side(path, "JPEG", be16(&b[i + 7])), side(path, "JPEG", be16(&b[i + 5])), "JPEG"};
    }
    if (marker == 0xd9 || marker == 0xda || length < 2)
      fail(path, "JPEG header has no frame size before its data");
    i += 2 + length;
  }
  fail(path, "JPEG header is truncated (no frame size in the first 64 KB)");
}

ImageFileSize bmp(const std::string& path, const std::vector<uint8_t>& b) {
  if (b.size() < 26) fail(path, "BMP header is truncated");
  const int64_t h = le32(&b[22]);
  return {side(path, "BMP", le32(&b[18])), side(path, "BMP", h < 0 ? -h : h), "BMP"};
}

ImageFileSize pnm(const std::string& path, const std::vector<uint8_t>& b) {
  // "P6" then width and height as decimal text, with whitespace and # comments between
  size_t i = 2;
  int64_t v[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    for (;;) {
      while (i < b.size() && std::isspace(b[i])) ++i;
      if (i < b.size() && b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
        continue;
      }
      break;
    }
    if (i >= b.size() || !std::isdigit(b[i])) fail(path, "PNM header is truncated or malformed");
    while (i < b.size() && std::isdigit(b[i]) && v[k] <= (int64_t{1} << 31))
      v[k] = v[k] * 10 + (b[i++] - '0');
  }
  return {side(path, "PNM", v[0]), side(path, "PNM", v[1]), "PNM"};
}

}  // namespace

ImageFileSize read_image_file_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be read");
  std::vector<uint8_t> b(kHeaderBytes);
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  b.resize(static_cast<size_t>(in.gcount()));
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() >= 8 && std::equal(kPng, kPng + 8, b.begin())) return png(path, b);
  if (b.size() >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff) return jpeg(path, b);
  if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M') return bmp(path, b);
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') return pnm(path, b);
  fail(path, "not a PNG, JPEG, BMP or PNM image");
}

ImageFileSize check_image_file_size(const std::string& path, int max_side) {
  const ImageFileSize s = read_image_file_size(path);
  if (s.width > max_side || s.height > max_side)
    fail(path, std::string(s.format) + " of " + std::to_string(s.width) + " x " +
                   std::to_string(s.height) + " px is larger than " + std::to_string(max_side) +
                   " x " + std::to_string(max_side) + " px: refused before decoding");
  return s;
}

}  // namespace qs::vision
