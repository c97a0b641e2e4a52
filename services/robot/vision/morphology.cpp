#include "services/robot/vision/morphology.hpp"

#include "common/util/check.hpp"

namespace qs::vision {

namespace {

struct And {
  uint8_t operator()(uint8_t a, uint8_t b) const { return a & b; }
};
struct Or {
  uint8_t operator()(uint8_t a, uint8_t b) const { return a | b; }
};

template <class Op>
void filter_3x3(const ClassImage& in, ClassImage& out, std::vector<uint8_t>& row_buffer, Op op) {
  const int w = in.width();
  const int n = w + 2;  // columns -1..w
  out.ensure(w, in.height(), out.empty() ? 0 : out.border());
  if (row_buffer.size() < static_cast<size_t>(n)) row_buffer.resize(static_cast<size_t>(n));
  uint8_t* __restrict col = row_buffer.data();
  for (int y = 0; y < in.height(); ++y) {
    // vertical: rows y-1, y, y+1 (the border rows supply the outside)
    const uint8_t* __restrict a = in.row(y - 1) - 1;
    const uint8_t* __restrict b = in.row(y) - 1;
    const uint8_t* __restrict c = in.row(y + 1) - 1;
    for (int i = 0; i < n; ++i) col[i] = op(op(a[i], b[i]), c[i]);
    // horizontal: columns x-1, x, x+1 of the vertical result
    uint8_t* __restrict o = out.row(y);
    for (int x = 0; x < w; ++x) o[x] = op(op(col[x], col[x + 1]), col[x + 2]);
  }
}

}  // namespace

void erode_3x3(const ClassImage& in, ClassImage& out, std::vector<uint8_t>& row_buffer) {
  QS_CHECK(in.border() == kErodeBorder);
  filter_3x3(in, out, row_buffer, And{});
}

void dilate_3x3(const ClassImage& in, ClassImage& out, std::vector<uint8_t>& row_buffer) {
  QS_CHECK(in.border() == kDilateBorder);
  filter_3x3(in, out, row_buffer, Or{});
}

void Opening3x3::apply(const ClassImage& in, ClassImage& out) {
  eroded_.ensure(in.width(), in.height(), kDilateBorder);
  erode_3x3(in, eroded_, row_buffer_);
  dilate_3x3(eroded_, out, row_buffer_);
}

}  // namespace qs::vision
