#include "services/robot/vision/cv_image.hpp"

#include <cstring>
#include <opencv2/imgproc.hpp>

#include "common/util/check.hpp"

namespace qs::vision {

cv::Mat bgr_to_yuv444(const cv::Mat& bgr) {
  QS_CHECK(bgr.type() == CV_8UC3);
  cv::Mat yuv;
  cv::cvtColor(bgr, yuv, cv::COLOR_BGR2YUV);
  return yuv;
}

std::vector<uint8_t> yuv444_to_yuyv(const cv::Mat& yuv) {
  QS_CHECK(yuv.type() == CV_8UC3 && yuv.cols % 2 == 0);
  std::vector<uint8_t> out(static_cast<size_t>(yuv.cols) * static_cast<size_t>(yuv.rows) * 2);
  uint8_t* o = out.data();
  for (int y = 0; y < yuv.rows; ++y) {
    const uint8_t* p = yuv.ptr<uint8_t>(y);
    for (int x = 0; x < yuv.cols; x += 2, p += 6, o += 4) {
      o[0] = p[0];
      o[1] = static_cast<uint8_t>((p[1] + p[4] + 1) / 2);
      o[2] = p[3];
      o[3] = static_cast<uint8_t>((p[2] + p[5] + 1) / 2);
    }
  }
  return out;
}

cv::Mat yuyv_to_bgr(const uint8_t* yuyv, int width, int height) {
  cv::Mat yuv(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    const uint8_t* p = yuyv + static_cast<size_t>(y) * static_cast<size_t>(width) * 2;
    uint8_t* o = yuv.ptr<uint8_t>(y);
    for (int x = 0; x < width; x += 2, p += 4, o += 6) {
      o[0] = p[0];
      o[1] = p[1];
      o[2] = p[3];
      o[3] = p[2];
      o[4] = p[1];
      o[5] = p[3];
    }
  }
  cv::Mat bgr;
  cv::cvtColor(yuv, bgr, cv::COLOR_YUV2BGR);
  return bgr;
}

ImageView view_yuv444(const cv::Mat& yuv) {
  QS_CHECK(yuv.type() == CV_8UC3);
  ImageView v;
  v.width = yuv.cols;
  v.height = yuv.rows;
  v.layout = PixelLayout::kYuv444;
  v.data = yuv.data;
  v.stride = yuv.step[0];
  v.size = yuv.step[0] * static_cast<size_t>(yuv.rows);
  return v;
}

ImageView view_yuyv(const std::vector<uint8_t>& yuyv, int width, int height) {
  ImageView v;
  v.width = width;
  v.height = height;
  v.layout = PixelLayout::kYuyv;
  v.data = yuyv.data();
  v.size = yuyv.size();
  return v;
}

cv::Vec3b display_bgr(Colour c) {
  switch (c) {
    case Colour::kOrange:
      return {0, 128, 255};
    case Colour::kPink:
      return {180, 105, 255};
    case Colour::kYellow:
      return {0, 230, 255};
    case Colour::kBlue:
      return {230, 140, 30};
    case Colour::kGreen:
      return {60, 200, 0};
    case Colour::kDarkBlue:
      return {120, 20, 20};
    case Colour::kRed:
      return {30, 30, 220};
    case Colour::kWhite:
      return {255, 255, 255};
  }
  return {0, 0, 0};
}

cv::Mat class_image_to_bgr(const ClassImage& classes) {
  cv::Mat out(classes.height(), classes.width(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < classes.height(); ++y) {
    const uint8_t* p = classes.row(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < classes.width(); ++x) {
      if (p[x] == 0) continue;
      o[x] = display_bgr(static_cast<Colour>(__builtin_ctz(p[x])));
    }
  }
  return out;
}

cv::Mat class_image_to_mat(const ClassImage& classes) {
  cv::Mat out(classes.height(), classes.width(), CV_8UC1);
  for (int y = 0; y < classes.height(); ++y)
    std::memcpy(out.ptr<uint8_t>(y), classes.row(y), static_cast<size_t>(classes.width()));
  return out;
}

}  // namespace qs::vision
