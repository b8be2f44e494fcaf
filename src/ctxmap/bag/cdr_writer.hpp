#pragma once
// Writing XCDR1 payloads: the encapsulation header, then each primitive aligned to its size counted
// from the end of the header, as cdr_reader.hpp reads them. Little endian by default, as rclcpp
// writes; big endian for tests of readers.
#include <cstdint>
#include <cstring>
#include <string_view>
#include <type_traits>
#include <vector>

#include "ctxmap/bag/cdr_reader.hpp"

namespace ctxmap::bag::cdr {

class Writer {
 public:
  explicit Writer(ByteOrder order = ByteOrder::kLittle, std::size_t reserve = 64);

  void align(std::size_t n) {
    const std::size_t body = out_.size() - 4;
    out_.resize(out_.size() + (n - body % n) % n, 0);
  }

  template <class T>
  void write(T value) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    if (swap_) value = byteswap(value);
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &value, sizeof(T));
  }
  void boolean(bool v) { write<std::uint8_t>(v ? 1 : 0); }
  void u8(std::uint8_t v) { write(v); }
  void u32(std::uint32_t v) { write(v); }
  void i32(std::int32_t v) { write(v); }
  void f32(float v) { write(v); }
  void f64(double v) { write(v); }

  void string(std::string_view s);  // length including the NUL, bytes, NUL

  template <class T>
  void write_array(const T* values, std::size_t n) {
    static_assert(std::is_arithmetic_v<T>);
    if (n == 0) return;
    align(sizeof(T));
    const std::size_t at = out_.size();
    out_.resize(at + n * sizeof(T));
    std::memcpy(out_.data() + at, values, n * sizeof(T));
    if (swap_ && sizeof(T) > 1) {
      T* dst = reinterpret_cast<T*>(out_.data() + at);
      for (std::size_t i = 0; i < n; ++i) {
        T v;
        std::memcpy(&v, dst + i, sizeof(T));
        v = byteswap(v);
        std::memcpy(dst + i, &v, sizeof(T));
      }
    }
  }
  // A sequence: uint32 count, then the elements.
  template <class T>
  void write_sequence(const std::vector<T>& values) {
    sequence_count(values.size());
    write_array(values.data(), values.size());
  }
  void sequence_count(std::size_t n);  // throws core::Error beyond uint32

  std::size_t size() const { return out_.size(); }
  std::vector<std::uint8_t> take() { return std::move(out_); }

 private:
  std::vector<std::uint8_t> out_;
  bool swap_ = false;
};

}  // namespace ctxmap::bag::cdr
