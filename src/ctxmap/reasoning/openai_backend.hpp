#pragma once
// OpenAI Chat Completions. The base URL is configurable, so the same backend serves OpenAI, vLLM,
// llama.cpp server and Ollama's /v1 endpoint.

#include <string>

#include "ctxmap/reasoning/vlm_backend.hpp"

namespace ctxmap::reasoning {

struct OpenAiConfig {
  std::string base_url = "https://api.openai.com/v1";
  // The key is read from this environment variable once, at construction. Unset or empty sends no
  // Authorization header, as local servers need none.
  std::string api_key_env = "OPENAI_API_KEY";
  // With a request schema, ask for response_format json_schema (strict). Servers without
  // constrained decoding may reject it; the prompt asks for the format anyway.
  bool structured_output = true;
  // The answer length limit as max_completion_tokens (OpenAI; its reasoning models reject
  // max_tokens) or as max_tokens (vLLM, llama.cpp, Ollama, and older OpenAI-compatible servers).
  bool max_completion_tokens = true;
};

class OpenAiBackend : public VlmBackend {
 public:
  explicit OpenAiBackend(OpenAiConfig config);
  std::string name() const override { return "openai"; }
  VlmAttempt attempt(const VlmRequest& request) const override;

  // The request body, exposed for tests and for `vlm-check` to show.
  std::string request_body(const VlmRequest& request) const;

 private:
  OpenAiConfig config_;
  std::string api_key_;
};

}  // namespace ctxmap::reasoning
