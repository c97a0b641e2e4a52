#include "common/recording/sample_block.hpp"

#include <zstd.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <memory>

#include "common/dds/cdr.hpp"
#include "common/util/camera_noise.hpp"

namespace qs::recording::block {

namespace {

void put_varint(std::vector<uint8_t>& out, uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<uint8_t>(v));
}

uint64_t zigzag(int64_t v) {
  return (static_cast<uint64_t>(v) << 1) ^ static_cast<uint64_t>(v >> 63);
}
int64_t unzigzag(uint64_t v) { return static_cast<int64_t>(v >> 1) ^ -static_cast<int64_t>(v & 1); }

// Reads varints from a buffer; every overrun is a CorruptBlock.
class VarintReader {
 public:
  VarintReader(const uint8_t* p, size_t n) : p_(p), end_(p + n) {}
  uint64_t next() {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (p_ == end_) throw CorruptBlock("truncated numbers");
      const uint8_t b = *p_++;
      v |= static_cast<uint64_t>(b & 0x7f) << shift;
      if (!(b & 0x80)) return v;
    }
    throw CorruptBlock("a number longer than 64 bits");
  }
  uint8_t next_byte() {
    if (p_ == end_) throw CorruptBlock("truncated numbers");
    return *p_++;
  }
  const uint8_t* pos() const { return p_; }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

// kColumns codes each 32-bit word (little endian, from the sample's first byte) as its
// difference from the same word of the sample before: byte j of that difference is byte j
// of the sample minus byte j of the word before and the borrow out of the bytes below it.
// This returns what byte j of sample i has subtracted: (previous word + borrow) at byte j,
// computed from the samples' bytes as far as they are known (bytes[0 .. i * len + j)).
uint8_t word_below(const std::vector<uint8_t>& bytes, size_t i, size_t j, size_t len) {
  if (i == 0) return 0;
  const size_t word = j & ~size_t{3};
  if (word + 4 > len) return bytes[(i - 1) * len + j];  // a tail shorter than a word
  const uint8_t* prev = &bytes[(i - 1) * len + word];
  const uint8_t* cur = &bytes[i * len + word];
  // borrow into byte j from cur[word..j) - prev[word..j)
  int borrow = 0;
  for (size_t k = 0; k < j - word; ++k) borrow = (cur[k] - prev[k] - borrow) < 0 ? 1 : 0;
  return static_cast<uint8_t>(prev[j - word] + borrow);
}

// kPixels: y[j] = x[j] - x[j - 2] for even j (Y), x[j] - x[j - 4] for odd j (U, V); the
// first bytes of each channel are kept.
void pixels_forward(const uint8_t* x, uint8_t* y, size_t len) {
  for (size_t j = 0; j < len && j < 4; ++j)
    y[j] = j == 2 ? static_cast<uint8_t>(x[2] - x[0]) : x[j];
  for (size_t j = 4; j < len; ++j) y[j] = static_cast<uint8_t>(x[j] - x[j - ((j & 1) ? 4 : 2)]);
}
void pixels_back(const uint8_t* y, uint8_t* x, size_t len) {
  for (size_t j = 0; j < len && j < 4; ++j)
    x[j] = j == 2 ? static_cast<uint8_t>(y[2] + x[0]) : y[j];
  size_t j = 4;
  for (; j + 1 < len; j += 2) {
    x[j] = static_cast<uint8_t>(y[j] + x[j - 2]);
    x[j + 1] = static_cast<uint8_t>(y[j + 1] + x[j - 3]);
  }
  if (j < len) x[j] = static_cast<uint8_t>(y[j] + x[j - 2]);
}

// ---- kPredicted: per 32-bit word the best of three predictors, then byte planes ------

uint32_t load32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;  // little endian hosts only (as the CDR itself)
}
uint32_t zig32(uint32_t r) { return (r << 1) ^ (0u - (r >> 31)); }
uint32_t unzig32(uint32_t z) { return (z >> 1) ^ (0u - (z & 1)); }

// The prediction of word i of a series from the words before it, by order 0 (none),
// 1 (the one before) or 2 (the line through the two before).
uint32_t predict(int order, const uint32_t* x, size_t i) {
  if (order == 0 || i == 0) return 0;
  if (order == 1 || i == 1) return x[i - 1];
  return 2 * x[i - 1] - x[i - 2];
}

// Bits the zigzagged residuals of `order` would take: the predictor choice.
uint64_t residual_bits(int order, const uint32_t* x, size_t n) {
  uint64_t bits = 0;
  for (size_t i = 0; i < n; ++i)
    bits += static_cast<uint64_t>(32 - std::countl_zero(zig32(x[i] - predict(order, x, i))));
  return bits;
}

// Layout: the order of each word (one byte each), then byte b of word k's residuals of
// every sample as plane 4 k + b, then the bytes after the last whole word, each minus the
// same byte of the sample before, as planes.
void predicted_forward(const Samples& s, uint8_t* dst) {
  const size_t n = s.size(), len = s.cdr_size(0), words = len / 4;
  std::vector<uint32_t> x(n);
  uint8_t* planes = dst + words;
  for (size_t k = 0; k < words; ++k) {
    for (size_t i = 0; i < n; ++i) x[i] = load32(&s.bytes[i * len + 4 * k]);
    int best = 0;
    uint64_t best_bits = residual_bits(0, x.data(), n);
    for (int order = 1; order <= 2; ++order)
      if (const uint64_t b = residual_bits(order, x.data(), n); b < best_bits)
        best = order, best_bits = b;
    dst[k] = static_cast<uint8_t>(best);
    for (size_t i = 0; i < n; ++i) {
      const uint32_t z = zig32(x[i] - predict(best, x.data(), i));
      for (size_t b = 0; b < 4; ++b)
        planes[(4 * k + b) * n + i] = static_cast<uint8_t>(z >> (8 * b));
    }
  }
  for (size_t j = 4 * words; j < len; ++j)
    for (size_t i = 0; i < n; ++i)
      planes[j * n + i] =
          static_cast<uint8_t>(s.bytes[i * len + j] - (i ? s.bytes[(i - 1) * len + j] : 0));
}

void predicted_back(const uint8_t* src, Samples& s) {
  const size_t n = s.size(), len = s.cdr_size(0), words = len / 4;
  uint8_t* out = s.bytes.data();
  const uint8_t* planes = src + words;
  std::vector<uint32_t> x(n);
  for (size_t k = 0; k < words; ++k) {
    const int order = src[k];
    if (order > 2) throw CorruptBlock("unknown predictor " + std::to_string(order));
    for (size_t i = 0; i < n; ++i) {
      uint32_t z = 0;
      for (size_t b = 0; b < 4; ++b) z |= uint32_t{planes[(4 * k + b) * n + i]} << (8 * b);
      x[i] = unzig32(z) + predict(order, x.data(), i);
      std::memcpy(&out[i * len + 4 * k], &x[i], 4);
    }
  }
  for (size_t j = 4 * words; j < len; ++j)
    for (size_t i = 0; i < n; ++i)
      out[i * len + j] = static_cast<uint8_t>(planes[j * n + i] + (i ? out[(i - 1) * len + j] : 0));
}

size_t predicted_size(const Samples& s) {
  return s.size() == 0 ? 0 : s.cdr_size(0) / 4 + s.bytes.size();
}

// ---- kFrames: camera frames minus the noise their key regenerates ---------------------

// Where a CameraFrame's members sit in its little-endian XCDR1 encoding (found by encoding
// probe frames with the type's own encoder, so they follow the IDL).
struct FrameLayout {
  size_t key = 0, sigma = 0, length = 0, data = 0, layout = 0, width = 0, height = 0;

  FrameLayout() {
    layout = first_difference([](qs_msg_CameraFrame& f) { f.layout = qs_msg_PIXEL_YUV444; });
    width = first_difference([](qs_msg_CameraFrame& f) { f.width = 0x0101; });
    height = first_difference([](qs_msg_CameraFrame& f) { f.height = 0x0101; });
    key = first_difference([](qs_msg_CameraFrame& f) { f.noise_key = 0x0101010101010101ull; });
    sigma = first_difference([](qs_msg_CameraFrame& f) {
      const uint32_t bits = 0x01010101u;
      std::memcpy(&f.noise_sigma, &bits, 4);
    });
    data = encoded([](qs_msg_CameraFrame&) {}).size();  // no pixels: ends with the length
    length = data - 4;
  }
  template <class Set>
  static std::vector<uint8_t> encoded(Set set) {
    qs_msg_CameraFrame f;
    std::memset(&f, 0, sizeof f);
    set(f);
    return dds::cdr_encode(f);
  }
  template <class Set>
  static size_t first_difference(Set set) {
    const std::vector<uint8_t> a = encoded([](qs_msg_CameraFrame&) {}), b = encoded(set);
    size_t i = 0;
    while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
    return i;
  }
};

const FrameLayout& frame_layout() {
  static const FrameLayout layout;
  return layout;
}

// The noise of a frame: its key and sigma's bits, or key 0 when its bytes are no frame of
// this layout (another type, another byte order) or carry no key.
struct FrameNoise {
  uint64_t key = 0;
  uint32_t sigma_bits = 0;
  size_t row = 0;  // bytes per image row of a YUYV frame, 0 if not one
};
FrameNoise frame_noise(const uint8_t* cdr, size_t size) {
  const FrameLayout& l = frame_layout();
  FrameNoise n;
  if (size < l.data || cdr[0] != 0x00 || cdr[1] != 0x01) return n;
  if (load32(cdr + l.length) != size - l.data) return n;
  uint64_t key;
  std::memcpy(&key, cdr + l.key, 8);
  float sigma;
  std::memcpy(&sigma, cdr + l.sigma, 4);
  if (key == 0 || !(sigma > 0)) return n;
  n.key = key;
  n.sigma_bits = load32(cdr + l.sigma);
  uint16_t width, height;
  std::memcpy(&width, cdr + l.width, 2);
  std::memcpy(&height, cdr + l.height, 2);
  if (load32(cdr + l.layout) == qs_msg_PIXEL_YUYV && size - l.data == size_t{width} * height * 2)
    n.row = size_t{width} * 2;
  return n;
}

// The median edge detector of LOCO-I on a YUYV image of `row` bytes per row: each byte
// predicted from its left (a, the same channel: 2 bytes back for Y, 4 for U and V), upper
// (b) and upper-left (c) neighbours: min(a, b) if c >= max(a, b), max(a, b) if c <= min(a,
// b), else a + b - c; the upper one alone in the first pixel pair of a row, the left one
// alone in the first row.
uint8_t med_prediction(const uint8_t* x, size_t j, size_t row) {
  const size_t col = j % row, back = (j & 1) ? 4 : 2;
  if (j < row) return col >= back ? x[j - back] : 0;
  if (col < back) return x[j - row];
  const int a = x[j - back], b = x[j - row], c = x[j - row - back];
  if (c >= std::max(a, b)) return static_cast<uint8_t>(std::min(a, b));
  if (c <= std::min(a, b)) return static_cast<uint8_t>(std::max(a, b));
  return static_cast<uint8_t>(a + b - c);
}
void med_forward(const uint8_t* x, uint8_t* y, size_t len, size_t row) {
  for (size_t j = 0; j < len; ++j) y[j] = static_cast<uint8_t>(x[j] - med_prediction(x, j, row));
}
void med_back(const uint8_t* y, uint8_t* x, size_t len, size_t row) {
  for (size_t j = 0; j < len; ++j) x[j] = static_cast<uint8_t>(y[j] + med_prediction(x, j, row));
}

// The block's noise tables: one per sigma among its frames.
using NoiseTables = std::vector<std::pair<uint32_t, camera_noise::Levels>>;

const camera_noise::Levels* table_of(const NoiseTables& t, uint32_t sigma_bits) {
  for (const auto& [bits, levels] : t)
    if (bits == sigma_bits) return &levels;
  return nullptr;
}

NoiseTables noise_tables(const Samples& s) {
  NoiseTables t;
  for (size_t i = 0; i < s.size(); ++i) {
    const FrameNoise n = frame_noise(s.cdr(i), s.cdr_size(i));
    if (n.key == 0 || table_of(t, n.sigma_bits)) continue;
    float sigma;
    std::memcpy(&sigma, &n.sigma_bits, 4);
    t.emplace_back(n.sigma_bits, camera_noise::noise_levels(sigma));
  }
  return t;
}

void put_tables(std::vector<uint8_t>& out, const NoiseTables& t) {
  put_varint(out, t.size());
  for (const auto& [bits, levels] : t) {
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<uint8_t>(bits >> (8 * b)));
    for (int16_t v : levels) put_varint(out, zigzag(v));
  }
}

NoiseTables get_tables(VarintReader& r) {
  NoiseTables t(r.next());
  if (t.size() > 16) throw CorruptBlock("too many noise tables");
  for (auto& [bits, levels] : t) {
    bits = 0;
    for (int b = 0; b < 4; ++b) bits |= static_cast<uint32_t>(r.next_byte()) << (8 * b);
    for (int16_t& v : levels) {
      const int64_t x = unzigzag(r.next());
      if (x < -255 || x > 255) throw CorruptBlock("a noise level out of range");
      v = static_cast<int16_t>(x);
    }
  }
  return t;
}

// One sample: the bytes before a frame's pixels as they are (so that the decoder reads the
// key where the encoder read it), then the rest minus its noise (when those bytes say it is
// a frame with a key), then minus its prediction: the median edge detector for a keyed
// YUYV frame, else the left neighbour (kPixels).
void frame_forward(const uint8_t* x, uint8_t* y, size_t len, const NoiseTables& t,
                   std::vector<uint8_t>& scratch) {
  const size_t d = std::min(len, frame_layout().data);
  std::memcpy(y, x, d);
  scratch.assign(x + d, x + len);
  const FrameNoise n = frame_noise(x, len);
  if (n.key != 0)
    camera_noise::apply_mod256(n.key, *table_of(t, n.sigma_bits), -1, scratch.data(),
                               scratch.size());
  if (n.row)
    med_forward(scratch.data(), y + d, len - d, n.row);
  else
    pixels_forward(scratch.data(), y + d, len - d);
}

void frame_back(const uint8_t* y, uint8_t* x, size_t len, const NoiseTables& t) {
  const size_t d = std::min(len, frame_layout().data);
  std::memcpy(x, y, d);
  const FrameNoise n = frame_noise(x, len);
  if (n.row)
    med_back(y + d, x + d, len - d, n.row);
  else
    pixels_back(y + d, x + d, len - d);
  if (n.key == 0) return;
  const camera_noise::Levels* levels = table_of(t, n.sigma_bits);
  if (!levels) throw CorruptBlock("a camera frame without its noise table");
  camera_noise::apply_mod256(n.key, *levels, +1, x + d, len - d);
}

// Bytes the CDR of `s` takes in the block by `codec`.
size_t coded_size(const Samples& s, int codec) {
  return codec == kPredicted ? predicted_size(s) : s.bytes.size();
}

void put_cdr(std::vector<uint8_t>& out, const Samples& s, Codec codec) {
  NoiseTables tables;
  if (codec == kFrames) {
    tables = noise_tables(s);
    put_tables(out, tables);
  }
  const size_t base = out.size();
  out.resize(base + coded_size(s, codec));
  uint8_t* dst = out.data() + base;
  if (codec == kColumns && s.size() > 0) {
    const size_t n = s.size(), len = s.cdr_size(0);
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < len; ++j)
        dst[j * n + i] =
            static_cast<uint8_t>(s.bytes[i * len + j] - word_below(s.bytes, i, j, len));
  } else if (codec == kPredicted && s.size() > 0) {
    predicted_forward(s, dst);
  } else if (codec == kPixels || codec == kFrames) {
    std::vector<uint8_t> scratch;
    for (size_t i = 0; i < s.size(); ++i) {
      if (codec == kFrames)
        frame_forward(s.cdr(i), dst + s.offset[i], s.cdr_size(i), tables, scratch);
      else
        pixels_forward(s.cdr(i), dst + s.offset[i], s.cdr_size(i));
    }
  } else {
    std::memcpy(dst, s.bytes.data(), s.bytes.size());
  }
}

void check_one_size(const Samples& s) {
  for (size_t i = 0; i < s.size(); ++i)
    if (s.cdr_size(i) != s.cdr_size(0)) throw CorruptBlock("column block of unequal sample sizes");
}

// `src` holds `n` bytes: the CDR section of a block (after kFrames' tables).
void get_cdr(const uint8_t* src, size_t n, Samples& s, int codec, const NoiseTables& tables) {
  if (codec < kRows || codec > kPredicted)
    throw CorruptBlock("unknown codec " + std::to_string(codec));
  if (codec == kColumns || codec == kPredicted) check_one_size(s);
  if (n != coded_size(s, codec)) throw CorruptBlock("sample sizes do not add up to the block");
  uint8_t* dst = s.bytes.data();
  if (codec == kColumns && s.size() > 0) {
    const size_t count = s.size(), len = s.cdr_size(0);
    // sample by sample: a sample's words need the sample before restored first
    for (size_t i = 0; i < count; ++i)
      for (size_t j = 0; j < len; ++j)
        dst[i * len + j] =
            static_cast<uint8_t>(src[j * count + i] + word_below(s.bytes, i, j, len));
  } else if (codec == kPredicted && s.size() > 0) {
    predicted_back(src, s);
  } else if (codec == kPixels || codec == kFrames) {
    for (size_t i = 0; i < s.size(); ++i) {
      if (codec == kFrames)
        frame_back(src + s.offset[i], dst + s.offset[i], s.cdr_size(i), tables);
      else
        pixels_back(src + s.offset[i], dst + s.offset[i], s.cdr_size(i));
    }
  } else if (codec == kRows) {
    std::memcpy(dst, src, s.bytes.size());
  }
}

}  // namespace

void Samples::add(int64_t s, int64_t source, int64_t reception, const uint8_t* cdr, size_t n) {
  seq.push_back(s);
  source_ns.push_back(source);
  reception_ns.push_back(reception);
  bytes.insert(bytes.end(), cdr, cdr + n);
  offset.push_back(bytes.size());
}

void Samples::clear() {
  seq.clear();
  source_ns.clear();
  reception_ns.clear();
  bytes.clear();
  offset.assign(1, 0);
}

Codec choose_codec(const Samples& s, const std::string& topic) {
  if (s.size() == 0) return kRows;
  const size_t len = s.cdr_size(0);
  if (len >= 16384) return topic == kCameraTopic ? kFrames : kPixels;
  if (len > 4096) return kRows;
  for (size_t i = 1; i < s.size(); ++i)
    if (s.cdr_size(i) != len) return kRows;
  return kPredicted;
}

Encoded encode(const Samples& s, Codec codec, int level) {
  Encoded out;
  out.codec = codec;
  int64_t prev = 0;
  for (int64_t q : s.seq) {
    put_varint(out.seqs, zigzag(q - prev));
    prev = q;
  }
  std::vector<uint8_t> raw;
  raw.reserve(coded_size(s, codec) + 16 * s.size() + 16384);
  for (size_t i = 0; i < s.size(); ++i) put_varint(raw, s.cdr_size(i));
  prev = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    put_varint(raw, zigzag(s.source_ns[i] - prev));
    prev = s.source_ns[i];
  }
  for (size_t i = 0; i < s.size(); ++i) put_varint(raw, zigzag(s.reception_ns[i] - s.source_ns[i]));
  put_cdr(raw, s, codec);
  out.data.resize(ZSTD_compressBound(raw.size()));
  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, level);
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_checksumFlag, 1);
  const size_t n = ZSTD_compress2(cctx, out.data.data(), out.data.size(), raw.data(), raw.size());
  ZSTD_freeCCtx(cctx);
  if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.data.resize(n);
  return out;
}

Encoded encode_smallest(const Samples& s, const std::string& topic, int level) {
  const Codec c = choose_codec(s, topic);
  Encoded best = encode(s, c, level);
  if (c == kPredicted)
    if (Encoded other = encode(s, kColumns, level); other.data.size() < best.data.size())
      best = std::move(other);
  return best;
}

std::vector<int64_t> decode_seqs(const uint8_t* seqs, size_t size, size_t count) {
  std::vector<int64_t> out;
  out.reserve(count);
  VarintReader r(seqs, size);
  int64_t prev = 0;
  for (size_t i = 0; i < count; ++i) out.push_back(prev += unzigzag(r.next()));
  if (r.pos() != seqs + size) throw CorruptBlock("sequence numbers do not match the count");
  return out;
}

Samples decode(int codec, const uint8_t* data, size_t size, const uint8_t* seqs, size_t seqs_size,
               size_t count) {
  if (codec < kRows || codec > kPredicted)
    throw CorruptBlock("unknown codec " + std::to_string(codec));
  const unsigned long long raw_size = ZSTD_getFrameContentSize(data, size);
  if (raw_size == ZSTD_CONTENTSIZE_ERROR || raw_size == ZSTD_CONTENTSIZE_UNKNOWN ||
      raw_size > (size_t{1} << 31))
    throw CorruptBlock("not a zstd frame of known size");
  std::vector<uint8_t> raw(static_cast<size_t>(raw_size));
  thread_local std::unique_ptr<ZSTD_DCtx, size_t (*)(ZSTD_DCtx*)> dctx(ZSTD_createDCtx(),
                                                                       ZSTD_freeDCtx);
  const size_t n = ZSTD_decompressDCtx(dctx.get(), raw.data(), raw.size(), data, size);
  if (ZSTD_isError(n) || n != raw.size())
    throw CorruptBlock(std::string("zstd: ") + (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "short"));
  Samples s;
  s.seq = decode_seqs(seqs, seqs_size, count);
  VarintReader r(raw.data(), raw.size());
  for (size_t i = 0; i < count; ++i) {
    const uint64_t len = r.next();
    if (len > raw.size()) throw CorruptBlock("a sample longer than its block");
    s.offset.push_back(s.offset.back() + len);
  }
  int64_t prev = 0;
  for (size_t i = 0; i < count; ++i) s.source_ns.push_back(prev += unzigzag(r.next()));
  for (size_t i = 0; i < count; ++i) s.reception_ns.push_back(s.source_ns[i] + unzigzag(r.next()));
  const NoiseTables tables = codec == kFrames ? get_tables(r) : NoiseTables{};
  const size_t header = static_cast<size_t>(r.pos() - raw.data());
  const size_t total = s.offset.back();
  const size_t words = codec == kPredicted && count > 0 ? s.offset[1] / 4 : 0;
  if (raw.size() - header != total + words)
    throw CorruptBlock("sample sizes do not add up to the block");
  s.bytes.resize(total);
  get_cdr(raw.data() + header, raw.size() - header, s, codec, tables);
  return s;
}

}  // namespace qs::recording::block
