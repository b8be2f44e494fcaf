#include "ctxmap/reasoning/backend_factory.hpp"

#include "ctxmap/core/error.hpp"
#include "ctxmap/reasoning/gemini_backend.hpp"
#include "ctxmap/reasoning/openai_backend.hpp"

namespace ctxmap::reasoning {

std::unique_ptr<VlmBackend> make_http_backend(const BackendConfig& config) {
  if (config.backend == "openai") {
    OpenAiConfig c;
    if (!config.base_url.empty()) c.base_url = config.base_url;
    if (!config.api_key_env.empty()) c.api_key_env = config.api_key_env;
    c.structured_output = config.structured_output;
    return std::make_unique<OpenAiBackend>(std::move(c));
  }
  if (config.backend == "gemini") {
    GeminiConfig c;
    if (!config.base_url.empty()) c.base_url = config.base_url;
    if (!config.api_key_env.empty()) c.api_key_env = config.api_key_env;
    c.structured_output = config.structured_output;
    return std::make_unique<GeminiBackend>(std::move(c));
  }
  if (config.backend == "oracle")
    throw core::Error("the oracle backend is not an HTTP backend; the reasoning stage builds it",
                      {"", 0, "backend"});
  throw core::Error("unknown backend '" + config.backend + "' (expected openai, gemini or oracle)",
                    {"", 0, "backend"});
}

}  // namespace ctxmap::reasoning
