#include "ctxmap/reasoning/openai_backend.hpp"

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "ctxmap/reasoning/http_client.hpp"

namespace ctxmap::reasoning {
namespace {

std::string strip_trailing_slash(std::string url) {
  while (!url.empty() && url.back() == '/') url.pop_back();
  return url;
}

}  // namespace

OpenAiBackend::OpenAiBackend(OpenAiConfig config) : config_(std::move(config)) {
  config_.base_url = strip_trailing_slash(config_.base_url);
  if (!config_.api_key_env.empty()) {
    if (const char* key = std::getenv(config_.api_key_env.c_str())) api_key_ = key;
  }
}

std::string OpenAiBackend::request_body(const VlmRequest& request) const {
  nlohmann::ordered_json content = nlohmann::ordered_json::array();
  content.push_back({{"type", "text"}, {"text", request.prompt}});
  for (const auto& jpeg : request.jpeg_images) {
    content.push_back({{"type", "image_url"},
                       {"image_url", {{"url", "data:image/jpeg;base64," + base64_encode(jpeg)}}}});
  }
  nlohmann::ordered_json body;
  body["model"] = request.model;
  body["messages"] = nlohmann::ordered_json::array(
      {nlohmann::ordered_json{{"role", "user"}, {"content", std::move(content)}}});
  body["temperature"] = request.temperature;
  body[config_.max_completion_tokens ? "max_completion_tokens" : "max_tokens"] =
      request.max_output_tokens;
  if (request.schema && config_.structured_output) {
    body["response_format"] = {
        {"type", "json_schema"},
        {"json_schema",
         {{"name", "object_answer"}, {"strict", true}, {"schema", *request.schema}}}};
  }
  return body.dump();
}

VlmAttempt OpenAiBackend::attempt(const VlmRequest& request) const {
  std::vector<std::string> headers;
  if (!api_key_.empty()) headers.push_back("Authorization: Bearer " + api_key_);
  const JsonExchange x = post_for_json(config_.base_url + "/chat/completions", headers,
                                       request_body(request), request.timeout_s, name(), api_key_);
  if (!x.json) return x.attempt;
  const auto fail = [&](const std::string& what) { return x.shape_error(name(), what, api_key_); };
  const nlohmann::json& json = *x.json;
  if (!json.contains("choices") || !json["choices"].is_array() || json["choices"].empty())
    return fail("the body has no choices");
  const auto& choice = json["choices"][0];
  if (!choice.is_object() || !choice.contains("message") || !choice["message"].is_object())
    return fail("choices[0] has no message");
  const auto& message = choice["message"];
  if (!message.contains("content") || !message["content"].is_string()) {
    // A refusal comes instead of content under structured output.
    if (message.contains("refusal") && message["refusal"].is_string())
      return fail("the model refused (" + one_line(message["refusal"], 200, api_key_) + ")");
    return fail("choices[0].message has no content text");
  }
  VlmReply reply;
  reply.text = message["content"].get<std::string>();
  if (json.contains("usage")) {
    reply.tokens_in = int_member(json["usage"], "prompt_tokens");
    reply.tokens_out = int_member(json["usage"], "completion_tokens");
  }
  VlmAttempt a = x.attempt;
  a.reply = std::move(reply);
  return a;
}

}  // namespace ctxmap::reasoning
