#pragma once
// Content addresses for the answer cache.

#include <string>
#include <string_view>

namespace ctxmap::reasoning {

// Incremental SHA-256 (OpenSSL's), hex digest.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  // Each part is framed by its length, so ("ab", "c") and ("a", "bc") hash differently.
  Sha256& add(std::string_view part);
  std::string hex();

 private:
  void* ctx_;
};

std::string sha256_hex(std::string_view bytes);

}  // namespace ctxmap::reasoning
