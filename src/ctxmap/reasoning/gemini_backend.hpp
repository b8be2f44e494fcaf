#pragma once
// Google Gemini generateContent. The key goes in the x-goog-api-key header, never in the URL, so it
// cannot end up in a URL logged by a proxy or in an error message.

#include <nlohmann/json.hpp>
#include <string>

#include "ctxmap/reasoning/vlm_backend.hpp"

namespace ctxmap::reasoning {

struct GeminiConfig {
  std::string base_url = "https://generativelanguage.googleapis.com/v1beta";
  std::string api_key_env = "GEMINI_API_KEY";  // read once, at construction
  // With a request schema, ask for responseMimeType application/json and responseSchema.
  bool structured_output = true;
};

class GeminiBackend : public VlmBackend {
 public:
  explicit GeminiBackend(GeminiConfig config);
  std::string name() const override { return "gemini"; }
  VlmAttempt attempt(const VlmRequest& request) const override;

  std::string request_body(const VlmRequest& request) const;

 private:
  GeminiConfig config_;
  std::string api_key_;
};

// A JSON Schema reduced to the OpenAPI subset Gemini's responseSchema accepts: type, properties,
// required, enum, description, items, nullable, format; everything else (additionalProperties,
// $schema, title, ...) is dropped, since Gemini rejects unknown fields.
nlohmann::ordered_json to_gemini_schema(const nlohmann::ordered_json& schema);

}  // namespace ctxmap::reasoning
