// A thin RAII layer over SQLite3 for the recording: a connection and prepared statements.
// Every failing call throws sql::Error carrying SQLite's message.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace qs::recording::sql {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One connection. Move-only.
class Db {
 public:
  enum class Mode { kCreate, kReadOnly, kReadWrite };
  // kCreate creates the file if needed; kReadOnly and kReadWrite fail unless it exists.
  Db(const std::string& path, Mode mode);
  Db(Db&& other) noexcept : db_(other.db_) { other.db_ = nullptr; }
  Db& operator=(Db&&) = delete;
  Db(const Db&) = delete;
  ~Db();
  sqlite3* get() const { return db_; }
  // Runs one or more statements without results.
  void exec(const std::string& sql) const;

 private:
  sqlite3* db_ = nullptr;
};

// A prepared statement. Bind indexes start at 1, column indexes at 0.
class Stmt {
 public:
  Stmt(const Db& db, const std::string& sql);
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  ~Stmt();
  Stmt& bind(int i, int64_t v);
  Stmt& bind(int i, const std::string& v);
  Stmt& bind(int i, double v);
  Stmt& bind_blob(int i, const void* data, size_t size);
  Stmt& bind_null(int i);
  // Steps once: true while a row is available, false when done.
  bool step();
  // Runs a statement that returns no rows, then resets it for reuse.
  void run();
  void reset();

  bool is_null(int col) const;
  int64_t int_at(int col) const;
  double real_at(int col) const;
  std::string text_at(int col) const;
  const uint8_t* blob_at(int col, size_t& size) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace qs::recording::sql
