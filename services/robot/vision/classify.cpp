#include "services/robot/vision/classify.hpp"

#include "common/util/check.hpp"

namespace qs::vision {

ColourTable make_colour_table(const ColourTemplates& templates) {
  ColourTable t;
  for (int c = 0; c < kColours; ++c) {
    const ColourTemplate& k = templates[static_cast<size_t>(c)];
    const uint8_t bit = static_cast<uint8_t>(1u << c);
    for (int i = 0; i < 256; ++i) {
      const auto n = static_cast<size_t>(i);
      if (k.y.contains(i)) t.y[n] |= bit;
      if (k.u.contains(i)) t.u[n] |= bit;
      if (k.v.contains(i)) t.v[n] |= bit;
    }
  }
  return t;
}

namespace {

// GCC's vectoriser turns the table look-ups into slow lane inserts; plain scalar code is
// twice as fast here
#if defined(__GNUC__) && !defined(__clang__)
#define QS_NO_VECTORIZE __attribute__((optimize("no-tree-vectorize")))
#else
#define QS_NO_VECTORIZE
#endif

QS_NO_VECTORIZE void classify_yuyv_row(const uint8_t* __restrict in, int width, const ColourTable& t, uint8_t* __restrict out) {
  const uint8_t* ty = t.y.data();
  const uint8_t* tu = t.u.data();
  const uint8_t* tv = t.v.data();
  for (int x = 0; x < width; x += 2, in += 4) {
    const uint8_t uv = tu[in[1]] & tv[in[3]];
    out[x] = ty[in[0]] & uv;
    out[x + 1] = ty[in[2]] & uv;
  }
}

QS_NO_VECTORIZE void classify_yuv444_row(const uint8_t* __restrict in, int width, const ColourTable& t, uint8_t* __restrict out) {
  const uint8_t* ty = t.y.data();
  const uint8_t* tu = t.u.data();
  const uint8_t* tv = t.v.data();
  for (int x = 0; x < width; ++x, in += 3) out[x] = ty[in[0]] & tu[in[1]] & tv[in[2]];
}

}  // namespace

void classify(const ImageView& image, const ColourTable& table, ClassImage& out) {
  QS_CHECK(image_problem(image) == nullptr);
  QS_CHECK(out.width() == image.width && out.height() == image.height);
  const size_t stride = image.row_stride();
  for (int y = 0; y < image.height; ++y) {
    const uint8_t* in = image.data + stride * static_cast<size_t>(y);
    if (image.layout == PixelLayout::kYuyv)
      classify_yuyv_row(in, image.width, table, out.row(y));
    else
      classify_yuv444_row(in, image.width, table, out.row(y));
  }
}

}  // namespace qs::vision
