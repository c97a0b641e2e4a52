#include "common/recording/mcap_writer.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace qs::recording {

namespace {

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
constexpr char kMagic[] = "\x89MCAP0\r\n";  // 8 bytes

// Little-endian primitives of the format, appended to a byte string.
struct Bytes {
  std::string b;
  Bytes& u8(uint8_t v) {
    b.push_back(static_cast<char>(v));
    return *this;
  }
  template <class T>
  Bytes& le(T v) {
    for (size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    return *this;
  }
  Bytes& u16(uint16_t v) { return le(v); }
  Bytes& u32(uint32_t v) { return le(v); }
  Bytes& u64(uint64_t v) { return le(v); }
  Bytes& str(const std::string& s) {  // uint32 length, then the bytes
    u32(static_cast<uint32_t>(s.size()));
    b += s;
    return *this;
  }
  Bytes& raw(const std::string& s) {
    b += s;
    return *this;
  }
};

// opcode, uint64 length, content
std::string record(Opcode op, const std::string& content) {
  Bytes r;
  r.u8(op).u64(content.size()).raw(content);
  return std::move(r.b);
}

const std::array<uint32_t, 256>& crc_table() {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

uint32_t crc32_of(const std::string& s) {
  return crc32_update(0xFFFFFFFFu, s.data(), s.size()) ^ 0xFFFFFFFFu;
}

}  // namespace

uint32_t crc32_update(uint32_t crc, const void* data, size_t size) {
  const auto& t = crc_table();
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < size; ++i) crc = t[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return crc;
}

McapWriter::McapWriter(const std::string& path, const std::string& profile,
                       const std::string& library, size_t chunk_bytes)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc), chunk_bytes_(chunk_bytes) {
  if (!out_) throw std::runtime_error("'" + path + "' cannot be written");
  write(std::string(kMagic, 8));
  Bytes h;
  h.str(profile).str(library);
  write(record(kHeader, h.b));
}

std::string McapWriter::schema_record(uint16_t id) const { return schemas_[id - 1]; }

std::string McapWriter::channel_record(uint16_t id) const {
  const Channel& c = channels_[id - 1];
  Bytes meta;
  for (const auto& [k, v] : c.metadata) meta.str(k).str(v);
  Bytes r;
  r.u16(id).u16(c.schema_id).str(c.topic).str(c.encoding).str(meta.b);
  return record(kChannel, r.b);
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                const std::string& data) {
  flush_chunk();  // schemas and channels go between chunks, before their first message
  const auto id = static_cast<uint16_t>(schemas_.size() + 1);
  Bytes r;
  r.u16(id).str(name).str(encoding).str(data);
  schemas_.push_back(record(kSchema, r.b));
  write(schemas_.back());
  return id;
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  flush_chunk();
  channels_.push_back(Channel{schema_id, topic, message_encoding, metadata});
  const auto id = static_cast<uint16_t>(channels_.size());
  write(channel_record(id));
  return id;
}

void McapWriter::add_message(uint16_t channel_id, uint64_t log_time, uint64_t publish_time,
                             const uint8_t* data, size_t size) {
  Channel& c = channels_.at(channel_id - 1);
  Bytes m;
  m.u16(channel_id).u32(++c.sequence).u64(log_time).u64(publish_time);
  m.b.append(reinterpret_cast<const char*>(data), size);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  chunk_ += record(kMessage, m.b);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  start_time_ = std::min(start_time_, log_time);
  end_time_ = std::max(end_time_, log_time);
  ++c.count;
  ++message_count_;
  if (chunk_.size() >= chunk_bytes_) flush_chunk();
}

void McapWriter::write(const std::string& bytes, bool data_section) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (data_section) data_crc_ = crc32_update(data_crc_, bytes.data(), bytes.size());
  position_ += bytes.size();
}

// The open chunk (uncompressed, with its CRC), then one message index per channel in it.
void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ix{chunk_start_, chunk_end_, position_, 0, 0, chunk_.size(), {}};
  Bytes c;
  c.u64(chunk_start_).u64(chunk_end_).u64(chunk_.size()).u32(crc32_of(chunk_)).str("");
  c.u64(chunk_.size()).raw(chunk_);
  const std::string chunk = record(kChunk, c.b);
  write(chunk);
  ix.length = chunk.size();
  const uint64_t indexes_start = position_;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Bytes m;
    m.u16(channel).u32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) m.u64(time).u64(offset);
    ix.index_offsets[channel] = position_;
    write(record(kMessageIndex, m.b));
  }
  ix.index_length = position_ - indexes_start;
  chunk_indexes_.push_back(std::move(ix));
  chunk_.clear();
  chunk_index_.clear();
  chunk_start_ = UINT64_MAX;
  chunk_end_ = 0;
}

void McapWriter::finish() {
  if (finished_) return;
  finished_ = true;
  flush_chunk();
  Bytes end;
  end.u32(data_crc_ ^ 0xFFFFFFFFu);
  write(record(kDataEnd, end.b), false);

  // the summary: each group's offset and length for the summary offsets
  const uint64_t summary_start = position_;
  uint32_t summary_crc = 0xFFFFFFFFu;
  std::vector<std::tuple<Opcode, uint64_t, uint64_t>> groups;
  auto group = [&](Opcode op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const uint64_t start = position_;
    for (const auto& r : records) {
      write(r, false);
      summary_crc = crc32_update(summary_crc, r.data(), r.size());
    }
    groups.emplace_back(op, start, position_ - start);
  };
  group(kSchema, schemas_);
  std::vector<std::string> channels;
  for (size_t i = 1; i <= channels_.size(); ++i)
    channels.push_back(channel_record(static_cast<uint16_t>(i)));
  group(kChannel, channels);
  Bytes st;
  st.u64(message_count_).u16(static_cast<uint16_t>(schemas_.size()));
  st.u32(static_cast<uint32_t>(channels_.size())).u32(0).u32(0);
  st.u32(static_cast<uint32_t>(chunk_indexes_.size()));
  st.u64(message_count_ ? start_time_ : 0).u64(message_count_ ? end_time_ : 0);
  Bytes counts;
  for (size_t i = 0; i < channels_.size(); ++i)
    counts.u16(static_cast<uint16_t>(i + 1)).u64(channels_[i].count);
  st.str(counts.b);
  group(kStatistics, {record(kStatistics, st.b)});
  std::vector<std::string> indexes;
  for (const ChunkIndex& ix : chunk_indexes_) {
    Bytes r, offsets;
    for (const auto& [channel, offset] : ix.index_offsets) offsets.u16(channel).u64(offset);
    r.u64(ix.start_time).u64(ix.end_time).u64(ix.offset).u64(ix.length).str(offsets.b);
    r.u64(ix.index_length).str("").u64(ix.records_size).u64(ix.records_size);
    indexes.push_back(record(kChunkIndex, r.b));
  }
  group(kChunkIndex, indexes);

  const uint64_t offsets_start = position_;
  for (const auto& [op, start, length] : groups) {
    Bytes o;
    o.u8(op).u64(start).u64(length);
    const std::string r = record(kSummaryOffset, o.b);
    write(r, false);
    summary_crc = crc32_update(summary_crc, r.data(), r.size());
  }
  // the footer's CRC covers the summary, the summary offsets and the footer up to itself
  Bytes footer;
  footer.u8(kFooter).u64(20).u64(summary_start).u64(offsets_start);
  summary_crc = crc32_update(summary_crc, footer.b.data(), footer.b.size()) ^ 0xFFFFFFFFu;
  footer.u32(summary_crc);
  write(footer.b, false);
  write(std::string(kMagic, 8), false);
  out_.flush();
  if (!out_) throw std::runtime_error("'" + path_ + "': write failed (disk full?)");
}

}  // namespace qs::recording
