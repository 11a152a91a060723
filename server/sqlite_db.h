#pragma once
/// A thin RAII layer over SQLite's C API: a connection, prepared
/// statements with typed binds and columns, and transactions. Every error
/// is a StoreError carrying SQLite's message and the statement it came from.
#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tessera::server {

/// The data directory or its database cannot be used (corrupt, unwritable,
/// full, locked, of another schema).
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SqliteDb;

class Statement {
 public:
  Statement(SqliteDb& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// Binds by 1-based position; returns *this to chain.
  Statement& bind(int i, int64_t v);
  Statement& bind(int i, double v);
  Statement& bind(int i, std::string_view v);
  Statement& bind(int i, std::span<const uint8_t> blob);
  Statement& bind(int i, std::nullopt_t);
  Statement& bind(int i, const std::optional<double>& v) { return v ? bind(i, *v) : bind(i, std::nullopt); }
  Statement& bind(int i, int v) { return bind(i, int64_t(v)); }
  Statement& bind(int i, const char* v) { return bind(i, std::string_view(v)); }
  Statement& bind(int i, const std::string& v) { return bind(i, std::string_view(v)); }
  /// Text, or NULL when it is empty: for the columns where "" means none.
  Statement& bind_text_or_null(int i, std::string_view v) { return v.empty() ? bind(i, std::nullopt) : bind(i, v); }

  /// Runs to the next row: true while there is one, false when done.
  bool step();
  /// step() for a statement that returns no rows; then resets it for reuse.
  void run();
  void reset();

  [[nodiscard]] bool is_null(int col) const;
  [[nodiscard]] int64_t int64(int col) const;
  [[nodiscard]] double real(int col) const;
  [[nodiscard]] std::optional<double> optional_real(int col) const;
  [[nodiscard]] std::string text(int col) const;
  [[nodiscard]] std::vector<uint8_t> blob(int col) const;

 private:
  [[noreturn]] void fail(int rc) const;

  SqliteDb& db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
};

class SqliteDb {
 public:
  /// Opens (creating it if need be) the database file; StoreError naming
  /// `path` when it cannot be opened or is not a database.
  explicit SqliteDb(const std::string& path);
  ~SqliteDb();
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;

  /// Runs one or more statements that return no rows.
  void exec(std::string_view sql);
  [[nodiscard]] int64_t changes() const;
  [[nodiscard]] sqlite3* handle() const { return db_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// "<path>: <sqlite message>" for the last error.
  [[nodiscard]] std::string error_message() const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

/// BEGIN IMMEDIATE … COMMIT; rolls back when left without commit().
class Transaction {
 public:
  explicit Transaction(SqliteDb& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  SqliteDb& db_;
  bool done_ = false;
};

}  // namespace tessera::server
