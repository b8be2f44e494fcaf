#include "ctxmap/reasoning/gemini_backend.hpp"

#include <array>
#include <cstdlib>
#include <string_view>

#include "ctxmap/reasoning/http_client.hpp"

namespace ctxmap::reasoning {

nlohmann::ordered_json to_gemini_schema(const nlohmann::ordered_json& schema) {
  if (!schema.is_object()) return schema;
  static constexpr std::array<std::string_view, 6> kKept = {"type",        "required", "enum",
                                                            "description", "nullable", "format"};
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [key, value] : schema.items()) {
    if (key == "properties" && value.is_object()) {
      nlohmann::ordered_json props = nlohmann::ordered_json::object();
      for (const auto& [name, sub] : value.items()) props[name] = to_gemini_schema(sub);
      out[key] = std::move(props);
    } else if (key == "items") {
      out[key] = to_gemini_schema(value);
    } else {
      for (const auto kept : kKept) {
        if (key == kept) {
          out[key] = value;
          break;
        }
      }
    }
  }
  return out;
}

GeminiBackend::GeminiBackend(GeminiConfig config) : config_(std::move(config)) {
  while (!config_.base_url.empty() && config_.base_url.back() == '/') config_.base_url.pop_back();
  if (!config_.api_key_env.empty()) {
    if (const char* key = std::getenv(config_.api_key_env.c_str())) api_key_ = key;
  }
}

std::string GeminiBackend::request_body(const VlmRequest& request) const {
  nlohmann::ordered_json parts = nlohmann::ordered_json::array();
  parts.push_back({{"text", request.prompt}});
  for (const auto& jpeg : request.jpeg_images) {
    parts.push_back(
        {{"inline_data", {{"mime_type", "image/jpeg"}, {"data", base64_encode(jpeg)}}}});
  }
  nlohmann::ordered_json generation;
  generation["temperature"] = request.temperature;
  generation["maxOutputTokens"] = request.max_output_tokens;
  if (request.schema && config_.structured_output) {
    generation["responseMimeType"] = "application/json";
    generation["responseSchema"] = to_gemini_schema(*request.schema);
  }
  nlohmann::ordered_json body;
  body["contents"] = nlohmann::ordered_json::array(
      {nlohmann::ordered_json{{"role", "user"}, {"parts", std::move(parts)}}});
  body["generationConfig"] = std::move(generation);
  return body.dump();
}

VlmAttempt GeminiBackend::attempt(const VlmRequest& request) const {
  std::vector<std::string> headers;
  if (!api_key_.empty()) headers.push_back("x-goog-api-key: " + api_key_);
  const std::string url = config_.base_url + "/models/" + request.model + ":generateContent";
  const JsonExchange x =
      post_for_json(url, headers, request_body(request), request.timeout_s, name(), api_key_);
  if (!x.json) return x.attempt;
  const auto fail = [&](const std::string& what) { return x.shape_error(name(), what, api_key_); };
  const nlohmann::json& json = *x.json;
  if (!json.contains("candidates") || !json["candidates"].is_array() ||
      json["candidates"].empty()) {
    // A blocked prompt comes back as 200 with promptFeedback and no candidates.
    return fail("the body has no candidates");
  }
  const auto& candidate = json["candidates"][0];
  if (!candidate.is_object() || !candidate.contains("content") ||
      !candidate["content"].is_object() || !candidate["content"].contains("parts") ||
      !candidate["content"]["parts"].is_array())
    return fail("candidates[0] has no content.parts");
  VlmReply reply;
  bool any_text = false;
  for (const auto& part : candidate["content"]["parts"]) {
    if (part.is_object() && part.contains("text") && part["text"].is_string()) {
      reply.text += part["text"].get<std::string>();
      any_text = true;
    }
  }
  if (!any_text) return fail("candidates[0].content.parts hold no text");
  if (json.contains("usageMetadata")) {
    reply.tokens_in = int_member(json["usageMetadata"], "promptTokenCount");
    reply.tokens_out = int_member(json["usageMetadata"], "candidatesTokenCount");
  }
  VlmAttempt a = x.attempt;
  a.reply = std::move(reply);
  return a;
}

}  // namespace ctxmap::reasoning
