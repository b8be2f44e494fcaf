#pragma once
// Strict CSV for ctxmap's tables: one record per line, comma separated, a header line first.
// Fields may be double-quoted ("a,b", "say ""hi""") but may not span lines. Numbers must be the
// whole field: "1.5x", " 1.5" or "" are errors, not 1.5 or 0, so a corrupt table fails on open with
// the file, line and column instead of feeding a wrong value to a stage.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ctxmap/core/error.hpp"

namespace ctxmap::io {

// Splits one line (without its line break) into fields. Throws core::Error at `where` (with field
// set to the 1-based column number) on a malformed quote.
std::vector<std::string> split_csv_line(std::string_view line, const core::ErrorLocation& where);

// Quotes a field when it contains a comma, a quote or leading/trailing spaces; line breaks are
// rejected (std::invalid_argument) because the reader is line based.
std::string csv_escape(std::string_view field);

// Strict number parsing: the whole text must be the number (no spaces, no trailing characters).
std::optional<std::int64_t> parse_int64(std::string_view text);
std::optional<int> parse_int(std::string_view text);
// Accepts decimal and exponent forms plus "nan", "inf", "-inf" (any case) and a leading '+'.
std::optional<double> parse_double(std::string_view text);
std::optional<float> parse_float(std::string_view text);

// Shortest text that parses back to exactly the same value ("nan", "inf", "-inf" for non-finite).
std::string format_double(double value);
std::string format_float(float value);

// Reads a CSV table line by line. Every error names the file, the 1-based line and the column.
class CsvReader {
 public:
  // Reads the header line; throws if the file cannot be read or is empty.
  explicit CsvReader(const std::filesystem::path& path);

  const std::string& file() const { return file_; }
  const std::vector<std::string>& header() const { return header_; }
  // Throws unless the header is exactly `columns` in this order, naming the first difference.
  void expect_header(const std::vector<std::string>& columns) const;

  // Advances to the next record; false at the end of the file. Rows must have as many fields as
  // the header. Trailing empty lines are ignored, an empty line between records is an error.
  bool next();
  int line() const { return line_; }  // 1-based line of the current record
  std::size_t record_count() const { return records_; }

  const std::string& cell(std::size_t column) const;
  std::int64_t get_int64(std::size_t column) const;
  int get_int(std::size_t column) const;
  double get_double(std::size_t column) const;  // finite only
  std::string get_string(std::size_t column) const { return cell(column); }

  [[noreturn]] void fail(std::size_t column, const std::string& message) const;
  [[noreturn]] void fail_line(const std::string& message) const;

 private:
  std::string file_;
  std::vector<std::string> lines_;
  std::size_t pos_ = 0;  // next line to read
  int line_ = 0;
  std::size_t records_ = 0;
  std::vector<std::string> header_;
  std::vector<std::string> row_;
};

}  // namespace ctxmap::io
