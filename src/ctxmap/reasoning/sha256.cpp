#include "ctxmap/reasoning/sha256.hpp"

#include <openssl/evp.h>

#include <cstdint>

#include "ctxmap/core/error.hpp"

namespace ctxmap::reasoning {

namespace {

std::string hex_of(const unsigned char* digest, unsigned int size) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < size; ++i) {
    out += kHex[digest[i] >> 4];
    out += kHex[digest[i] & 0xf];
  }
  return out;
}

}  // namespace

Sha256::Sha256() : ctx_(EVP_MD_CTX_new()) {
  if (!ctx_ || EVP_DigestInit_ex(static_cast<EVP_MD_CTX*>(ctx_), EVP_sha256(), nullptr) != 1)
    throw core::Error("sha256: OpenSSL digest initialisation failed");
}

Sha256::~Sha256() {
  EVP_MD_CTX_free(static_cast<EVP_MD_CTX*>(ctx_));
}

Sha256& Sha256::add(std::string_view part) {
  auto* ctx = static_cast<EVP_MD_CTX*>(ctx_);
  std::uint8_t length[8];
  std::uint64_t n = part.size();
  for (auto& b : length) b = static_cast<std::uint8_t>(n & 0xff), n >>= 8;
  EVP_DigestUpdate(ctx, length, sizeof length);
  EVP_DigestUpdate(ctx, part.data(), part.size());
  return *this;
}

std::string Sha256::hex() {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  EVP_DigestFinal_ex(static_cast<EVP_MD_CTX*>(ctx_), digest, &size);
  return hex_of(digest, size);
}

std::string sha256_hex(std::string_view bytes) {
  auto* ctx = EVP_MD_CTX_new();
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  EVP_DigestUpdate(ctx, bytes.data(), bytes.size());
  EVP_DigestFinal_ex(ctx, digest, &size);
  EVP_MD_CTX_free(ctx);
  return hex_of(digest, size);
}

}  // namespace ctxmap::reasoning
