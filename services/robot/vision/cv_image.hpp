// OpenCV glue for the vision's tools and tests (the pipeline itself does not use OpenCV):
// BGR <-> YUV conversions in the camera's layouts, views of cv::Mat, and pictures of class
// images for overlays.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "services/robot/vision/image.hpp"

namespace qs::vision {

// BGR 8-bit (CV_8UC3) -> YUV444 (CV_8UC3, Y U V per pixel) with COLOR_BGR2YUV.
cv::Mat bgr_to_yuv444(const cv::Mat& bgr);
// YUV444 -> packed YUYV as a camera delivers it: Y per pixel, U and V averaged (rounded)
// over each pixel pair. The width must be even.
std::vector<uint8_t> yuv444_to_yuyv(const cv::Mat& yuv444);
// Packed YUYV -> BGR (CV_8UC3), for display.
cv::Mat yuyv_to_bgr(const uint8_t* yuyv, int width, int height);

// Views of images in memory (nothing copied; the source must outlive the view).
ImageView view_yuv444(const cv::Mat& yuv444);
ImageView view_yuyv(const std::vector<uint8_t>& yuyv, int width, int height);

// A display colour (BGR) per template.
cv::Vec3b display_bgr(Colour c);
// The class image as a picture: each pixel in the display colour of its lowest set bit,
// black where no template matched.
cv::Mat class_image_to_bgr(const ClassImage& classes);
// The class image as a CV_8UC1 Mat (a copy of the interior bytes).
cv::Mat class_image_to_mat(const ClassImage& classes);

}  // namespace qs::vision
