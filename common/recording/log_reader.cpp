#include "common/recording/log_reader.hpp"

#include <algorithm>
#include <filesystem>

#include "common/recording/log_format.hpp"

namespace qs::recording {

namespace {
sql::Db open_existing(const std::string& path, bool writable) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw LogError("'" + path + "': no such file");
  if (std::filesystem::is_directory(path, ec)) throw LogError("'" + path + "' is a directory");
  try {
    return sql::Db(path, writable ? sql::Db::Mode::kReadWrite : sql::Db::Mode::kReadOnly);
  } catch (const sql::Error& e) {
    throw LogError("'" + path + "' cannot be opened: " + e.what());
  }
}
}  // namespace

LogReader::LogReader(const std::string& path, bool writable)
    : path_(path), db_(open_existing(path, writable)) {
  std::string version;
  try {
    sql::Stmt q(db_, "SELECT value FROM match WHERE key = ?");
    q.bind(1, std::string(log_format::kKeySchemaVersion));
    if (q.step()) version = q.text_at(0);
  } catch (const sql::Error& e) {
    throw LogError("'" + path + "' is not a quadsoccer recording (" + e.what() + ")");
  }
  if (version.empty() || version.find_first_not_of("0123456789") != std::string::npos)
    throw LogError("'" + path + "' is not a quadsoccer recording");
  if (version.size() > 6 || std::stoi(version) > log_format::kSchemaVersion)
    throw LogError("'" + path + "' has schema version " + version + "; this tool reads up to " +
                   std::to_string(log_format::kSchemaVersion));
  schema_ = std::stoi(version);
  const char* table = schema_ >= log_format::kFirstBlockSchema ? "sample_blocks" : "sample_data";
  sql::Stmt has(db_, "SELECT COUNT(*) FROM sqlite_master WHERE name IN (?, 'streams')");
  has.bind(1, std::string(table));
  has.step();
  if (has.int_at(0) != 2)
    throw LogError("'" + path + "' is not a quadsoccer recording of schema " + version +
                   " (no table " + table + ")");
}

std::map<std::string, std::string> LogReader::match() const {
  std::map<std::string, std::string> out;
  sql::Stmt q(db_, "SELECT key, value FROM match");
  while (q.step()) out[q.text_at(0)] = q.text_at(1);
  return out;
}

std::vector<Stream> LogReader::streams() const {
  std::vector<Stream> out;
  sql::Stmt q(db_, "SELECT id, topic, type_name, partition, writer FROM streams ORDER BY id");
  while (q.step()) {
    Stream s;
    s.id = q.int_at(0);
    s.topic = q.text_at(1);
    s.type_name = q.text_at(2);
    s.partition = q.text_at(3);
    s.writer = q.text_at(4);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<LossRow> LogReader::losses() const {
  std::vector<LossRow> out;
  sql::Stmt has(db_, "SELECT COUNT(*) FROM sqlite_master WHERE name = 'losses'");
  has.step();
  if (has.int_at(0) == 0) return out;
  sql::Stmt q(db_,
              "SELECT topic, partition, writer, cause, first, last, count FROM losses "
              "ORDER BY topic, partition, writer, cause, first");
  while (q.step()) {
    LossRow r{q.text_at(0), q.text_at(1), q.text_at(2),
              q.text_at(3), std::nullopt, static_cast<uint64_t>(q.int_at(6))};
    if (!q.is_null(4))
      r.range = Range{static_cast<uint64_t>(q.int_at(4)), static_cast<uint64_t>(q.int_at(5))};
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<PartitionSummary> LogReader::summary() const {
  std::vector<PartitionSummary> out;
  // per stream first, then merged per partition
  const std::string per_stream =
      schema_ >= log_format::kFirstBlockSchema
          ? "SELECT stream, samples AS n, cdr_bytes AS b, stored_bytes AS z, first_ns AS t0, "
            "last_ns AS t1 FROM stream_samples"
          : "SELECT stream, COUNT(*) AS n, SUM(LENGTH(cdr)) AS b, SUM(LENGTH(cdr)) AS z, "
            "MIN(source_ns) AS t0, MAX(source_ns) AS t1 FROM sample_data GROUP BY stream";
  sql::Stmt q(db_,
              "SELECT s.topic, s.partition, GROUP_CONCAT(DISTINCT s.writer), SUM(n), SUM(b), "
              "MIN(t0), MAX(t1), SUM(z) FROM streams s JOIN (" +
                  per_stream +
                  ") d ON d.stream = s.id "
                  "GROUP BY s.topic, s.partition ORDER BY s.topic, s.partition");
  while (q.step()) {
    PartitionSummary p;
    p.topic = q.text_at(0);
    p.partition = q.text_at(1);
    p.writers = q.text_at(2);
    p.samples = static_cast<uint64_t>(q.int_at(3));
    p.bytes = static_cast<uint64_t>(q.int_at(4));
    p.first_ns = q.int_at(5);
    p.last_ns = q.int_at(6);
    p.stored = static_cast<uint64_t>(q.int_at(7));
    out.push_back(std::move(p));
  }
  return out;
}

void LogReader::visit_rows(const std::string& where, const Visitor& fn) const {
  sql::Stmt q(db_, "SELECT rowid, stream, source_ns, reception_ns, cdr FROM sample_data" + where +
                       " ORDER BY rowid");
  while (q.step()) {
    LoggedSample s;
    s.rowid = q.int_at(0);
    s.stream = q.int_at(1);
    s.source_ns = q.int_at(2);
    s.reception_ns = q.int_at(3);
    s.cdr = q.blob_at(4, s.size);
    if (!fn(s)) return;
  }
}

std::shared_ptr<const block::Samples> LogReader::load_block(int64_t id) const {
  // least recently used first: a hit moves to the back
  for (auto it = cache_.begin(); it != cache_.end(); ++it)
    if (it->first == id) {
      std::rotate(it, it + 1, cache_.end());
      return cache_.back().second;
    }
  sql::Stmt q(db_,
              "SELECT b.codec, b.count, b.seqs, b.data, s.topic FROM sample_blocks b "
              "LEFT JOIN streams s ON s.id = b.stream WHERE b.id = ?");
  q.bind(1, id);
  if (!q.step()) throw LogError("'" + path_ + "': no sample block " + std::to_string(id));
  size_t seqs_size = 0, data_size = 0;
  const uint8_t* seqs = q.blob_at(2, seqs_size);
  const uint8_t* data = q.blob_at(3, data_size);
  try {
    const int64_t count = q.int_at(1);
    if (count <= 0 || count > int64_t{1} << 24) throw block::CorruptBlock("bad sample count");
    auto samples = std::make_shared<const block::Samples>(
        block::decode(static_cast<int>(q.int_at(0)), data, data_size, seqs, seqs_size,
                      static_cast<size_t>(count)));
    constexpr size_t kCached = 64;  // a viewer's seek touches about 20 blocks
    if (cache_.size() >= kCached) cache_.erase(cache_.begin());
    cache_.emplace_back(id, samples);
    return samples;
  } catch (const block::CorruptBlock& e) {
    throw LogError("'" + path_ + "': sample_blocks row " + std::to_string(id) + " (" +
                   (q.is_null(4) ? std::string("no stream") : q.text_at(4)) +
                   ") is damaged: " + e.what());
  }
}

void LogReader::visit_blocks(const std::string& where, const Visitor& fn) const {
  // blocks by their first sample; the tail's samples as one block per stream (id -stream)
  std::vector<std::pair<int64_t, int64_t>> refs;  // first seq, block id
  sql::Stmt q(db_, "SELECT first_seq, id FROM sample_blocks" + where + " ORDER BY first_seq");
  while (q.step()) refs.emplace_back(q.int_at(0), q.int_at(1));
  std::map<int64_t, std::shared_ptr<block::Samples>> tails;
  sql::Stmt t(db_, "SELECT seq, stream, source_ns, reception_ns, cdr FROM sample_tail" + where +
                       " ORDER BY seq");
  while (t.step()) {
    auto& tail = tails[t.int_at(1)];
    if (!tail) {
      tail = std::make_shared<block::Samples>();
      refs.emplace_back(t.int_at(0), -t.int_at(1));
    }
    size_t size = 0;
    const uint8_t* cdr = t.blob_at(4, size);
    tail->add(t.int_at(0), t.int_at(2), t.int_at(3), cdr, size);
  }
  std::stable_sort(refs.begin(), refs.end());
  struct Cursor {
    std::shared_ptr<const block::Samples> samples;
    size_t i;
    int64_t stream;
    int64_t seq() const { return samples->seq[i]; }
  };
  auto later = [](const Cursor& a, const Cursor& b) { return a.seq() > b.seq(); };
  std::vector<Cursor> heap;  // the open blocks, the one with the next sample on top
  sql::Stmt stream_of(db_, "SELECT stream FROM sample_blocks WHERE id = ?");
  for (size_t j = 0; j < refs.size() || !heap.empty();) {
    if (j < refs.size() && (heap.empty() || refs[j].first < heap.front().seq())) {
      const int64_t id = refs[j++].second;
      Cursor c{nullptr, 0, -id};
      if (id < 0) {
        c.samples = tails.at(-id);
      } else {
        c.samples = load_block(id);
        index_block(id, *c.samples);
        stream_of.bind(1, id);
        stream_of.step();
        c.stream = stream_of.int_at(0);
        stream_of.reset();
      }
      heap.push_back(std::move(c));
      std::push_heap(heap.begin(), heap.end(), later);
      continue;
    }
    std::pop_heap(heap.begin(), heap.end(), later);
    Cursor& c = heap.back();
    LoggedSample s{c.seq(),
                   c.stream,
                   c.samples->source_ns[c.i],
                   c.samples->reception_ns[c.i],
                   c.samples->cdr(c.i),
                   c.samples->cdr_size(c.i)};
    if (!fn(s)) return;
    if (++c.i < c.samples->size())
      std::push_heap(heap.begin(), heap.end(), later);
    else
      heap.pop_back();
  }
}

std::string LogReader::stream_ids(const std::vector<std::string>& topics) const {
  std::string ids;
  for (const auto& s : streams())
    if (std::find(topics.begin(), topics.end(), s.topic) != topics.end()) {
      if (!ids.empty()) ids += ',';
      ids += std::to_string(s.id);
    }
  return ids;
}

void LogReader::for_each(const Visitor& fn) const {
  if (schema_ >= log_format::kFirstBlockSchema)
    visit_blocks("", fn);
  else
    visit_rows("", fn);
}

void LogReader::for_each_of(const std::vector<std::string>& topics, const Visitor& fn) const {
  const std::string ids = stream_ids(topics);
  if (ids.empty()) return;
  const std::string where = " WHERE stream IN (" + ids + ")";
  if (schema_ >= log_format::kFirstBlockSchema)
    visit_blocks(where, fn);
  else
    visit_rows(where, fn);
}

void LogReader::index_block(int64_t id, const block::Samples& samples) const {
  if (samples.size() == 0 || samples.seq.back() <= 0 || samples.seq.back() > int64_t{1} << 32)
    return;
  const auto last = static_cast<size_t>(samples.seq.back());
  if (block_of_seq_.size() < last) block_of_seq_.resize(last, 0);
  for (int64_t seq : samples.seq)
    if (seq > 0) block_of_seq_[static_cast<size_t>(seq - 1)] = id;
}

bool LogReader::known_block(int64_t rowid) const {
  return rowid > 0 && static_cast<size_t>(rowid) <= block_of_seq_.size() &&
         block_of_seq_[static_cast<size_t>(rowid - 1)] != 0;
}

void LogReader::index_all_blocks() const {
  sql::Stmt all(db_, "SELECT id, count, seqs FROM sample_blocks");
  while (all.step()) {
    size_t size = 0;
    const uint8_t* seqs = all.blob_at(2, size);
    block::Samples s;
    try {
      s.seq =
          block::decode_seqs(seqs, size, static_cast<size_t>(std::max<int64_t>(0, all.int_at(1))));
    } catch (const block::CorruptBlock& e) {
      throw LogError("'" + path_ + "': sample_blocks row " + std::to_string(all.int_at(0)) +
                     " is damaged: " + e.what());
    }
    std::sort(s.seq.begin(), s.seq.end());
    index_block(all.int_at(0), s);
  }
  index_complete_ = true;
}

bool LogReader::cdr_of(int64_t rowid, std::vector<uint8_t>& cdr) const {
  const bool blocks = schema_ >= log_format::kFirstBlockSchema;
  sql::Stmt q(db_, blocks ? "SELECT cdr FROM sample_tail WHERE seq = ?"
                          : "SELECT cdr FROM sample_data WHERE rowid = ?");
  q.bind(1, rowid);
  if (q.step()) {
    size_t size = 0;
    const uint8_t* p = q.blob_at(0, size);
    cdr.assign(p, p + size);
    return true;
  }
  if (!blocks) return false;
  // the blocks visited so far are indexed already; the others only when a rowid is missing
  if (!known_block(rowid) && !index_complete_) index_all_blocks();
  if (rowid <= 0 || static_cast<size_t>(rowid) > block_of_seq_.size()) return false;
  const int64_t id = block_of_seq_[static_cast<size_t>(rowid - 1)];
  if (id == 0) return false;
  const auto samples = load_block(id);
  const auto it = std::lower_bound(samples->seq.begin(), samples->seq.end(), rowid);
  if (it == samples->seq.end() || *it != rowid) return false;
  const size_t i = static_cast<size_t>(it - samples->seq.begin());
  cdr.assign(samples->cdr(i), samples->cdr(i) + samples->cdr_size(i));
  return true;
}

}  // namespace qs::recording
