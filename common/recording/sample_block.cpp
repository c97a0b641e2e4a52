#include "common/recording/sample_block.hpp"

#include <zstd.h>

#include <cstring>
#include <memory>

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

void put_cdr(std::vector<uint8_t>& out, const Samples& s, Codec codec) {
  const size_t base = out.size();
  out.resize(base + s.bytes.size());
  uint8_t* dst = out.data() + base;
  if (codec == kColumns && s.size() > 0) {
    const size_t n = s.size(), len = s.cdr_size(0);
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < len; ++j)
        dst[j * n + i] =
            static_cast<uint8_t>(s.bytes[i * len + j] - word_below(s.bytes, i, j, len));
  } else if (codec == kPixels) {
    for (size_t i = 0; i < s.size(); ++i)
      pixels_forward(s.cdr(i), dst + s.offset[i], s.cdr_size(i));
  } else {
    std::memcpy(dst, s.bytes.data(), s.bytes.size());
  }
}

void get_cdr(const uint8_t* src, Samples& s, int codec) {
  uint8_t* dst = s.bytes.data();
  if (codec == kColumns && s.size() > 0) {
    const size_t n = s.size(), len = s.cdr_size(0);
    for (size_t i = 0; i < n; ++i)
      if (s.cdr_size(i) != len) throw CorruptBlock("column block of unequal sample sizes");
    // sample by sample: a sample's words need the sample before restored first
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < len; ++j)
        dst[i * len + j] = static_cast<uint8_t>(src[j * n + i] + word_below(s.bytes, i, j, len));
  } else if (codec == kPixels) {
    for (size_t i = 0; i < s.size(); ++i)
      pixels_back(src + s.offset[i], dst + s.offset[i], s.cdr_size(i));
  } else if (codec == kRows) {
    std::memcpy(dst, src, s.bytes.size());
  } else {
    throw CorruptBlock("unknown codec " + std::to_string(codec));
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

Codec choose_codec(const Samples& s) {
  if (s.size() == 0) return kRows;
  const size_t len = s.cdr_size(0);
  if (len >= 16384) return kPixels;
  if (len > 4096) return kRows;
  for (size_t i = 1; i < s.size(); ++i)
    if (s.cdr_size(i) != len) return kRows;
  return kColumns;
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
  raw.reserve(s.bytes.size() + 16 * s.size());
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
  const size_t header = static_cast<size_t>(r.pos() - raw.data());
  if (raw.size() - header != s.offset.back())
    throw CorruptBlock("sample sizes do not add up to the block");
  s.bytes.resize(s.offset.back());
  get_cdr(raw.data() + header, s, codec);
  return s;
}

}  // namespace qs::recording::block
