#include "common/recording/log_export.hpp"

#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "common/recording/decoded_tables.hpp"
#include "common/recording/log_format.hpp"
#include "common/recording/mcap_writer.hpp"

namespace qs::recording {

namespace {

// A CSV field: quoted when it holds a separator, a quote or a line break (RFC 4180).
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

class CsvSink : public RowSink {
 public:
  CsvSink(const std::string& dir, CsvExport& result) : result_(result) {
    for (const DecodedTable& t : decoded_tables()) {
      paths_.push_back((std::filesystem::path(dir) / (t.name + ".csv")).string());
      files_.push_back(std::make_unique<std::ofstream>(paths_.back(), std::ios::trunc));
      std::ofstream& f = *files_.back();
      if (!f) throw ExportError("'" + paths_.back() + "' cannot be written");
      for (size_t i = 0; i < t.columns.size(); ++i) f << (i ? "," : "") << t.columns[i].name;
      f << "\n";
      result_.rows[t.name + ".csv"] = 0;
    }
  }
  void row(size_t table, const std::vector<Cell>& cells) override {
    std::ofstream& f = *files_[table];
    for (size_t i = 0; i < cells.size(); ++i) f << (i ? "," : "") << csv_field(cell_text(cells[i]));
    f << "\n";
    ++result_.rows[decoded_tables()[table].name + ".csv"];
  }
  void close() {
    for (size_t i = 0; i < files_.size(); ++i) {
      files_[i]->close();
      if (!*files_[i]) throw ExportError("'" + paths_[i] + "': write failed (disk full?)");
    }
  }

 private:
  CsvExport& result_;
  std::vector<std::string> paths_;
  std::vector<std::unique_ptr<std::ofstream>> files_;
};

}  // namespace

CsvExport export_csv(const LogReader& log, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw ExportError("'" + dir + "' cannot be created as a directory" +
                      (ec ? ": " + ec.message() : std::string()));
  CsvExport result;
  CsvSink sink(dir, result);
  result.undecodable = decode_samples(log, sink).undecodable;
  sink.close();
  return result;
}

McapExport export_mcap(const LogReader& log, const std::string& path) {
  const auto match = log.match();
  const auto idl = match.find(log_format::kKeyIdl);
  if (idl == match.end() || idl->second.empty())
    throw ExportError("'" + log.path() + "' holds no IDL text: no schemas for MCAP");
  try {
    const auto version = match.find(log_format::kKeyVersion);
    McapWriter out(path, "", "quadsoccer " + (version == match.end() ? "?" : version->second));
    std::map<std::string, uint16_t> schema_of;  // by type name
    std::map<int64_t, uint16_t> channel_of;     // by stream id
    for (const Stream& s : log.streams()) {
      auto [it, fresh] = schema_of.try_emplace(s.type_name, 0);
      if (fresh) it->second = out.add_schema(s.type_name, "omgidl", idl->second);
      const std::string topic = (s.partition.empty() ? "" : s.partition + "/") + s.topic;
      channel_of[s.id] = out.add_channel(
          it->second, topic, "cdr",
          {{"dds_topic", s.topic}, {"partition", s.partition}, {"writer", s.writer}});
    }
    log.for_each([&](const LoggedSample& sample) {
      out.add_message(channel_of.at(sample.stream), static_cast<uint64_t>(sample.reception_ns),
                      static_cast<uint64_t>(sample.source_ns), sample.cdr, sample.size);
      return true;
    });
    out.finish();
    return {schema_of.size(), channel_of.size(), out.messages(), out.chunks()};
  } catch (const std::runtime_error& e) {
    throw ExportError(e.what());
  }
}

}  // namespace qs::recording
