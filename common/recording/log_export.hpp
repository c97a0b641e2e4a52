// A recording exported for standard tools (docs/recording.md):
//   CSV:  one file per decoded table (decoded_tables.hpp) in a directory, a header row of
//         the column names, then the rows in recording order (RFC 4180 quoting);
//   MCAP: one schema per recorded type (encoding "omgidl": the IDL text the recording
//         holds, so the file is as self-describing as the log), one channel per recorded
//         stream (topic "<partition>/<topic>", message encoding "cdr"), every sample as a
//         message (the CDR as recorded, encapsulation header first; log time = reception,
//         publish time = the writer's stamp), in uncompressed chunks with indexes.
//
// Reads: a recording (LogReader), every sample once. Writes: the files named; nothing else.
// Cost: one pass over sample_data (CSV: plus decoding each sample).
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include "common/recording/log_reader.hpp"

namespace qs::recording {

// An export that cannot be written; the message names the path.
class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CsvExport {
  std::map<std::string, uint64_t> rows;  // per file name ("ground_truth.csv")
  uint64_t undecodable = 0;
};
// Creates `dir` if needed and writes <table>.csv for every decoded table (a header only for
// a table without rows). Throws ExportError.
CsvExport export_csv(const LogReader& log, const std::string& dir);

struct McapExport {
  uint64_t schemas = 0, channels = 0, messages = 0, chunks = 0;
};
// Writes the recording as MCAP to `path` (replaced). Throws ExportError.
McapExport export_mcap(const LogReader& log, const std::string& path);

}  // namespace qs::recording
