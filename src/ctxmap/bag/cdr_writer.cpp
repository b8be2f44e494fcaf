#include "ctxmap/bag/cdr_writer.hpp"

#include <bit>
#include <limits>
#include <string>

#include "ctxmap/core/error.hpp"

namespace ctxmap::bag::cdr {

Writer::Writer(ByteOrder order, std::size_t reserve) {
  out_ = {0x00, static_cast<std::uint8_t>(order == ByteOrder::kLittle ? 0x01 : 0x00), 0x00, 0x00};
  out_.reserve(reserve + 4);
  swap_ = (order == ByteOrder::kLittle) != (std::endian::native == std::endian::little);
}

void Writer::string(std::string_view s) {
  if (s.size() >= std::numeric_limits<std::uint32_t>::max())
    throw core::Error("CDR: a string of " + std::to_string(s.size()) + " bytes exceeds uint32");
  u32(static_cast<std::uint32_t>(s.size() + 1));
  out_.insert(out_.end(), s.begin(), s.end());
  out_.push_back(0);
}

void Writer::sequence_count(std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw core::Error("CDR: a sequence of " + std::to_string(n) + " elements exceeds uint32");
  u32(static_cast<std::uint32_t>(n));
}

}  // namespace ctxmap::bag::cdr
