#pragma once
// Answers already paid for: a content-addressed store, so re-running the reasoning stage (or
// another run over the same recording) makes no request whose inputs it has seen.
//
// Key: SHA-256 over the backend, its base URL, the model and everything the request carries
// (prompt text, images, schema, sampling parameters). Never the API key: the key does not change
// what a model answers. The reasoning stage passes the views' content addresses (image file
// bytes, mask, composite parameters) in place of the rendered JPEGs, so that a hit needs no
// rendering. One JSON file per entry, <dir>/<key[0:2]>/<key>.json:
//   {"format": "ctxmap-vlm-cache", "format_version": 1, "backend", "model", "text",
//    "tokens_in", "tokens_out", "latency_s"}
// The reasoning stage stores only well-formed answers (status ok) and treats an entry whose text
// does not parse as one as a miss, so failed and unusable replies are asked again next time.
// Unreadable entries count as misses, so a damaged cache costs requests, not a run.

#include <filesystem>
#include <optional>
#include <string>

#include "ctxmap/reasoning/vlm_backend.hpp"

namespace ctxmap::reasoning {

struct CachedAnswer {
  VlmReply reply;
  double latency_s = 0.0;  // of the original request
};

std::string cache_key(const std::string& backend, const std::string& base_url,
                      const VlmRequest& request);

class VlmCache {
 public:
  // An empty directory disables the cache (get misses, put does nothing).
  explicit VlmCache(std::filesystem::path dir);
  std::optional<CachedAnswer> get(const std::string& key) const;
  // Atomic (temporary file, then rename): safe from several threads and processes.
  void put(const std::string& key, const std::string& backend, const std::string& model,
           const CachedAnswer& answer) const;

 private:
  std::filesystem::path path_of(const std::string& key) const;
  std::filesystem::path dir_;
};

}  // namespace ctxmap::reasoning
