#pragma once
// Builds the HTTP backend a config names. The oracle needs the recording's ground truth and is
// built by the reasoning stage itself.

#include <memory>
#include <string>

#include "ctxmap/reasoning/vlm_backend.hpp"

namespace ctxmap::reasoning {

struct BackendConfig {
  std::string backend = "oracle";
  std::string model;
  std::string base_url;     // empty: the backend's default
  std::string api_key_env;  // empty: the backend's default
  bool structured_output = true;
  double timeout_s = 60;
};

template <class V>
void visit_fields(V& v, BackendConfig& c) {
  v.choice("backend", c.backend, {"openai", "gemini", "oracle"},
           "who answers: an OpenAI-compatible server, Gemini, or the ground truth ('VLM GT')");
  v.field("model", c.model, "model name, e.g. gpt-4o-mini, gemini-2.0-flash, qwen2.5-vl");
  v.field("base_url", c.base_url,
          "API base URL; empty: https://api.openai.com/v1 (openai), "
          "https://generativelanguage.googleapis.com/v1beta (gemini)");
  v.field("api_key_env", c.api_key_env,
          "environment variable holding the API key; empty: OPENAI_API_KEY / GEMINI_API_KEY. "
          "Keys are never read from config files");
  v.field("structured_output", c.structured_output,
          "ask for JSON constrained by the answer schema (response_format / responseSchema)");
  v.field("timeout_s", c.timeout_s, "per-request timeout, connection included [s]");
}

// Throws core::Error for "oracle" (built elsewhere) and unknown backends.
std::unique_ptr<VlmBackend> make_http_backend(const BackendConfig& config);

}  // namespace ctxmap::reasoning
