#pragma once
// A thin RAII layer over the SQLite C API for the rosbag2 sqlite3 storage: every failure becomes a
// one-line core::Error naming the database file, so a corrupt or foreign .db3 never escapes as a
// crash or a bare SQLite code.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace ctxmap::bag::sqlite {

class Statement;

class Db {
 public:
  enum class Mode {
    // Never writes beside the file (no -shm/-wal, no locks): bags are read from read-only shares
    // and, by root, from directories whose permissions would not stop SQLite from writing.
    kReadImmutable,
    // Plain read-only open; SQLite may create a -shm file to read a -wal left by a crashed writer.
    kRead,
    kCreate,  // a new database; the file must not exist
  };
  // name: what errors call the file ("" = path), e.g. the .db3.zstd a temporary file came from.
  Db(const std::filesystem::path& path, Mode mode, std::string name = "");
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  const std::filesystem::path& path() const { return path_; }
  const std::string& name() const { return name_; }
  sqlite3* handle() const { return db_; }

  // Runs one or more statements that return no rows.
  void exec(const std::string& sql);
  Statement prepare(const std::string& sql);
  bool has_table(const std::string& table);
  bool has_column(const std::string& table, const std::string& column);
  std::int64_t last_insert_rowid() const;

  // Throws core::Error "<file>: <what>: <sqlite message>".
  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::filesystem::path path_;
  std::string name_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(Db& db, const std::string& sql);
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;

  // Bind indexes are 1-based, as in SQLite. Blobs and text are copied only when transient is true
  // (the default); false requires them to outlive the next step()/reset().
  void bind(int index, std::int64_t value);
  void bind(int index, const std::string& text);
  void bind(int index, std::span<const std::uint8_t> blob, bool transient = true);
  // True when a row is ready, false when done; errors (corruption, I/O) throw.
  bool step();
  void reset();  // ready to step again (bindings kept)

  std::int64_t column_int(int column) const;
  std::string column_text(int column) const;
  // Valid until the next step(), reset() or destruction.
  std::span<const std::uint8_t> column_blob(int column) const;
  bool column_is_null(int column) const;

 private:
  Db* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace ctxmap::bag::sqlite
