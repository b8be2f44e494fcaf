#include "ctxmap/reasoning/vlm_cache.hpp"

#include <fmt/format.h>

#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/reasoning/sha256.hpp"

namespace ctxmap::reasoning {

std::string cache_key(const std::string& backend, const std::string& base_url,
                      const VlmRequest& request) {
  Sha256 h;
  h.add("ctxmap-vlm-cache-1").add(backend).add(base_url).add(request.model).add(request.prompt);
  h.add(std::to_string(request.jpeg_images.size()));
  for (const auto& image : request.jpeg_images) h.add(image);
  h.add(request.schema ? request.schema->dump() : std::string("no schema"));
  h.add(fmt::format("{:.6g} {}", request.temperature, request.max_output_tokens));
  return h.hex();
}

VlmCache::VlmCache(std::filesystem::path dir) : dir_(std::move(dir)) {}

std::filesystem::path VlmCache::path_of(const std::string& key) const {
  return dir_ / key.substr(0, 2) / (key + ".json");
}

std::optional<CachedAnswer> VlmCache::get(const std::string& key) const {
  if (dir_.empty()) return std::nullopt;
  const auto path = path_of(key);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  try {
    const auto doc = nlohmann::json::parse(io::read_file(path));
    if (doc.value("format", "") != "ctxmap-vlm-cache" || doc.value("format_version", 0) != 1)
      return std::nullopt;
    CachedAnswer a;
    a.reply.text = doc.at("text").get<std::string>();
    a.reply.tokens_in = doc.value("tokens_in", 0);
    a.reply.tokens_out = doc.value("tokens_out", 0);
    a.latency_s = doc.value("latency_s", 0.0);
    return a;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void VlmCache::put(const std::string& key, const std::string& backend, const std::string& model,
                   const CachedAnswer& answer) const {
  if (dir_.empty()) return;
  const nlohmann::json doc = {{"format", "ctxmap-vlm-cache"},
                              {"format_version", 1},
                              {"backend", backend},
                              {"model", model},
                              {"text", answer.reply.text},
                              {"tokens_in", answer.reply.tokens_in},
                              {"tokens_out", answer.reply.tokens_out},
                              {"latency_s", answer.latency_s}};
  const auto path = path_of(key);
  std::filesystem::create_directories(path.parent_path());
  io::write_file_atomic(path, doc.dump(2) + "\n");
}

}  // namespace ctxmap::reasoning
