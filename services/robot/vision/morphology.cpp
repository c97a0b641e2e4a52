#include "services/robot/vision/morphology.hpp"

#include "common/util/check.hpp"
#include "services/robot/vision/simd.hpp"

namespace qs::vision {

namespace {

struct And {
  [[gnu::always_inline]] uint8_t operator()(uint8_t a, uint8_t b) const { return a & b; }
};
struct Or {
  [[gnu::always_inline]] uint8_t operator()(uint8_t a, uint8_t b) const { return a | b; }
};

// The body, inlined into a default and an AVX2 instance so each is vectorised for its ISA.
template <class Op>
[[gnu::always_inline]] inline void filter_rows(const ClassImage& in, ClassImage& out,
                                               uint8_t* __restrict col, Op op) {
  const int w = in.width();
  const int n = w + 2;  // columns -1..w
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

template <class Op>
void filter_default(const ClassImage& in, ClassImage& out, uint8_t* col, Op op) {
  filter_rows(in, out, col, op);
}

#if QS_VISION_X86
template <class Op>
QS_TARGET_AVX2 void filter_avx2(const ClassImage& in, ClassImage& out, uint8_t* col, Op op) {
  filter_rows(in, out, col, op);
}
#endif

template <class Op>
void filter_3x3(const ClassImage& in, ClassImage& out, std::vector<uint8_t>& row_buffer, Op op) {
  out.ensure(in.width(), in.height(), out.empty() ? 0 : out.border());
  const auto n = static_cast<size_t>(in.width() + 2);
  if (row_buffer.size() < n) row_buffer.resize(n);
#if QS_VISION_X86
  if (avx2_enabled()) return filter_avx2(in, out, row_buffer.data(), op);
#endif
  filter_default(in, out, row_buffer.data(), op);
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
