#include "ctxmap/reasoning/backend_factory.hpp"

#include <cstdlib>

#include "ctxmap/core/error.hpp"
#include "ctxmap/reasoning/gemini_backend.hpp"
#include "ctxmap/reasoning/openai_backend.hpp"

namespace ctxmap::reasoning {

std::string api_key_env_of(const BackendConfig& config) {
  if (!config.api_key_env.empty()) return config.api_key_env;
  if (config.backend == "openai") return OpenAiConfig{}.api_key_env;
  if (config.backend == "gemini") return GeminiConfig{}.api_key_env;
  return "";
}

std::string check_api_key(const BackendConfig& config) {
  const std::string var = api_key_env_of(config);
  if (var.empty()) return "";
  const char* value = std::getenv(var.c_str());
  if (value && *value) return "";
  if (!config.api_key_env.empty())
    throw core::Error("the environment variable $" + var + " that should hold the API key is " +
                          (value ? "empty" : "not set") + ": export it, or name another variable",
                      {"", 0, "reasoning.backend.api_key_env"});
  return "$" + var + " is not set: requests go without an API key (fine for a local server)";
}

std::unique_ptr<VlmBackend> make_http_backend(const BackendConfig& config) {
  if (config.backend == "openai" || config.backend == "gemini") check_api_key(config);
  if (config.backend == "openai") {
    OpenAiConfig c;
    if (!config.base_url.empty()) c.base_url = config.base_url;
    if (!config.api_key_env.empty()) c.api_key_env = config.api_key_env;
    c.structured_output = config.structured_output;
    const bool openai_itself = c.base_url.find("://api.openai.com") != std::string::npos;
    c.max_completion_tokens = config.max_tokens_field == "max_completion_tokens" ||
                              (config.max_tokens_field == "auto" && openai_itself);
    return std::make_unique<OpenAiBackend>(std::move(c));
  }
  if (config.backend == "gemini") {
    GeminiConfig c;
    if (!config.base_url.empty()) c.base_url = config.base_url;
    if (!config.api_key_env.empty()) c.api_key_env = config.api_key_env;
    c.structured_output = config.structured_output;
    return std::make_unique<GeminiBackend>(std::move(c));
  }
  if (answers_from_truth(config))
    throw core::Error("the " + config.backend +
                          " backend is not an HTTP backend; the reasoning stage answers for it",
                      {"", 0, "backend"});
  throw core::Error(
      "unknown backend '" + config.backend + "' (expected openai, gemini, oracle or noisy)",
      {"", 0, "backend"});
}

}  // namespace ctxmap::reasoning
