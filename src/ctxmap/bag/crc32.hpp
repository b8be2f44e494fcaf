#pragma once
// CRC-32 (ISO-HDLC, the zlib polynomial) as MCAP uses it for chunks, the data section and the
// summary. Incremental, so a reader can check a section it streams piece by piece.
#include <cstdint>
#include <span>

namespace ctxmap::bag {

class Crc32 {
 public:
  void update(std::span<const std::uint8_t> data);
  std::uint32_t value() const { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

std::uint32_t crc32(std::span<const std::uint8_t> data);

}  // namespace ctxmap::bag
