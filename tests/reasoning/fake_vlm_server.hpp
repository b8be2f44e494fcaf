#pragma once
// A loopback server speaking the OpenAI Chat Completions and Gemini generateContent protocols, for
// testing the HTTP backends without a model. It checks every request as strictly as a real
// provider would (and a little more: images must really be JPEG) and answers from a script.
//
//   FakeVlmServer server;
//   server.expect_schema = true;
//   server.push({200, R"({"object_class": "pallet", ...})"});
//   OpenAiConfig c{.base_url = server.openai_base_url()};
//   ...
//   EXPECT_THAT(server.violations(), IsEmpty());

#include <httplib.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ctxmap::reasoning::testing {

struct FakeStep {
  int status = 200;
  // With a 2xx status and `wrap`, the model's content, wrapped into the route's success shape;
  // otherwise the HTTP body as sent.
  std::string body;
  std::optional<std::string> retry_after = std::nullopt;
  int delay_ms = 0;  // before answering
  bool wrap = true;
  int tokens_in = 0;
  int tokens_out = 0;
};

struct ReceivedRequest {
  std::string route;  // "openai" or "gemini"
  std::string path;
  std::string authorization;  // the Authorization header, empty when absent
  std::string goog_api_key;   // the x-goog-api-key header, empty when absent
  nlohmann::json body;        // null when it did not parse
  int images = 0;             // decoded JPEG images
};

// {"choices": [{"message": {"role": "assistant", "content": ...}}], "usage": {...}}
inline std::string openai_success_body(const std::string& content, int tokens_in = 0,
                                       int tokens_out = 0) {
  nlohmann::json j = {{"id", "chatcmpl-fake"},
                      {"object", "chat.completion"},
                      {"choices",
                       {{{"index", 0},
                         {"message", {{"role", "assistant"}, {"content", content}}},
                         {"finish_reason", "stop"}}}},
                      {"usage",
                       {{"prompt_tokens", tokens_in},
                        {"completion_tokens", tokens_out},
                        {"total_tokens", tokens_in + tokens_out}}}};
  return j.dump();
}

// {"candidates": [{"content": {"parts": [{"text": ...}]}}], "usageMetadata": {...}}
inline std::string gemini_success_body(const std::string& content, int tokens_in = 0,
                                       int tokens_out = 0) {
  nlohmann::json j = {{"candidates",
                       {{{"content", {{"role", "model"}, {"parts", {{{"text", content}}}}}},
                         {"finishReason", "STOP"}}}},
                      {"usageMetadata",
                       {{"promptTokenCount", tokens_in},
                        {"candidatesTokenCount", tokens_out},
                        {"totalTokenCount", tokens_in + tokens_out}}}};
  return j.dump();
}

// The error shape both providers use.
inline std::string error_body(int code, const std::string& message) {
  return nlohmann::json{{"error", {{"code", code}, {"message", message}}}}.dump();
}

// Strict base64 (padding required); nullopt on any invalid character or length.
inline std::optional<std::string> base64_decode(const std::string& text) {
  if (text.size() % 4 != 0) return std::nullopt;
  const auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  out.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    int v[4];
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + k];
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        v[k] = 0;
        ++pad;
      } else if (pad > 0 || (v[k] = value(c)) < 0) {
        return std::nullopt;
      }
    }
    const std::uint32_t n =
        static_cast<std::uint32_t>(v[0]) << 18 | static_cast<std::uint32_t>(v[1]) << 12 |
        static_cast<std::uint32_t>(v[2]) << 6 | static_cast<std::uint32_t>(v[3]);
    out += static_cast<char>((n >> 16) & 0xff);
    if (pad < 2) out += static_cast<char>((n >> 8) & 0xff);
    if (pad < 1) out += static_cast<char>(n & 0xff);
  }
  return out;
}

inline bool is_jpeg(const std::string& bytes) {
  return bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xff &&
         static_cast<unsigned char>(bytes[1]) == 0xd8 &&
         static_cast<unsigned char>(bytes[2]) == 0xff;
}

class FakeVlmServer {
 public:
  // Set before the first request. Empty keys are not checked; an absent header is then required
  // for OpenAI, since a local server configuration must not send a stale key.
  std::string expected_openai_key;
  std::string expected_gemini_key;
  bool expect_schema = false;
  int latency_ms = 0;  // added to every request

  // port 0: any free port; otherwise that one (a test restarts an endpoint at its old address).
  explicit FakeVlmServer(int port = 0) {
    server_.Post(
        "/v1/chat/completions",
        [this](const httplib::Request& req, httplib::Response& res) { serve_openai(req, res); });
    server_.Post(
        R"(/v1beta/models/([^/]+):generateContent)",
        [this](const httplib::Request& req, httplib::Response& res) { serve_gemini(req, res); });
    if (port == 0)
      port_ = server_.bind_to_any_port("127.0.0.1");
    else if (server_.bind_to_port("127.0.0.1", port))
      port_ = port;
    else
      throw std::runtime_error("fake VLM server: cannot bind port " + std::to_string(port));
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    // httplib's stop() does nothing before the accept loop runs, so a server destroyed right away
    // would leave its thread listening forever.
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~FakeVlmServer() {
    server_.stop();
    if (thread_.joinable()) thread_.join();
  }
  FakeVlmServer(const FakeVlmServer&) = delete;
  FakeVlmServer& operator=(const FakeVlmServer&) = delete;

  int port() const { return port_; }
  std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  std::string openai_base_url() const { return base_url() + "/v1"; }
  std::string gemini_base_url() const { return base_url() + "/v1beta"; }

  void push(FakeStep step) {
    std::lock_guard lock(mutex_);
    script_.push_back(std::move(step));
  }
  int request_count() const {
    std::lock_guard lock(mutex_);
    return static_cast<int>(received_.size());
  }
  std::vector<ReceivedRequest> requests() const {
    std::lock_guard lock(mutex_);
    return received_;
  }
  std::vector<std::string> violations() const {
    std::lock_guard lock(mutex_);
    return violations_;
  }

 private:
  void violation(const std::string& what) {
    std::lock_guard lock(mutex_);
    violations_.push_back(what);
  }

  // Checks an image payload; `where` names it in violations.
  bool check_jpeg_base64(const std::string& data, const std::string& where) {
    const auto bytes = base64_decode(data);
    if (!bytes) {
      violation(where + ": not valid base64");
      return false;
    }
    if (!is_jpeg(*bytes)) {
      violation(where + ": decoded bytes are not a JPEG (no FF D8 FF)");
      return false;
    }
    return true;
  }

  void serve_openai(const httplib::Request& req, httplib::Response& res) {
    ReceivedRequest r{"openai",
                      req.path,
                      req.get_header_value("Authorization"),
                      req.get_header_value("x-goog-api-key"),
                      nullptr,
                      0};
    const std::string expected_auth =
        expected_openai_key.empty() ? "" : "Bearer " + expected_openai_key;
    if (r.authorization != expected_auth)
      violation("openai: Authorization header is not the expected one");
    const auto body = nlohmann::json::parse(req.body, nullptr, false);
    if (body.is_discarded() || !body.is_object()) {
      violation("openai: body is not a JSON object");
    } else {
      r.body = body;
      if (!body.contains("model") || !body["model"].is_string() || body["model"].empty())
        violation("openai: no model");
      // One length limit: max_completion_tokens (OpenAI) or max_tokens (local servers).
      const char* limit =
          body.contains("max_completion_tokens") ? "max_completion_tokens" : "max_tokens";
      if (!body.contains(limit) || !body[limit].is_number_integer())
        violation("openai: no integer max_completion_tokens or max_tokens");
      else if (body.contains("max_tokens") && body.contains("max_completion_tokens"))
        violation("openai: both max_tokens and max_completion_tokens");
      if (!body.contains("temperature") || !body["temperature"].is_number())
        violation("openai: no temperature");
      const auto& messages = body.value("messages", nlohmann::json());
      if (!messages.is_array() || messages.size() != 1 || !messages[0].is_object() ||
          messages[0].value("role", "") != "user" || !messages[0].contains("content") ||
          !messages[0]["content"].is_array()) {
        violation("openai: messages is not one user message with content parts");
      } else {
        bool text = false;
        int index = 0;
        for (const auto& part : messages[0]["content"]) {
          const std::string where = "openai: content[" + std::to_string(index++) + "]";
          const std::string type = part.is_object() ? part.value("type", "") : "";
          if (type == "text") {
            text = part.contains("text") && part["text"].is_string() && !part["text"].empty();
          } else if (type == "image_url") {
            const std::string url = part.contains("image_url") && part["image_url"].is_object()
                                        ? part["image_url"].value("url", "")
                                        : "";
            static const std::string kPrefix = "data:image/jpeg;base64,";
            if (url.rfind(kPrefix, 0) != 0)
              violation(where + ": image_url is not a JPEG data URL");
            else if (check_jpeg_base64(url.substr(kPrefix.size()), where))
              ++r.images;
          } else {
            violation(where + ": unknown part type '" + type + "'");
          }
        }
        if (!text) violation("openai: no prompt text");
      }
      if (expect_schema) {
        const auto& rf = body.value("response_format", nlohmann::json());
        if (!rf.is_object() || rf.value("type", "") != "json_schema" ||
            !rf.contains("json_schema") || !rf["json_schema"].is_object() ||
            !rf["json_schema"].contains("schema") || !rf["json_schema"]["schema"].is_object() ||
            !rf["json_schema"].contains("name") || rf["json_schema"].value("strict", false) != true)
          violation("openai: response_format json_schema (strict, named, with schema) missing");
      } else if (body.contains("response_format")) {
        violation("openai: response_format sent although no schema was expected");
      }
    }
    answer(std::move(r), res, &openai_success_body);
  }

  void serve_gemini(const httplib::Request& req, httplib::Response& res) {
    ReceivedRequest r{"gemini",
                      req.path,
                      req.get_header_value("Authorization"),
                      req.get_header_value("x-goog-api-key"),
                      nullptr,
                      0};
    if (!expected_gemini_key.empty() && r.goog_api_key != expected_gemini_key)
      violation("gemini: x-goog-api-key header is not the expected one");
    if (req.has_param("key")) violation("gemini: key in the URL");
    if (req.matches.size() < 2 || req.matches[1].str().empty()) violation("gemini: no model");
    const auto body = nlohmann::json::parse(req.body, nullptr, false);
    if (body.is_discarded() || !body.is_object()) {
      violation("gemini: body is not a JSON object");
    } else {
      r.body = body;
      const auto& contents = body.value("contents", nlohmann::json());
      if (!contents.is_array() || contents.size() != 1 || !contents[0].is_object() ||
          contents[0].value("role", "") != "user" || !contents[0].contains("parts") ||
          !contents[0]["parts"].is_array()) {
        violation("gemini: contents is not one user turn with parts");
      } else {
        bool text = false;
        int index = 0;
        for (const auto& part : contents[0]["parts"]) {
          const std::string where = "gemini: parts[" + std::to_string(index++) + "]";
          if (part.is_object() && part.contains("text")) {
            text = part["text"].is_string() && !part["text"].empty();
          } else if (part.is_object() && part.contains("inline_data") &&
                     part["inline_data"].is_object()) {
            const auto& d = part["inline_data"];
            if (d.value("mime_type", "") != "image/jpeg")
              violation(where + ": mime_type is not image/jpeg");
            else if (check_jpeg_base64(d.value("data", ""), where))
              ++r.images;
          } else {
            violation(where + ": neither text nor inline_data");
          }
        }
        if (!text) violation("gemini: no prompt text");
      }
      const auto& gen = body.value("generationConfig", nlohmann::json());
      if (!gen.is_object() || !gen.contains("maxOutputTokens") ||
          !gen["maxOutputTokens"].is_number_integer())
        violation("gemini: generationConfig.maxOutputTokens missing");
      if (expect_schema) {
        if (!gen.is_object() || gen.value("responseMimeType", "") != "application/json" ||
            !gen.contains("responseSchema") || !gen["responseSchema"].is_object())
          violation("gemini: responseMimeType application/json with responseSchema missing");
        else if (gen["responseSchema"].dump().find("additionalProperties") != std::string::npos)
          violation("gemini: responseSchema holds additionalProperties (Gemini rejects it)");
      } else if (gen.is_object() && gen.contains("responseSchema")) {
        violation("gemini: responseSchema sent although no schema was expected");
      }
    }
    answer(std::move(r), res, &gemini_success_body);
  }

  void answer(ReceivedRequest r, httplib::Response& res,
              std::string (*wrap)(const std::string&, int, int)) {
    std::optional<FakeStep> step;
    {
      std::lock_guard lock(mutex_);
      received_.push_back(std::move(r));
      if (!script_.empty()) {
        step = std::move(script_.front());
        script_.pop_front();
      } else {
        violations_.push_back("request beyond the end of the script");
      }
    }
    if (!step) {
      res.status = 500;
      res.set_content(error_body(500, "fake server: script exhausted"), "application/json");
      return;
    }
    const int delay = latency_ms + step->delay_ms;
    if (delay > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay));
    res.status = step->status;
    if (step->retry_after) res.set_header("Retry-After", *step->retry_after);
    const bool wrapped = step->wrap && step->status >= 200 && step->status < 300;
    res.set_content(wrapped ? wrap(step->body, step->tokens_in, step->tokens_out) : step->body,
                    "application/json");
  }

  httplib::Server server_;
  int port_ = -1;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::deque<FakeStep> script_;
  std::vector<ReceivedRequest> received_;
  std::vector<std::string> violations_;
};

}  // namespace ctxmap::reasoning::testing
