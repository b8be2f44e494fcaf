#include "ctxmap/bag/sqlite_db.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <cctype>

#include "ctxmap/core/error.hpp"

namespace fs = std::filesystem;

namespace ctxmap::bag::sqlite {

namespace {

// A file: URI for the path. Everything but unreserved characters and '/' is percent-encoded, so
// names holding '?', '#' or '%' still name the file and never set URI parameters.
std::string file_uri(const fs::path& path) {
  std::string out = "file:";
  for (const unsigned char c : fs::absolute(path).string()) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("%{:02X}", c);
    }
  }
  return out;
}

}  // namespace

Db::Db(const fs::path& path, Mode mode, std::string name)
    : path_(path), name_(name.empty() ? path.string() : std::move(name)) {
  std::string uri;
  int flags = SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX;
  switch (mode) {
    case Mode::kReadImmutable:
      uri = file_uri(path) + "?immutable=1";
      flags |= SQLITE_OPEN_READONLY;
      break;
    case Mode::kRead:
      uri = file_uri(path) + "?mode=ro";
      flags |= SQLITE_OPEN_READONLY;
      break;
    case Mode::kCreate:
      if (fs::exists(path)) throw core::Error("already exists", {name_, 0, ""});
      uri = file_uri(path);
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
  }
  if (mode != Mode::kCreate && !fs::is_regular_file(path)) {
    throw core::Error(fs::exists(path) ? "not a regular file" : "no such file", {name_, 0, ""});
  }
  const int rc = sqlite3_open_v2(uri.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw core::Error("cannot open sqlite3 database: " + message, {name_, 0, ""});
  }
  sqlite3_extended_result_codes(db_, 1);
}

Db::~Db() {
  sqlite3_close_v2(db_);
}

void Db::fail(const std::string& what) const {
  throw core::Error(what + ": " + sqlite3_errmsg(db_), {name_, 0, ""});
}

void Db::exec(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw core::Error(text, {name_, 0, ""});
  }
}

Statement Db::prepare(const std::string& sql) {
  return Statement(*this, sql);
}

bool Db::has_table(const std::string& table) {
  Statement s(*this, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?");
  s.bind(1, table);
  return s.step();
}

bool Db::has_column(const std::string& table, const std::string& column) {
  // pragma_table_info takes the table name as a bound value, so no name is ever spliced into SQL.
  Statement s(*this, "SELECT 1 FROM pragma_table_info(?) WHERE name = ?");
  s.bind(1, table);
  s.bind(2, column);
  return s.step();
}

std::int64_t Db::last_insert_rowid() const {
  return sqlite3_last_insert_rowid(db_);
}

Statement::Statement(Db& db, const std::string& sql) : db_(&db) {
  if (sqlite3_prepare_v2(db.handle(), sql.c_str(), static_cast<int>(sql.size()), &stmt_, nullptr) !=
      SQLITE_OK) {
    db.fail("cannot query the database");
  }
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

Statement::Statement(Statement&& other) noexcept : db_(other.db_), stmt_(other.stmt_) {
  other.stmt_ = nullptr;
}

void Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) db_->fail("cannot bind a value");
}

void Statement::bind(int index, const std::string& text) {
  if (sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8) !=
      SQLITE_OK) {
    db_->fail("cannot bind a text");
  }
}

void Statement::bind(int index, std::span<const std::uint8_t> blob, bool transient) {
  // A zero-length blob with a null pointer would bind NULL, which NOT NULL columns reject.
  static const std::uint8_t kEmpty = 0;
  const void* data = blob.empty() ? &kEmpty : blob.data();
  if (sqlite3_bind_blob64(stmt_, index, data, blob.size(),
                          transient ? SQLITE_TRANSIENT : SQLITE_STATIC) != SQLITE_OK) {
    db_->fail("cannot bind a blob of " + std::to_string(blob.size()) + " bytes");
  }
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_->fail("cannot read");
}

void Statement::reset() {
  sqlite3_reset(stmt_);
}

std::int64_t Statement::column_int(int column) const {
  return sqlite3_column_int64(stmt_, column);
}

std::string Statement::column_text(int column) const {
  const auto* text = sqlite3_column_text(stmt_, column);
  if (!text) return "";
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

std::span<const std::uint8_t> Statement::column_blob(int column) const {
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  if (!data || size <= 0) return {};
  return {data, static_cast<std::size_t>(size)};
}

bool Statement::column_is_null(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

}  // namespace ctxmap::bag::sqlite
