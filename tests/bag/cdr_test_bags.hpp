#pragma once
// Direct readers of the real rosbag2 test bags for the CDR tests, independent of the bag module's
// container readers: rosbag2 sqlite3 tables through the sqlite3 C API, and the Schema records of an
// MCAP file (top level and inside chunks).
#include <sqlite3.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "ctxmap/bag/compression.hpp"

namespace ctxmap::bag::test {

inline std::filesystem::path rosbag2_data() {
  return std::filesystem::path(CTXMAP_SHARED_DATA_DIR) / "rosbag2";
}

struct Db3Message {
  std::string topic;
  std::string type;
  std::int64_t timestamp = 0;
  std::vector<std::uint8_t> data;
};

// Every message of a rosbag2 .db3 file, in id order, with its topic's name and type.
inline std::vector<Db3Message> read_db3(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw std::runtime_error("cannot open " + file.string());
  }
  const char* sql =
      "SELECT topics.name, topics.type, messages.timestamp, messages.data FROM messages "
      "JOIN topics ON messages.topic_id = topics.id ORDER BY messages.id";
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr) != SQLITE_OK) {
    const std::string e = sqlite3_errmsg(db);
    sqlite3_close(db);
    throw std::runtime_error(file.string() + ": " + e);
  }
  std::vector<Db3Message> out;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    Db3Message m;
    m.topic = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    m.type = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 1));
    m.timestamp = sqlite3_column_int64(stmt, 2);
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt, 3));
    m.data.assign(blob, blob + sqlite3_column_bytes(stmt, 3));
    out.push_back(std::move(m));
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return out;
}

struct McapSchema {
  std::string encoding;  // "ros2msg"
  std::string data;
};

namespace detail {

template <class T>
T get(const std::vector<std::uint8_t>& b, std::size_t& at) {
  if (at + sizeof(T) > b.size()) throw std::runtime_error("truncated MCAP record");
  T v;
  std::memcpy(&v, b.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

inline std::string get_string(const std::vector<std::uint8_t>& b, std::size_t& at) {
  const auto n = get<std::uint32_t>(b, at);
  if (at + n > b.size()) throw std::runtime_error("truncated MCAP string");
  std::string s(reinterpret_cast<const char*>(b.data() + at), n);
  at += n;
  return s;
}

// Walks records (opcode u8, length u64, body) from `at`; Schema (0x03) records are collected,
// Chunk (0x06) records are decompressed and walked.
inline void walk(const std::vector<std::uint8_t>& b, std::size_t at,
                 std::map<std::string, McapSchema>& out) {
  while (at + 9 <= b.size()) {
    const std::uint8_t op = b[at];
    std::size_t p = at + 1;
    const auto len = get<std::uint64_t>(b, p);
    if (len > b.size() - p) break;
    const std::vector<std::uint8_t> body(b.begin() + static_cast<std::ptrdiff_t>(p),
                                         b.begin() + static_cast<std::ptrdiff_t>(p + len));
    std::size_t q = 0;
    if (op == 0x03) {
      get<std::uint16_t>(body, q);
      const std::string name = get_string(body, q);
      McapSchema s;
      s.encoding = get_string(body, q);
      s.data = get_string(body, q);
      out.emplace(name, std::move(s));
    } else if (op == 0x06) {
      q = 16;
      const auto size = get<std::uint64_t>(body, q);
      q += 4;  // crc
      const std::string compression = get_string(body, q);
      const auto n = get<std::uint64_t>(body, q);
      const std::vector<std::uint8_t> records(body.begin() + static_cast<std::ptrdiff_t>(q),
                                              body.begin() + static_cast<std::ptrdiff_t>(q + n));
      walk(decompress(compression_from_string(compression), records, size), 0, out);
    }
    at = p + len;
  }
}

}  // namespace detail

// The schemas (by type name) of an MCAP file.
inline std::map<std::string, McapSchema> read_mcap_schemas(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  std::map<std::string, McapSchema> out;
  detail::walk(bytes, 8, out);  // after the magic
  return out;
}

}  // namespace ctxmap::bag::test
