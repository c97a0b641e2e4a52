#include "common/dds/cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <bit>
#include <cstdio>
#include <memory>

namespace qs::dds {

namespace {

// Encapsulation identifiers (the header's first two bytes, big-endian) of the plain
// encodings an @final type travels in.
constexpr uint32_t kXcdr1 = 1, kXcdr2 = 2;  // dds_istream_t::m_xcdr_version
constexpr uint16_t kCdrBe = 0x0000, kCdrLe = 0x0001, kCdr2Be = 0x0006, kCdr2Le = 0x0007;

constexpr bool host_is_little_endian() { return std::endian::native == std::endian::little; }

}  // namespace

bool cdr_decode(const dds_topic_descriptor_t* desc, const uint8_t* cdr, size_t size, void* sample,
                std::string* why) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (size < 4) return fail(std::to_string(size) + " bytes, shorter than the encapsulation header");
  if (size - 4 > UINT32_MAX) return fail("sample larger than 4 GB");
  const uint16_t id = static_cast<uint16_t>(cdr[0] << 8 | cdr[1]);
  uint32_t xcdr = 0;
  bool little = false;
  switch (id) {
    case kCdrBe:
      xcdr = kXcdr1;
      break;
    case kCdrLe:
      xcdr = kXcdr1;
      little = true;
      break;
    case kCdr2Be:
      xcdr = kXcdr2;
      break;
    case kCdr2Le:
      xcdr = kXcdr2;
      little = true;
      break;
    default: {
      char b[64];
      std::snprintf(b, sizeof b, "unknown encapsulation 0x%04x", id);
      return fail(b);
    }
  }
  // the options' low two bits: padding bytes at the end
  const size_t padding = cdr[3] & 3u;
  if (size - 4 < padding) return fail("padding longer than the sample");
  const auto payload = static_cast<uint32_t>(size - 4 - padding);
  // normalisation swaps in place and the reader wants 8-byte alignment: work on a copy
  std::unique_ptr<uint64_t[]> buf(new uint64_t[(payload + 7) / 8 + 1]());
  std::memcpy(buf.get(), cdr + 4, payload);
  uint32_t off = 0;
  const bool bswap = little != host_is_little_endian();
  if (!dds_stream_normalize_data(reinterpret_cast<char*>(buf.get()), &off, payload, bswap, xcdr,
                                 desc->m_ops))
    return fail("bytes are not a valid " + std::string(desc->m_typename) +
                " (truncated or corrupt)");
  dds_istream_t is{reinterpret_cast<const unsigned char*>(buf.get()), payload, 0, xcdr};
  dds_stream_read(&is, static_cast<char*>(sample), desc->m_ops);
  return true;
}

void cdr_free(const dds_topic_descriptor_t* desc, void* sample) {
  dds_stream_free_sample(sample, desc->m_ops);
}

std::vector<uint8_t> cdr_encode(const dds_topic_descriptor_t* desc, const void* sample) {
  dds_ostreamLE_t os;
  dds_ostreamLE_init(&os, 0, kXcdr1);
  dds_stream_writeLE(&os, static_cast<const char*>(sample), desc->m_ops);
  std::vector<uint8_t> out(4 + os.x.m_index);
  out[0] = 0x00;
  out[1] = 0x01;  // CDR_LE
  std::memcpy(out.data() + 4, os.x.m_buffer, os.x.m_index);
  dds_ostreamLE_fini(&os);
  return out;
}

}  // namespace qs::dds
