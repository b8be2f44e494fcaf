#pragma once
// What every VLM backend offers the reasoning stage: one attempt at one query, with enough said
// about a failure for the retry policy to decide whether to try again.

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace ctxmap::reasoning {

struct VlmRequest {
  std::string model;
  std::string prompt;                    // the rendered prompt (role, task, ontology, format)
  std::vector<std::string> jpeg_images;  // composite views, JPEG bytes, in order
  // When set, the backend asks for structured output with this JSON Schema (OpenAI
  // response_format json_schema strict; Gemini responseMimeType + responseSchema).
  std::optional<nlohmann::ordered_json> schema;
  double temperature = 0.0;
  int max_output_tokens = 1024;
  double timeout_s = 60.0;  // for this attempt, connection included
};

struct VlmReply {
  std::string text;  // the model's answer text, unparsed
  int tokens_in = 0;
  int tokens_out = 0;
};

struct VlmAttempt {
  std::optional<VlmReply> reply;  // set on success
  int http_status = 0;            // 0: no HTTP answer (connection failure or timeout)
  bool timed_out = false;
  // Worth another try: timeouts, connection failures, 408, 409, 429 and 5xx.
  bool retryable = false;
  std::optional<double> retry_after_s;  // the server's Retry-After, when it sent one
  std::string error;                    // one line, never containing the API key
};

class VlmBackend {
 public:
  virtual ~VlmBackend() = default;
  virtual std::string name() const = 0;  // "openai", "gemini", ...
  // Thread-safe: the stage calls it from several threads at once. Never throws for transport or
  // provider errors (they are the attempt's result); throws core::Error only for misuse.
  virtual VlmAttempt attempt(const VlmRequest& request) const = 0;
};

}  // namespace ctxmap::reasoning
