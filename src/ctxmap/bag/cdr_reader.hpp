#pragma once
// Reading XCDR1 (plain CDR) payloads as ROS 2 writes them: a 4-byte encapsulation header (0x00 0x00
// big endian, 0x00 0x01 little endian, then two options bytes), then the fields, each primitive
// aligned to its own size (8 for 64-bit types) counted from the end of the header. Every read is
// bounds-checked and throws core::Error naming the offset (and the field, when the caller said
// which one it reads); a count is checked against the bytes left before anything is allocated.
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace ctxmap::bag::cdr {

// The byte order of a payload, from its encapsulation header.
enum class ByteOrder { kBig, kLittle };

template <class T>
T byteswap(T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

class Reader {
 public:
  // Parses the encapsulation header; `what` (a type or topic name) prefixes every error message.
  explicit Reader(std::span<const std::uint8_t> payload, std::string_view what = "CDR payload");

  ByteOrder byte_order() const { return order_; }
  std::size_t offset() const { return pos_; }  // from the start of the payload (header included)
  std::size_t remaining() const { return data_.size() - pos_; }

  // Names the field read next, for error messages; a string literal or otherwise long-lived text.
  Reader& field(std::string_view name) {
    field_ = name;
    return *this;
  }

  void align(std::size_t n);
  void skip(std::size_t n);

  template <class T>
  T read() {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    need(sizeof(T));
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return swap_ ? byteswap(value) : value;
  }
  bool boolean() { return read<std::uint8_t>() != 0; }
  std::uint8_t u8() { return read<std::uint8_t>(); }
  std::uint32_t u32() { return read<std::uint32_t>(); }
  std::int32_t i32() { return read<std::int32_t>(); }
  float f32() { return read<float>(); }
  double f64() { return read<double>(); }

  // uint32 length including the terminating NUL, then the bytes. A length of 0 (some writers' empty
  // string) reads as "".
  std::string string();

  // A sequence's uint32 element count, checked against the bytes left: each element takes at least
  // min_element_bytes (its primitive size, or the smallest encoding of a struct).
  std::uint32_t sequence_count(std::size_t min_element_bytes);

  // n primitives (a fixed array, or a sequence after its count) into out: one memcpy when the
  // payload's byte order is the host's.
  template <class T>
  void read_array(T* out, std::size_t n) {
    static_assert(std::is_arithmetic_v<T>);
    if (n == 0) return;
    align(sizeof(T));
    if (n > remaining() / sizeof(T)) fail_short(n * sizeof(T));
    std::memcpy(out, data_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    if (swap_ && sizeof(T) > 1)
      for (std::size_t i = 0; i < n; ++i) out[i] = byteswap(out[i]);
  }

  // A whole sequence<T> (count, then elements).
  template <class T>
  void read_sequence(std::vector<T>& out) {
    const std::uint32_t n = sequence_count(sizeof(T));
    out.resize(n);
    read_array(out.data(), n);
  }

  // Throws core::Error "<what>: offset N[: field F]: message".
  [[noreturn]] void fail(const std::string& message) const;

 private:
  void need(std::size_t n) const {
    if (n > remaining()) fail_short(n);
  }
  [[noreturn]] void fail_short(std::size_t n) const;

  std::span<const std::uint8_t> data_;
  std::string_view what_;
  std::string_view field_;
  std::size_t pos_ = 0;
  ByteOrder order_ = ByteOrder::kLittle;
  bool swap_ = false;
};

}  // namespace ctxmap::bag::cdr
