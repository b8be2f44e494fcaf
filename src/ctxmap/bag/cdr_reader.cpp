#include "ctxmap/bag/cdr_reader.hpp"

#include <cstdio>

#include "ctxmap/core/error.hpp"

namespace ctxmap::bag::cdr {
namespace {

constexpr std::size_t kHeaderBytes = 4;

// The representation identifiers of the DDS-XTypes encapsulation header (big endian first).
std::string representation_name(std::uint16_t id) {
  switch (id) {
    case 0x0000:
      return "CDR_BE";
    case 0x0001:
      return "CDR_LE";
    case 0x0002:
      return "PL_CDR_BE";
    case 0x0003:
      return "PL_CDR_LE";
    case 0x0006:
      return "CDR2_BE";
    case 0x0007:
      return "CDR2_LE";
    case 0x0008:
      return "D_CDR2_BE";
    case 0x0009:
      return "D_CDR2_LE";
    case 0x000a:
      return "PL_CDR2_BE";
    case 0x000b:
      return "PL_CDR2_LE";
    default:
      return "unknown";
  }
}

}  // namespace

Reader::Reader(std::span<const std::uint8_t> payload, std::string_view what)
    : data_(payload), what_(what) {
  if (payload.size() < kHeaderBytes)
    fail("payload of " + std::to_string(payload.size()) +
         " bytes is shorter than the 4-byte CDR encapsulation header");
  const std::uint16_t id = static_cast<std::uint16_t>(payload[0] << 8 | payload[1]);
  if (id != 0x0000 && id != 0x0001) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%04x", id);
    fail(std::string("encapsulation ") + hex + " (" + representation_name(id) +
         ") is not supported; only plain CDR (XCDR1, 0x0000 big endian or 0x0001 little endian)");
  }
  order_ = id == 0x0001 ? ByteOrder::kLittle : ByteOrder::kBig;
  swap_ = (order_ == ByteOrder::kLittle) != (std::endian::native == std::endian::little);
  pos_ = kHeaderBytes;
}

void Reader::align(std::size_t n) {
  const std::size_t body = pos_ - kHeaderBytes;
  const std::size_t pad = (n - body % n) % n;
  // Padding at the very end is absent in some writers' output; only the next read can tell.
  pos_ += pad <= remaining() ? pad : remaining();
}

void Reader::skip(std::size_t n) {
  need(n);
  pos_ += n;
}

std::string Reader::string() {
  const std::uint32_t length = u32();
  if (length > remaining())
    fail("string length " + std::to_string(length) + " exceeds the " + std::to_string(remaining()) +
         " bytes left");
  const char* begin = reinterpret_cast<const char*>(data_.data() + pos_);
  pos_ += length;
  std::size_t n = length;
  if (n > 0 && begin[n - 1] == '\0') --n;
  return std::string(begin, n);
}

std::uint32_t Reader::sequence_count(std::size_t min_element_bytes) {
  const std::uint32_t count = u32();
  const std::size_t each = min_element_bytes == 0 ? 1 : min_element_bytes;
  if (count > remaining() / each && count != 0)
    fail("sequence of " + std::to_string(count) + " elements (at least " + std::to_string(each) +
         " bytes each) exceeds the " + std::to_string(remaining()) + " bytes left");
  return count;
}

void Reader::fail(const std::string& message) const {
  std::string text = std::string(what_) + ": offset " + std::to_string(pos_);
  if (!field_.empty()) text += ": field " + std::string(field_);
  throw core::Error(text + ": " + message);
}

void Reader::fail_short(std::size_t n) const {
  fail("needs " + std::to_string(n) + " bytes, " + std::to_string(remaining()) +
       " left (payload shorter than its message)");
}

}  // namespace ctxmap::bag::cdr
