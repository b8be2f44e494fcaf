#pragma once
// Builds the HTTP backend a config names. The oracle needs the recording's ground truth and is
// built by the reasoning stage itself.

#include <memory>
#include <string>
#include <string_view>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/reasoning/vlm_backend.hpp"

namespace ctxmap::reasoning {

struct BackendConfig {
  std::string backend = "oracle";
  std::string model;
  std::string base_url;     // empty: the backend's default
  std::string api_key_env;  // empty: the backend's default
  bool structured_output = true;
  double timeout_s = 60;
  std::string max_tokens_field = "auto";  // auto | max_completion_tokens | max_tokens (openai)
};

// The stand-ins that answer from the recording's ground truth instead of a model.
inline bool answers_from_truth(const BackendConfig& config) {
  return config.backend == "oracle" || config.backend == "noisy";
}

inline bool is_http_url(std::string_view url) {
  return url.rfind("http://", 0) == 0 || url.rfind("https://", 0) == 0;
}

template <class V>
void visit_fields(V& v, BackendConfig& c) {
  v.choice("backend", c.backend, {"openai", "gemini", "oracle", "noisy"},
           "who answers: an OpenAI-compatible server, Gemini, the ground truth under the masks "
           "the query shows ('VLM GT'), or that truth changed at reasoning.noisy's rates");
  v.field("model", c.model, "model name, e.g. gpt-4o-mini, gemini-2.0-flash, qwen2.5-vl");
  v.field("base_url", c.base_url,
          "API base URL; empty: https://api.openai.com/v1 (openai), "
          "https://generativelanguage.googleapis.com/v1beta (gemini)");
  v.rule("base_url", c.base_url.empty() || is_http_url(c.base_url),
         "must start with http:// or https://");
  v.field("api_key_env", c.api_key_env,
          "environment variable holding the API key; empty: OPENAI_API_KEY / GEMINI_API_KEY "
          "(unset: a warning, and requests go without a key, as local servers need none); a "
          "variable named here must be set. Keys are never read from config files");
  v.field("structured_output", c.structured_output,
          "ask for JSON constrained by the answer schema (response_format / responseSchema)");
  v.field("timeout_s", c.timeout_s, "per-request timeout, connection included [s]",
          core::above(0.0));
  v.choice("max_tokens_field", c.max_tokens_field, {"auto", "max_completion_tokens", "max_tokens"},
           "openai: the body field of the answer length limit. OpenAI's reasoning models accept "
           "only max_completion_tokens; vLLM, llama.cpp and Ollama know max_tokens. auto: "
           "max_completion_tokens for api.openai.com (the default base_url), max_tokens for any "
           "other server");
}

// The variable the key is read from: api_key_env, or the backend's default.
std::string api_key_env_of(const BackendConfig& config);

// Why requests will go without a key, when the backend's default variable is unset or empty
// (e.g. a local server that needs none); empty when a key is there. Throws core::Error when
// api_key_env names a variable explicitly and it is unset or empty: the user meant to send a key.
std::string check_api_key(const BackendConfig& config);

// Throws core::Error for "oracle" and "noisy" (answered by the reasoning stage), unknown backends
// and an explicitly named key variable that is unset (check_api_key).
std::unique_ptr<VlmBackend> make_http_backend(const BackendConfig& config);

}  // namespace ctxmap::reasoning
