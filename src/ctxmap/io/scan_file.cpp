#include "ctxmap/io/scan_file.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <fstream>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/csv.hpp"

namespace fs = std::filesystem;

namespace ctxmap::io {

namespace {

constexpr std::string_view kScanMagic = "CTXSCAN1";
constexpr std::string_view kBeamMagic = "CTXBEAM1";
constexpr std::size_t kHeaderSize = 8 + 4;

[[noreturn]] void fail(const std::string& name, const std::string& message, int line = 0,
                       const std::string& field = "") {
  throw core::Error(message, {name, line, field});
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
std::uint32_t get_u32(const char* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t{static_cast<unsigned char>(p[i])} << (8 * i);
  return v;
}

std::string encode_header(std::string_view magic, std::size_t count, const std::string& what) {
  if (count > 0xFFFFFFFFu) throw core::Error(what + " has too many values for the file format");
  std::string out(magic);
  put_u32(out, static_cast<std::uint32_t>(count));
  return out;
}

// Checks magic and that the size matches the count exactly, so a truncated file or one with
// trailing bytes is caught before anything is allocated from a corrupt count.
std::size_t decode_header(std::string_view bytes, std::string_view magic, std::size_t value_size,
                          const std::string& name, const char* kind) {
  if (bytes.size() < kHeaderSize) {
    if (bytes.size() >= magic.size() && bytes.substr(0, magic.size()) != magic)
      fail(name, fmt::format("not a {} file (bad magic, expected \"{}\")", kind, magic));
    fail(name, fmt::format("truncated {} file ({} bytes, the header alone is {})", kind,
                           bytes.size(), kHeaderSize));
  }
  if (bytes.substr(0, magic.size()) != magic)
    fail(name, fmt::format("not a {} file (bad magic, expected \"{}\")", kind, magic));
  const std::size_t count = get_u32(bytes.data() + magic.size());
  const std::size_t expected = kHeaderSize + count * value_size;
  if (bytes.size() < expected)
    fail(name, fmt::format("truncated {} file: header says {} values ({} bytes), file has {} bytes",
                           kind, count, expected, bytes.size()));
  if (bytes.size() > expected)
    fail(name, fmt::format("{} file has {} unexpected bytes after its {} values", kind,
                           bytes.size() - expected, count));
  return count;
}

// Reads just enough of a binary file to validate its header against the file size.
std::size_t peek_count(const fs::path& path, std::string_view magic, std::size_t value_size,
                       const char* kind) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(name, "cannot open file");
  char head[kHeaderSize];
  in.read(head, kHeaderSize);
  const auto got = static_cast<std::size_t>(in.gcount());
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) fail(name, "cannot read file size: " + ec.message());
  if (got < kHeaderSize) decode_header(std::string_view(head, got), magic, value_size, name, kind);
  std::string_view h(head, kHeaderSize);
  if (h.substr(0, magic.size()) != magic)
    fail(name, fmt::format("not a {} file (bad magic, expected \"{}\")", kind, magic));
  const std::size_t count = get_u32(head + magic.size());
  const std::size_t expected = kHeaderSize + count * value_size;
  if (size < expected)
    fail(name, fmt::format("truncated {} file: header says {} values ({} bytes), file has {} bytes",
                           kind, count, expected, size));
  if (size > expected)
    fail(name, fmt::format("{} file has {} unexpected bytes after its {} values", kind,
                           size - expected, count));
  return count;
}

bool is_csv(const fs::path& path) {
  return path.extension() == ".csv";
}
bool is_binary(const fs::path& path) {
  return path.extension() == ".scan";
}

[[noreturn]] void fail_extension(const fs::path& path) {
  fail(path.string(),
       "unknown scan file extension '" + path.extension().string() + "' (expected .scan or .csv)");
}

}  // namespace

std::string encode_scan_binary(const std::vector<float>& ranges) {
  std::string out = encode_header(kScanMagic, ranges.size(), "scan");
  out.reserve(kHeaderSize + 4 * ranges.size());
  for (float r : ranges) put_u32(out, std::bit_cast<std::uint32_t>(r));
  return out;
}

std::string encode_scan_csv(const std::vector<float>& ranges) {
  std::string out;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    if (i) out += ',';
    out += format_float(ranges[i]);
  }
  return out + "\n";
}

std::vector<float> decode_scan_binary(std::string_view bytes, const std::string& name) {
  const std::size_t n = decode_header(bytes, kScanMagic, 4, name, "ctxmap scan");
  std::vector<float> ranges(n);
  for (std::size_t i = 0; i < n; ++i)
    ranges[i] = std::bit_cast<float>(get_u32(bytes.data() + kHeaderSize + 4 * i));
  return ranges;
}

std::vector<float> decode_scan_csv(std::string_view text, const std::string& name) {
  if (text.ends_with('\n')) text.remove_suffix(1);
  if (text.ends_with('\r')) text.remove_suffix(1);
  const std::size_t nl = text.find('\n');
  if (nl != std::string_view::npos)
    fail(name, "a CSV scan is one line of ranges; found a second line", 2);
  std::vector<float> ranges;
  if (text.empty()) return ranges;
  const auto fields = split_csv_line(text, {name, 1, ""});
  ranges.reserve(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const auto v = parse_float(fields[i]);
    if (!v)
      fail(name, "expected a range (number, nan or inf), got '" + fields[i].substr(0, 40) + "'", 1,
           fmt::format("beam[{}]", i));
    ranges.push_back(*v);
  }
  return ranges;
}

std::string encode_beam_ids(const std::vector<std::uint16_t>& ids) {
  std::string out = encode_header(kBeamMagic, ids.size(), "beam id list");
  out.reserve(kHeaderSize + 2 * ids.size());
  for (std::uint16_t id : ids) {
    out += static_cast<char>(id & 0xFF);
    out += static_cast<char>(id >> 8);
  }
  return out;
}

std::vector<std::uint16_t> decode_beam_ids(std::string_view bytes, const std::string& name) {
  const std::size_t n = decode_header(bytes, kBeamMagic, 2, name, "ctxmap beam id");
  std::vector<std::uint16_t> ids(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + kHeaderSize + 2 * i);
    ids[i] = static_cast<std::uint16_t>(p[0] | (p[1] << 8));
  }
  return ids;
}

void write_scan_binary(const fs::path& path, const std::vector<float>& ranges) {
  write_file(path, encode_scan_binary(ranges));
}

void write_scan_csv(const fs::path& path, const std::vector<float>& ranges) {
  write_file(path, encode_scan_csv(ranges));
}

std::vector<float> read_scan(const fs::path& path) {
  if (is_binary(path)) return decode_scan_binary(read_file(path), path.string());
  if (is_csv(path)) return decode_scan_csv(read_file(path), path.string());
  fail_extension(path);
}

std::size_t read_scan_size(const fs::path& path) {
  if (is_binary(path)) return peek_count(path, kScanMagic, 4, "ctxmap scan");
  // A CSV scan has no header; parse it all so a bad value is reported on open, not mid-run.
  if (is_csv(path)) return read_scan(path).size();
  fail_extension(path);
}

void write_beam_ids(const fs::path& path, const std::vector<std::uint16_t>& ids) {
  write_file(path, encode_beam_ids(ids));
}

std::vector<std::uint16_t> read_beam_ids(const fs::path& path) {
  return decode_beam_ids(read_file(path), path.string());
}

std::size_t read_beam_count(const fs::path& path) {
  return peek_count(path, kBeamMagic, 2, "ctxmap beam id");
}

}  // namespace ctxmap::io
