// Image sizes from file headers: every format OpenCV writes for us is read back at its
// true size without decoding; a header declaring 10000 x 10000 px is refused; a file that
// is no image, or whose header is cut short, gets one line naming the file.
#include "services/robot/vision/image_header.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

namespace qs::vision {
namespace {

std::string tmp(const std::string& name) {
  return "/tmp/qs_image_header_test_" + std::to_string(getpid()) + "_" + name;
}

std::string write_bytes(const std::string& name, const std::string& bytes) {
  const std::string path = tmp(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string error_of(const std::string& path, int max_side = 4096) {
  try {
    check_image_file_size(path, max_side);
  } catch (const ImageHeaderError& e) {
    return e.what();
  }
  return "";
}

// A PNG signature and IHDR chunk declaring `w` x `h` (no pixel data follows).
std::string png_header(uint32_t w, uint32_t h) {
  std::string s("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
  for (uint32_t v : {w, h})
    for (int shift = 24; shift >= 0; shift -= 8) s += static_cast<char>((v >> shift) & 0xff);
  return s + std::string("\x08\x02\0\0\0", 5);
}

TEST(ImageHeader, EveryFormatOpenCvWritesIsReadAtItsSize) {
  const cv::Mat img(21, 37, CV_8UC3, cv::Scalar(10, 200, 30));
  for (const char* ext : {"png", "jpg", "bmp", "ppm", "pgm"}) {
    const std::string path = tmp(std::string("img.") + ext);
    cv::Mat out = img;
    if (std::string(ext) == "pgm") cv::extractChannel(img, out, 0);
    ASSERT_TRUE(cv::imwrite(path, out)) << ext;
    const ImageFileSize s = read_image_file_size(path);
    EXPECT_EQ(s.width, 37) << ext;
    EXPECT_EQ(s.height, 21) << ext;
    std::remove(path.c_str());
  }
}

TEST(ImageHeader, AHugeDeclaredSizeIsRefusedNamingBothSizes) {
  const std::string path = write_bytes("huge.png", png_header(10000, 10000));
  EXPECT_EQ(
      error_of(path),
      path + ": PNG of 10000 x 10000 px is larger than 4096 x 4096 px: refused before decoding");
  EXPECT_EQ(read_image_file_size(path).width, 10000);
  EXPECT_EQ(error_of(write_bytes("ok.png", png_header(4096, 4096))), "");
  EXPECT_NE(error_of(write_bytes("wide.png", png_header(4097, 10))), "");
  const std::string ppm = write_bytes("huge.ppm", "P6\n# a comment\n20000 30\n255\n");
  EXPECT_EQ(error_of(ppm),
            ppm + ": PNM of 20000 x 30 px is larger than 4096 x 4096 px: refused before decoding");
}

TEST(ImageHeader, NoImageOrACutHeaderIsOneLineNamingTheFile) {
  const std::string text = write_bytes("text.png", "name: not an image\n");
  EXPECT_EQ(error_of(text), text + ": not a PNG, JPEG, BMP or PNM image");
  const std::string cut = write_bytes("cut.png", png_header(10, 10).substr(0, 20));
  EXPECT_EQ(error_of(cut), cut + ": PNG header is truncated or has no IHDR chunk first");
  const std::string zero = write_bytes("zero.png", png_header(0, 10));
  EXPECT_EQ(error_of(zero), zero + ": PNG header declares an invalid size");
  const std::string jpeg = write_bytes("cut.jpg", std::string("\xff\xd8\xff\xe0\x00\x10JFIF", 10));
  EXPECT_NE(error_of(jpeg).find(jpeg + ": JPEG header"), std::string::npos) << error_of(jpeg);
  EXPECT_EQ(error_of("/nonexistent/x.png"), "/nonexistent/x.png: cannot be read");
  EXPECT_EQ(error_of(write_bytes("empty.png", "")),
            tmp("empty.png") + ": not a PNG, JPEG, BMP or PNM image");
}

}  // namespace
}  // namespace qs::vision
