#include "ctxmap/io/csv.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ctxmap::io {

namespace {

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

// Shows a cell in an error message without flooding the terminal with a corrupted binary line.
std::string quote_for_message(std::string_view text) {
  std::string out = "'";
  const std::size_t limit = 40;
  for (std::size_t i = 0; i < text.size() && i < limit; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f)
      out += static_cast<char>(c);
    else
      out += fmt::format("\\x{:02x}", c);
  }
  if (text.size() > limit) out += "...";
  return out + "'";
}

}  // namespace

std::vector<std::string> split_csv_line(std::string_view line, const core::ErrorLocation& where) {
  std::vector<std::string> fields;
  std::string current;
  std::size_t i = 0;
  auto fail = [&](const std::string& message) {
    core::ErrorLocation loc = where;
    if (loc.field.empty()) loc.field = "column " + std::to_string(fields.size() + 1);
    throw core::Error(message, loc);
  };
  while (true) {
    current.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            current += '"';
            i += 2;
          } else {
            ++i;
            closed = true;
            break;
          }
        } else {
          current += line[i++];
        }
      }
      if (!closed) fail("unterminated quoted field");
      if (i < line.size() && line[i] != ',') fail("characters after a closing quote");
    } else {
      while (i < line.size() && line[i] != ',') {
        if (line[i] == '"') fail("quote inside an unquoted field");
        current += line[i++];
      }
    }
    fields.push_back(current);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return fields;
}

std::string csv_escape(std::string_view field) {
  if (field.find_first_of("\r\n") != std::string_view::npos)
    throw std::invalid_argument("CSV field contains a line break");
  const bool needs_quotes = field.find_first_of(",\"") != std::string_view::npos ||
                            (!field.empty() && (field.front() == ' ' || field.back() == ' '));
  if (!needs_quotes) return std::string(field);
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::optional<std::int64_t> parse_int64(std::string_view text) {
  const bool plus = !text.empty() && text.front() == '+';
  if (plus) text.remove_prefix(1);
  if (text.empty() || (plus && text.front() == '-')) return {};
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return {};
  return value;
}

std::optional<int> parse_int(std::string_view text) {
  const auto v = parse_int64(text);
  if (!v || *v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max()) return {};
  return static_cast<int>(*v);
}

namespace {

template <class T>
std::optional<T> parse_floating(std::string_view text) {
  bool negative = false;
  if (!text.empty() && text.front() == '+')
    text.remove_prefix(1);
  else if (!text.empty() && text.front() == '-') {
    negative = true;
    text.remove_prefix(1);
  }
  // from_chars takes its own '-' but we have consumed it, so a second sign is rejected here.
  if (text.empty() || text.front() == '+' || text.front() == '-') return {};
  if (iequals(text, "nan")) return std::numeric_limits<T>::quiet_NaN();
  if (iequals(text, "inf") || iequals(text, "infinity"))
    return negative ? -std::numeric_limits<T>::infinity() : std::numeric_limits<T>::infinity();
  // Hex floats and nan(...) payloads are not part of the format; only digits, '.', 'e' pass.
  for (char c : text)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
          c == '+' || c == '-'))
      return {};
  T value{};
  const auto [end, ec] =
      std::from_chars(text.data(), text.data() + text.size(), value, std::chars_format::general);
  if (ec != std::errc() || end != text.data() + text.size()) return {};
  return negative ? -value : value;
}

}  // namespace

std::optional<double> parse_double(std::string_view text) {
  return parse_floating<double>(text);
}
std::optional<float> parse_float(std::string_view text) {
  return parse_floating<float>(text);
}

std::string format_double(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

std::string format_float(float value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

CsvReader::CsvReader(const std::filesystem::path& path) : file_(path.string()) {
  // An ifstream opens a directory and reads nothing, which would read as an empty table.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw core::Error("is a directory, expected a CSV file", {file_, 0, ""});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::Error("cannot open file", {file_, 0, ""});
  std::string text;
  {
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw core::Error("cannot read file", {file_, 0, ""});
    text = std::move(ss).str();
  }
  // Spreadsheet programs prepend a UTF-8 byte order mark; it is not part of the first column name.
  if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(start, end - start);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines_.push_back(std::move(l));
    start = end + 1;
  }
  while (!lines_.empty() && lines_.back().empty()) lines_.pop_back();
  if (lines_.empty()) throw core::Error("empty file, expected a header line", {file_, 1, ""});
  line_ = 1;
  pos_ = 1;
  header_ = split_csv_line(lines_[0], {file_, 1, ""});
}

void CsvReader::expect_header(const std::vector<std::string>& columns) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i >= header_.size())
      throw core::Error(
          fmt::format("missing column (expected header: {})", fmt::join(columns, ",")),
          {file_, 1, columns[i]});
    if (header_[i] != columns[i])
      throw core::Error(
          fmt::format("expected column '{}' at position {}, found {} (expected "
                      "header: {})",
                      columns[i], i + 1, quote_for_message(header_[i]), fmt::join(columns, ",")),
          {file_, 1, columns[i]});
  }
  if (header_.size() > columns.size())
    throw core::Error(fmt::format("unexpected extra column at position {} (expected header: {})",
                                  columns.size() + 1, fmt::join(columns, ",")),
                      {file_, 1, header_[columns.size()]});
}

bool CsvReader::next() {
  if (pos_ >= lines_.size()) return false;
  line_ = static_cast<int>(pos_) + 1;
  const std::string& l = lines_[pos_++];
  if (l.empty()) fail_line("empty line");
  row_ = split_csv_line(l, {file_, line_, ""});
  if (row_.size() != header_.size())
    fail_line(
        fmt::format("expected {} fields (as the header), found {}", header_.size(), row_.size()));
  ++records_;
  return true;
}

const std::string& CsvReader::cell(std::size_t column) const {
  if (column >= row_.size()) fail_line("no such column " + std::to_string(column + 1));
  return row_[column];
}

std::int64_t CsvReader::get_int64(std::size_t column) const {
  const auto v = parse_int64(cell(column));
  if (!v) fail(column, "expected an integer, got " + quote_for_message(cell(column)));
  return *v;
}

int CsvReader::get_int(std::size_t column) const {
  const auto v = parse_int(cell(column));
  if (!v) fail(column, "expected an integer, got " + quote_for_message(cell(column)));
  return *v;
}

double CsvReader::get_double(std::size_t column) const {
  const auto v = parse_double(cell(column));
  if (!v) fail(column, "expected a number, got " + quote_for_message(cell(column)));
  if (!std::isfinite(*v))
    fail(column, "must be a finite number, got " + quote_for_message(cell(column)));
  return *v;
}

void CsvReader::fail(std::size_t column, const std::string& message) const {
  const std::string name =
      column < header_.size() ? header_[column] : "column " + std::to_string(column + 1);
  throw core::Error(message, {file_, line_, name});
}

void CsvReader::fail_line(const std::string& message) const {
  throw core::Error(message, {file_, line_, ""});
}

}  // namespace ctxmap::io
