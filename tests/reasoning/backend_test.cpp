// The OpenAI and Gemini backends against the loopback fake server: request shapes, reply parsing,
// failure classification, retries and key hygiene. Every case runs for both protocols.

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/reasoning/backend_factory.hpp"
#include "ctxmap/reasoning/gemini_backend.hpp"
#include "ctxmap/reasoning/http_client.hpp"
#include "ctxmap/reasoning/openai_backend.hpp"
#include "ctxmap/reasoning/retry.hpp"
#include "reasoning/fake_vlm_server.hpp"

namespace ctxmap::reasoning {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

using testing::error_body;
using testing::FakeStep;
using testing::FakeVlmServer;

// A variable of its own, so a developer's real OPENAI_API_KEY neither leaks into nor breaks tests.
constexpr const char* kKeyEnv = "CTXMAP_TEST_VLM_KEY";
const std::string kKey = "sk-test-5e3ca1b7d0f94c2a";
const std::string kAnswer =
    R"({"object_class": "pallet", "movability": "movable", "short_explanation": "on the floor"})";

// JPEG-looking payloads of 1, 2 and 0 bytes past a multiple of three, for every base64 padding.
std::vector<std::string> fake_jpegs() {
  const std::string magic = "\xff\xd8\xff\xe0";
  return {magic + std::string(6, 'a') + "\xff\xd9", magic + std::string(7, 'b') + "\xff\xd9",
          magic + std::string(8, 'c') + "\xff\xd9"};
}

nlohmann::ordered_json strict_schema() {
  return nlohmann::ordered_json::parse(R"({
    "type": "object",
    "properties": {
      "object_class": {"type": "string", "description": "a noun"},
      "movability": {"type": "string", "enum": ["immovable", "movable", "mobile"]},
      "short_explanation": {"type": "string"}
    },
    "required": ["object_class", "movability", "short_explanation"],
    "additionalProperties": false
  })");
}

VlmRequest make_request(bool with_schema = true) {
  VlmRequest r;
  r.model = "test-model";
  r.prompt = "Classify the object in the green mask.";
  r.jpeg_images = fake_jpegs();
  if (with_schema) r.schema = strict_schema();
  r.max_output_tokens = 256;
  r.timeout_s = 5.0;
  return r;
}

enum class Protocol { kOpenAi, kGemini };

class BackendTest : public ::testing::TestWithParam<Protocol> {
 protected:
  void SetUp() override {
    setenv(kKeyEnv, kKey.c_str(), 1);
    server_.expect_schema = true;
    (openai() ? server_.expected_openai_key : server_.expected_gemini_key) = kKey;
  }
  void TearDown() override { unsetenv(kKeyEnv); }

  bool openai() const { return GetParam() == Protocol::kOpenAi; }

  std::unique_ptr<VlmBackend> backend(bool structured_output = true) const {
    BackendConfig c;
    c.backend = openai() ? "openai" : "gemini";
    c.base_url = openai() ? server_.openai_base_url() : server_.gemini_base_url();
    c.api_key_env = kKeyEnv;
    c.structured_output = structured_output;
    return make_http_backend(c);
  }

  // Retries that record the waits instead of sleeping.
  QueryOutcome query(const VlmBackend& b, const VlmRequest& r, RetryConfig config = {}) {
    return query_with_retries(b, r, config, 7, [this](double s) { sleeps_.push_back(s); });
  }

  FakeVlmServer server_;
  std::vector<double> sleeps_;
};

TEST_P(BackendTest, ValidReplyGivesTextAndTokens) {
  server_.push({.status = 200, .body = kAnswer, .tokens_in = 812, .tokens_out = 37});
  const auto b = backend();
  EXPECT_EQ(b->name(), openai() ? "openai" : "gemini");
  const VlmAttempt a = b->attempt(make_request());
  ASSERT_TRUE(a.reply) << a.error;
  EXPECT_EQ(a.reply->text, kAnswer);
  EXPECT_EQ(a.reply->tokens_in, 812);
  EXPECT_EQ(a.reply->tokens_out, 37);
  EXPECT_EQ(a.http_status, 200);
  EXPECT_TRUE(a.error.empty());
  EXPECT_TRUE(server_.violations().empty()) << ::testing::PrintToString(server_.violations());
  ASSERT_EQ(server_.request_count(), 1);
  EXPECT_EQ(server_.requests()[0].images, 3);
}

TEST_P(BackendTest, RateLimitHonoursRetryAfter) {
  server_.push({.status = 429, .body = error_body(429, "Rate limit reached"), .retry_after = "3"});
  server_.push({.status = 200, .body = kAnswer});
  RetryConfig config;
  config.initial_backoff_s = 0.01;
  const QueryOutcome out = query(*backend(), make_request(), config);
  ASSERT_TRUE(out.reply) << out.error;
  EXPECT_EQ(out.reply->text, kAnswer);
  EXPECT_EQ(out.attempts, 2);
  EXPECT_EQ(out.last_http_status, 200);
  ASSERT_EQ(sleeps_.size(), 1u);
  EXPECT_GE(sleeps_[0], 3.0);
  EXPECT_EQ(server_.request_count(), 2);
  EXPECT_TRUE(server_.violations().empty()) << ::testing::PrintToString(server_.violations());
}

TEST_P(BackendTest, ServerErrorIsRetried) {
  server_.push({.status = 500, .body = error_body(500, "internal")});
  server_.push({.status = 200, .body = kAnswer});
  const QueryOutcome out = query(*backend(), make_request());
  ASSERT_TRUE(out.reply) << out.error;
  EXPECT_EQ(out.attempts, 2);
  ASSERT_EQ(sleeps_.size(), 1u);
  // The first backoff, 0.5 s, within the default jitter of 25 %.
  EXPECT_GE(sleeps_[0], 0.375);
  EXPECT_LE(sleeps_[0], 0.625);
  EXPECT_TRUE(server_.violations().empty()) << ::testing::PrintToString(server_.violations());
}

TEST_P(BackendTest, SlowReplyTimesOutAndIsRetryable) {
  server_.push({.status = 200, .body = kAnswer, .delay_ms = 1500});
  VlmRequest r = make_request();
  r.timeout_s = 0.5;
  const VlmAttempt a = backend()->attempt(r);
  EXPECT_FALSE(a.reply);
  EXPECT_TRUE(a.timed_out);
  EXPECT_TRUE(a.retryable);
  EXPECT_EQ(a.http_status, 0);
  EXPECT_TRUE(contains(a.error, "timed out")) << a.error;
}

TEST_P(BackendTest, ConnectionRefusedIsRetryable) {
  int port = 0;
  {
    FakeVlmServer gone;
    port = gone.port();
  }
  BackendConfig c;
  c.backend = openai() ? "openai" : "gemini";
  c.base_url = "http://127.0.0.1:" + std::to_string(port) + (openai() ? "/v1" : "/v1beta");
  c.api_key_env = kKeyEnv;
  const VlmAttempt a = make_http_backend(c)->attempt(make_request());
  EXPECT_FALSE(a.reply);
  EXPECT_FALSE(a.timed_out);
  EXPECT_TRUE(a.retryable);
  EXPECT_EQ(a.http_status, 0);
  EXPECT_FALSE(a.error.empty());
  EXPECT_FALSE(contains(a.error, kKey)) << a.error;
}

TEST_P(BackendTest, BadRequestIsNotRetried) {
  server_.push({.status = 400, .body = error_body(400, "Invalid image data")});
  server_.push({.status = 200, .body = kAnswer});  // must stay unused
  const QueryOutcome out = query(*backend(), make_request());
  EXPECT_FALSE(out.reply);
  EXPECT_EQ(out.attempts, 1);
  EXPECT_EQ(out.last_http_status, 400);
  EXPECT_TRUE(contains(out.error, "400")) << out.error;
  EXPECT_TRUE(contains(out.error, "Invalid image data")) << out.error;
  EXPECT_EQ(out.error.find('\n'), std::string::npos);
  EXPECT_TRUE(sleeps_.empty()) << ::testing::PrintToString(sleeps_);
  EXPECT_EQ(server_.request_count(), 1);
}

TEST_P(BackendTest, LongProviderMessageIsTruncatedToOneLine) {
  const std::string message = "model\nnot found " + std::string(500, 'x');
  server_.push({.status = 404, .body = error_body(404, message)});
  const VlmAttempt a = backend()->attempt(make_request());
  EXPECT_FALSE(a.retryable);
  EXPECT_TRUE(contains(a.error, "HTTP 404")) << a.error;
  EXPECT_TRUE(contains(a.error, "model not found")) << a.error;
  EXPECT_EQ(a.error.find('\n'), std::string::npos);
  EXPECT_LT(a.error.size(), 300u);
}

TEST_P(BackendTest, MalformedSuccessBodyIsNotRetryable) {
  server_.push({.status = 200, .body = R"({"unexpected": true})", .wrap = false});
  server_.push({.status = 200, .body = "<html>gateway</html>", .wrap = false});
  const auto b = backend();
  const VlmAttempt shape = b->attempt(make_request());
  EXPECT_FALSE(shape.reply);
  EXPECT_FALSE(shape.retryable);
  EXPECT_EQ(shape.http_status, 200);
  EXPECT_TRUE(contains(shape.error, openai() ? "choices" : "candidates")) << shape.error;
  const VlmAttempt html = b->attempt(make_request());
  EXPECT_FALSE(html.reply);
  EXPECT_FALSE(html.retryable);
  EXPECT_TRUE(contains(html.error, "not a JSON object")) << html.error;
}

TEST_P(BackendTest, KeyIsSentButNeverInErrors) {
  // OpenAI echoes (part of) a rejected key in its message; the backend must mask it.
  server_.push({.status = 401, .body = error_body(401, "Incorrect API key provided: " + kKey)});
  server_.push({.status = 503, .body = "upstream said " + kKey, .wrap = false});
  server_.push({.status = 200, .body = "not json at all " + kKey, .wrap = false});
  server_.push({.status = 200, .body = kAnswer, .delay_ms = 600});
  const auto b = backend();
  std::vector<VlmAttempt> attempts;
  for (int i = 0; i < 3; ++i) attempts.push_back(b->attempt(make_request()));
  VlmRequest slow = make_request();
  slow.timeout_s = 0.3;
  attempts.push_back(b->attempt(slow));
  for (const auto& a : attempts) {
    EXPECT_FALSE(a.reply);
    EXPECT_FALSE(a.error.empty());
    EXPECT_FALSE(contains(a.error, kKey)) << a.error;
    EXPECT_FALSE(contains(a.error, kKey.substr(0, 12))) << a.error;
  }
  EXPECT_TRUE(contains(attempts[0].error, "401")) << attempts[0].error;
  EXPECT_FALSE(attempts[0].retryable);
  EXPECT_TRUE(attempts[1].retryable);
  const auto received = server_.requests();
  ASSERT_EQ(received.size(), 4u);
  if (openai()) {
    EXPECT_EQ(received[0].authorization, "Bearer " + kKey);
  } else {
    EXPECT_EQ(received[0].goog_api_key, kKey);
    EXPECT_FALSE(contains(received[0].path, kKey)) << received[0].path;
  }
  EXPECT_TRUE(server_.violations().empty()) << ::testing::PrintToString(server_.violations());
}

// The backends themselves send no key header when their variable is unset (a local server); the
// factory decides whether that is allowed (ExplicitKeyVariableMustBeSet).
TEST_P(BackendTest, NoKeySendsNoKeyHeader) {
  unsetenv(kKeyEnv);
  server_.expected_openai_key.clear();
  server_.expected_gemini_key.clear();
  server_.push({.status = 200, .body = kAnswer});
  std::unique_ptr<VlmBackend> b;
  if (openai())
    b = std::make_unique<OpenAiBackend>(
        OpenAiConfig{.base_url = server_.openai_base_url(), .api_key_env = kKeyEnv});
  else
    b = std::make_unique<GeminiBackend>(
        GeminiConfig{.base_url = server_.gemini_base_url(), .api_key_env = kKeyEnv});
  const VlmAttempt a = b->attempt(make_request());
  ASSERT_TRUE(a.reply) << a.error;
  const auto received = server_.requests();
  ASSERT_EQ(received.size(), 1u);
  EXPECT_TRUE(received[0].authorization.empty());
  EXPECT_TRUE(received[0].goog_api_key.empty());
  EXPECT_TRUE(server_.violations().empty()) << ::testing::PrintToString(server_.violations());
}

// A variable the user named is meant to hold a key: unset (or empty) is an error before any
// request, naming the variable. The default variable unset is only a warning (local servers).
TEST_P(BackendTest, ExplicitKeyVariableMustBeSet) {
  unsetenv(kKeyEnv);
  try {
    backend();
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_TRUE(contains(e.what(), kKeyEnv)) << e.what();
    EXPECT_EQ(e.location().field, "reasoning.backend.api_key_env");
  }
  setenv(kKeyEnv, "", 1);
  EXPECT_THROW(backend(), core::Error);
  EXPECT_EQ(server_.request_count(), 0);

  BackendConfig c;
  c.backend = openai() ? "openai" : "gemini";
  const std::string var = api_key_env_of(c);
  EXPECT_EQ(var, openai() ? "OPENAI_API_KEY" : "GEMINI_API_KEY");
  const char* saved = std::getenv(var.c_str());
  const std::string saved_value = saved ? saved : "";
  unsetenv(var.c_str());
  const std::string warning = check_api_key(c);
  EXPECT_TRUE(contains(warning, var)) << warning;
  EXPECT_NO_THROW(make_http_backend(c));
  setenv(var.c_str(), "some-key", 1);
  EXPECT_EQ(check_api_key(c), "");
  if (saved)
    setenv(var.c_str(), saved_value.c_str(), 1);
  else
    unsetenv(var.c_str());
}

TEST_P(BackendTest, StructuredOutputCarriesTheSchema) {
  server_.push({.status = 200, .body = kAnswer});
  ASSERT_TRUE(backend()->attempt(make_request()).reply);
  const auto received = server_.requests();
  ASSERT_EQ(received.size(), 1u);
  const nlohmann::json& body = received[0].body;
  if (openai()) {
    const auto& rf = body.at("response_format");
    EXPECT_EQ(rf.at("type"), "json_schema");
    EXPECT_EQ(rf.at("json_schema").at("strict"), true);
    EXPECT_EQ(rf.at("json_schema").at("name"), "object_answer");
    EXPECT_EQ(rf.at("json_schema").at("schema"), nlohmann::json::parse(strict_schema().dump()));
    EXPECT_EQ(body.at("model"), "test-model");
    EXPECT_EQ(body.at("max_tokens"), 256);
  } else {
    EXPECT_EQ(received[0].path, "/v1beta/models/test-model:generateContent");
    const auto& gen = body.at("generationConfig");
    EXPECT_EQ(gen.at("responseMimeType"), "application/json");
    EXPECT_EQ(gen.at("maxOutputTokens"), 256);
    const auto& schema = gen.at("responseSchema");
    EXPECT_FALSE(schema.contains("additionalProperties"));
    EXPECT_EQ(schema.at("type"), "object");
    EXPECT_EQ(schema.at("required").size(), 3u);
    EXPECT_EQ(schema.at("properties").at("movability").at("enum").size(), 3u);
    EXPECT_EQ(schema.at("properties").at("object_class").at("description"), "a noun");
  }
  EXPECT_TRUE(server_.violations().empty()) << ::testing::PrintToString(server_.violations());
}

TEST_P(BackendTest, StructuredOutputCanBeSwitchedOff) {
  server_.expect_schema = false;
  server_.push({.status = 200, .body = kAnswer});
  server_.push({.status = 200, .body = kAnswer});
  const auto off = backend(false);
  ASSERT_TRUE(off->attempt(make_request(true)).reply);
  ASSERT_TRUE(backend(true)->attempt(make_request(false)).reply);  // no schema, nothing to send
  EXPECT_TRUE(server_.violations().empty()) << ::testing::PrintToString(server_.violations());
}

TEST_P(BackendTest, ConcurrentAttemptsAreIndependent) {
  constexpr int kThreads = 4;
  for (int i = 0; i < kThreads; ++i) server_.push({.status = 200, .body = kAnswer, .delay_ms = 50});
  const auto b = backend();
  std::vector<std::thread> threads;
  std::vector<VlmAttempt> results(kThreads);
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] { results[i] = b->attempt(make_request()); });
  for (auto& t : threads) t.join();
  for (const auto& a : results) {
    ASSERT_TRUE(a.reply) << a.error;
    EXPECT_EQ(a.reply->text, kAnswer);
  }
  EXPECT_EQ(server_.request_count(), kThreads);
  EXPECT_TRUE(server_.violations().empty()) << ::testing::PrintToString(server_.violations());
}

INSTANTIATE_TEST_SUITE_P(Protocols, BackendTest,
                         ::testing::Values(Protocol::kOpenAi, Protocol::kGemini),
                         [](const auto& info) {
                           return info.param == Protocol::kOpenAi ? "OpenAi" : "Gemini";
                         });

TEST(GeminiBackend, PartsAreConcatenated) {
  FakeVlmServer server;
  const nlohmann::json body = {
      {"candidates", {{{"content", {{"parts", {{{"text", "{\"a\": "}}, {{"text", "1}"}}}}}}}}}};
  server.push({.status = 200, .body = body.dump(), .wrap = false});
  GeminiConfig c;
  c.base_url = server.gemini_base_url();
  c.api_key_env = "";
  const VlmAttempt a = GeminiBackend(c).attempt(make_request(false));
  ASSERT_TRUE(a.reply) << a.error;
  EXPECT_EQ(a.reply->text, "{\"a\": 1}");
  EXPECT_EQ(a.reply->tokens_in, 0);  // usageMetadata is optional
  EXPECT_TRUE(server.violations().empty()) << ::testing::PrintToString(server.violations());
}

TEST(FakeServer, RejectsWhatARealProviderWould) {
  FakeVlmServer server;
  server.expect_schema = true;
  server.push({.status = 200, .body = kAnswer});
  setenv(kKeyEnv, kKey.c_str(), 1);
  OpenAiConfig c;
  c.base_url = server.openai_base_url();
  c.api_key_env = kKeyEnv;
  VlmRequest r = make_request(false);
  r.jpeg_images = {"\x89PNG not a jpeg"};
  OpenAiBackend(c).attempt(r);
  unsetenv(kKeyEnv);
  const auto v = server.violations();
  // A wrong key (none expected), a PNG and the missing schema are all caught.
  EXPECT_EQ(v.size(), 3u) << ::testing::PrintToString(v);
}

TEST(Base64, MatchesRfc4648AndRoundTrips) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  std::string all;
  for (int i = 0; i < 256; ++i) all += static_cast<char>(i);
  EXPECT_EQ(testing::base64_decode(base64_encode(all)), all);
}

TEST(RetryAfter, SecondsAndHttpDates) {
  EXPECT_EQ(parse_retry_after("7"), 7.0);
  EXPECT_EQ(parse_retry_after(" 0 "), 0.0);
  EXPECT_EQ(parse_retry_after("Wed, 21 Oct 2015 07:28:00 GMT"), 0.0);  // in the past
  const auto future = parse_retry_after("Fri, 31 Dec 2100 23:59:59 GMT");
  ASSERT_TRUE(future);
  EXPECT_GT(*future, 1e8);
  EXPECT_FALSE(parse_retry_after("soon"));
  EXPECT_FALSE(parse_retry_after(""));
  EXPECT_FALSE(parse_retry_after("-3"));
}

TEST(BackendFactory, OracleAndUnknownAreNotHttpBackends) {
  BackendConfig c;
  EXPECT_THROW(make_http_backend(c), core::Error);  // the default is the oracle
  c.backend = "claude";
  EXPECT_THROW(make_http_backend(c), core::Error);
  c.backend = "gemini";
  EXPECT_EQ(make_http_backend(c)->name(), "gemini");
}

// OpenAI's reasoning models reject max_tokens; local servers know only max_tokens.
TEST(BackendFactory, MaxTokensFieldFollowsTheServer) {
  const auto field = [](const std::string& base_url, const std::string& choice) {
    BackendConfig c;
    c.backend = "openai";
    c.base_url = base_url;
    c.api_key_env = "";
    c.max_tokens_field = choice;
    const auto b = make_http_backend(c);
    const auto body =
        nlohmann::json::parse(dynamic_cast<const OpenAiBackend&>(*b).request_body(make_request()));
    EXPECT_NE(body.contains("max_tokens"), body.contains("max_completion_tokens"));
    const std::string name = body.contains("max_tokens") ? "max_tokens" : "max_completion_tokens";
    EXPECT_EQ(body.at(name), 256);
    return name;
  };
  EXPECT_EQ(field("", "auto"), "max_completion_tokens");
  EXPECT_EQ(field("https://api.openai.com/v1", "auto"), "max_completion_tokens");
  EXPECT_EQ(field("http://127.0.0.1:8000/v1", "auto"), "max_tokens");
  EXPECT_EQ(field("http://127.0.0.1:8000/v1", "max_completion_tokens"), "max_completion_tokens");
  EXPECT_EQ(field("https://api.openai.com/v1", "max_tokens"), "max_tokens");
}

TEST(BackendFactory, ConfigDocumentsItsDefaults) {
  const std::string text = core::describe_defaults(BackendConfig{});
  EXPECT_TRUE(contains(text, "backend: oracle")) << text;
  EXPECT_TRUE(contains(text, "timeout_s: 60")) << text;
  EXPECT_TRUE(contains(text, "OPENAI_API_KEY")) << text;
  const std::string retry = core::describe_defaults(RetryConfig{});
  EXPECT_TRUE(contains(retry, "max_attempts: 4")) << retry;
}

TEST(GeminiSchema, KeepsTheOpenApiSubsetOnly) {
  const auto in = nlohmann::ordered_json::parse(R"({
    "$schema": "https://json-schema.org/draft/2020-12/schema", "title": "answer",
    "type": "object", "additionalProperties": false,
    "properties": {"tags": {"type": "array", "items": {"type": "object",
      "additionalProperties": false, "properties": {"x": {"type": "string", "enum": ["a"]}}}}},
    "required": ["tags"]})");
  const auto out = to_gemini_schema(in);
  EXPECT_EQ(out.dump(),
            R"({"type":"object","properties":{"tags":{"type":"array","items":{"type":"object",)"
            R"("properties":{"x":{"type":"string","enum":["a"]}}}}},"required":["tags"]})");
}

}  // namespace
}  // namespace ctxmap::reasoning
